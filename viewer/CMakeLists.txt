# radiosity-view: the VTK result viewer. Everything but main.cpp is a library,
# so that tests use the viewer's parts without including its sources.
file(GLOB VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM VIEWER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(radiosity_view_lib STATIC ${VIEWER_SOURCES})
# Headers as "viewer/NAME.h"; the file schema and exposure rule from radiosity/
# (dependency-free headers only); liblcts for its utilities (numbers, memory).
target_include_directories(radiosity_view_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(radiosity_view_lib PUBLIC lcts ${VTK_LIBRARIES}
  PRIVATE lcts_warnings lcts_flags)

add_executable(radiosity-view main.cpp)
target_link_libraries(radiosity-view PRIVATE radiosity_view_lib CLI11::CLI11 lcts_warnings
  lcts_flags)
vtk_module_autoinit(TARGETS radiosity-view MODULES ${VTK_LIBRARIES})
install(TARGETS radiosity-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The viewer's tests (GoogleTest executables made by tests/CMakeLists.txt): the
# unit tests link the library; the screenshot tests drive the executables, so
# tell them where those are once every target exists. Without the viewer the
# screenshot cases skip.
function(lcts_viewer_wire_test)
  if(TARGET viewer_unit_test)
    target_link_libraries(viewer_unit_test PRIVATE radiosity_view_lib)
  endif()
  if(TARGET viewer_screenshot_test AND TARGET radiosity-view)
    target_compile_definitions(viewer_screenshot_test PRIVATE
      LCTS_VIEWER_EXE="$<TARGET_FILE:radiosity-view>"
      LCTS_RADIOSITY_EXE="$<TARGET_FILE:radiosity>")
    add_dependencies(viewer_screenshot_test radiosity-view radiosity)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL lcts_viewer_wire_test)
