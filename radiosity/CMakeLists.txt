# The hierarchical radiosity solver library and the `radiosity` command.
file(GLOB RADIOSITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB RADIOSITY_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd/*.cpp)

file(GLOB SPD_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*/*.cpp)

add_library(radiosity_lib STATIC ${RADIOSITY_SOURCES} ${SPD_SOURCES})
add_library(radiosity::radiosity ALIAS radiosity_lib)
target_include_directories(radiosity_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(radiosity_lib
  PUBLIC lcts nlohmann_json::nlohmann_json ${VTK_LIBRARIES}
  PRIVATE PkgConfig::OpenEXR lcts_warnings lcts_flags)
vtk_module_autoinit(TARGETS radiosity_lib MODULES ${VTK_LIBRARIES})

add_executable(radiosity ${RADIOSITY_CMD_SOURCES})
target_link_libraries(radiosity PRIVATE radiosity_lib CLI11::CLI11 lcts_warnings lcts_flags)
# The version the tools print (--version) and write into their stats.
target_compile_definitions(radiosity_lib PUBLIC LCTS_VERSION="${PROJECT_VERSION}")
install(TARGETS radiosity RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Optional: view-factor rows shared over Open MPI ranks under mpirun.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(radiosity PRIVATE MPI::MPI_CXX)
  target_compile_definitions(radiosity PRIVATE LCTS_HAVE_MPI=1)
endif()
