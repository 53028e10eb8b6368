# One GoogleTest executable per *_test.cpp file, discovered by CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE LCTS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT LCTS_VIEWER)  # the viewer's unit tests link the viewer's library
  list(REMOVE_ITEM LCTS_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/viewer_unit_test.cpp)
endif()
foreach(source ${LCTS_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    LCTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LCTS_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE radiosity_lib lcts GTest::gtest_main
    lcts_warnings lcts_flags)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120)
endforeach()

# liblcts installed and used from another CMake project (not meaningful for the
# sanitizer build, whose static library needs the sanitizer runtime).
if(NOT LCTS_SANITIZE)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)
endif()
