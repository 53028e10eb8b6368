cmake_minimum_required(VERSION 3.25)
project(lcts_radiosity VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

option(LCTS_VIEWER "Build the radiosity-view VTK viewer" ON)
option(LCTS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LCTS_NATIVE "Optimise for the building machine's CPU" ON)
option(LCTS_BENCH "Build the benchmarks of bench/" ON)

find_package(embree 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED COMPONENTS tbb)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonColor
  CommonExecutionModel FiltersSources FiltersCore IOXML IOLegacy IOImage
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  InteractionStyle)

include(cmake/lcts_flags.cmake)

add_subdirectory(src/lcts)
add_subdirectory(radiosity)
if(LCTS_VIEWER)
  add_subdirectory(viewer)
endif()

if(CMAKE_PROJECT_NAME STREQUAL PROJECT_NAME)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  if(LCTS_BENCH)
    add_subdirectory(bench)
  endif()
  add_subdirectory(examples)
endif()
