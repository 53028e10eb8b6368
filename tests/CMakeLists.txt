# One GoogleTest executable per *_test.cpp file, discovered by CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

# Timeout of each test case, in seconds, by executable: about five times the
# slowest case of a Release build (at least 30 s), times 8 under the
# sanitizers. Slowest cases as measured: radiosity_reference_test 102 s,
# traverse_test 13 s, viewer_screenshot_test 10 s, radiosity_solver_test 7 s,
# radiosity_leaf_mesh_test 3.7 s, lcts_exactness_test 3.5 s,
# oracle_exactness_test 3.3 s, kdtree_test 2.7 s, the rest below 3 s. Test
# files not listed get 60 s.
set(LCTS_TEST_TIMEOUTS
  cli_input_test=60 cli_test=60 embree_test=30 geometry_test=30 kdtree_test=30
  lcts_exactness_test=60 lit_spd_test=30 oracle_exactness_test=60
  radiosity_clustering_test=30 radiosity_form_factor_test=30 radiosity_leaf_mesh_test=30 radiosity_links_test=30
  radiosity_picture_test=30 radiosity_reference_test=600 radiosity_solver_test=60
  radiosity_two_sided_test=60 radiosity_vtp_writer_test=30 scene_repair_test=30
  render_test=30 room_scene_test=30 scene_fuzz_test=30 scene_load_test=30
  segment_packet_test=30 shaft_test=30 spd_generate_test=30 traverse_spd_test=30 traverse_test=120
  traverse_tree_test=30 viewer_screenshot_test=120 visibility_oracle_test=30)
set(LCTS_TIMEOUT_FACTOR 1)
if(LCTS_SANITIZE)
  set(LCTS_TIMEOUT_FACTOR 8)
endif()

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
  set(timeout 60)
  foreach(entry ${LCTS_TEST_TIMEOUTS})
    if(entry MATCHES "^${name}=([0-9]+)$")
      set(timeout ${CMAKE_MATCH_1})
    endif()
  endforeach()
  math(EXPR timeout "${timeout} * ${LCTS_TIMEOUT_FACTOR}")
  set(properties TIMEOUT ${timeout})
  if(name STREQUAL "radiosity_reference_test")  # .ci/run leaves it out of the sanitizer run
    list(APPEND properties LABELS reference)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ${properties})
endforeach()

# The picture test reads the OpenEXR files back with OpenEXR itself.
target_link_libraries(radiosity_picture_test PRIVATE PkgConfig::OpenEXR)

# liblcts installed and used from another CMake project (not meaningful for the
# sanitizer build, whose static library needs the sanitizer runtime). Its
# answer is compared with the same example built in the tree.
if(NOT LCTS_SANITIZE)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
endif()

# libFuzzer targets of the scene readers, the command line and the viewer's
# readers: a clang build with -DLCTS_FUZZ=ON (tests/fuzz/README.md).
option(LCTS_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(LCTS_FUZZ)
  add_subdirectory(fuzz)
endif()
