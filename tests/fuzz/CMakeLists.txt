# libFuzzer targets for the scene readers, the command line and the
# viewer's readers (clang only; see README.md here).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LCTS_FUZZ needs clang and libFuzzer: configure with "
    "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
endif()

set(LCTS_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs as a CTest test")

# The readers alone (scene loaders, geometry, output files), compiled
# with coverage feedback: the fuzz build needs no other part of liblcts.
file(GLOB reader_sources ${PROJECT_SOURCE_DIR}/src/lcts/scene/*.cpp)
add_library(lcts_readers_fuzz STATIC ${reader_sources}
  ${PROJECT_SOURCE_DIR}/src/lcts/geometry/primitives.cpp
  ${PROJECT_SOURCE_DIR}/src/lcts/geometry/polygon.cpp
  ${PROJECT_SOURCE_DIR}/src/lcts/util/output_files.cpp)
target_include_directories(lcts_readers_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(lcts_readers_fuzz PUBLIC Eigen3::Eigen lcts_flags
  PRIVATE lcts_warnings)
target_compile_options(lcts_readers_fuzz PRIVATE -fsanitize=fuzzer-no-link)

# The seed corpus, written at build time from the project's scenes.
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
file(GLOB spd_sources ${PROJECT_SOURCE_DIR}/scenes/spd/*.cpp)
add_executable(fuzz_make_seeds make_seeds.cpp ${spd_sources}
  ${PROJECT_SOURCE_DIR}/scenes/room/room.cpp ${PROJECT_SOURCE_DIR}/scenes/lit/lit_spd.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_make_seeds PRIVATE lcts_readers_fuzz)
add_custom_command(OUTPUT ${seeds}/stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${seeds}
  COMMAND fuzz_make_seeds ${PROJECT_SOURCE_DIR} ${seeds}
  COMMAND ${CMAKE_COMMAND} -E touch ${seeds}/stamp
  DEPENDS fuzz_make_seeds ${PROJECT_SOURCE_DIR}/scenes/cornell-box.obj
    ${PROJECT_SOURCE_DIR}/scenes/cornell-box.mtl ${PROJECT_SOURCE_DIR}/tests/data/cube.ply
    ${PROJECT_SOURCE_DIR}/tests/data/small.nff ${PROJECT_SOURCE_DIR}/tests/data/simple.mtl
  COMMENT "Writing the fuzz seed corpus")
add_custom_target(fuzz_seeds DEPENDS ${seeds}/stamp)

# A bounded run of fuzz target `target` from the seeds of `format`; new inputs
# go to a scratch corpus, crashes to artifacts/ (copy them into regressions/
# once fixed), and every input under regressions/FORMAT, if any, runs once.
add_custom_target(fuzz_targets)
function(lcts_fuzz_test target format)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(${target} fuzz_seeds)
  add_dependencies(fuzz_targets ${target})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${format})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  add_test(NAME ${target} COMMAND ${target} -max_total_time=${LCTS_FUZZ_SECONDS}
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
    -artifact_prefix=${artifacts}/${format}- ${corpus} ${seeds}/${format})
  math(EXPR timeout "${LCTS_FUZZ_SECONDS} + 120")
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${format})
  if(IS_DIRECTORY ${regressions})
    add_test(NAME ${target}_regressions COMMAND ${target} -runs=0 ${regressions})
    set_tests_properties(${target}_regressions PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endfunction()

# One target per scene reader.
set(id 0)
foreach(format obj mtl nff ply)
  math(EXPR id "${id} + 1")
  add_executable(fuzz_${format} fuzz_loader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE LCTS_FUZZ_FORMAT=${id}
    LCTS_FUZZ_MTL_DIR="${seeds}/mtl")
  target_link_libraries(fuzz_${format} PRIVATE lcts_readers_fuzz lcts_warnings)
  lcts_fuzz_test(fuzz_${format} ${format})
endforeach()

# The `radiosity` command line: every radiosity/cmd source but main.cpp, with
# coverage feedback, on the solver's libraries (built here with the
# sanitizers, without coverage feedback).
file(GLOB cli_sources ${PROJECT_SOURCE_DIR}/radiosity/cmd/*.cpp)
list(REMOVE_ITEM cli_sources ${PROJECT_SOURCE_DIR}/radiosity/cmd/main.cpp)
add_executable(fuzz_cli fuzz_cli.cpp ${cli_sources})
target_link_libraries(fuzz_cli PRIVATE radiosity_lib CLI11::CLI11 lcts_warnings
  lcts_flags)
lcts_fuzz_test(fuzz_cli cli)

# The viewer's solution and links readers: viewer/input.cpp on VTK's data and
# XML modules only, so no display and no rendering library is involved.
add_executable(fuzz_vtp fuzz_vtp.cpp ${PROJECT_SOURCE_DIR}/viewer/input.cpp)
target_include_directories(fuzz_vtp PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_vtp PRIVATE VTK::CommonCore VTK::CommonDataModel
  VTK::IOXML VTK::IOLegacy lcts_warnings lcts_flags)
lcts_fuzz_test(fuzz_vtp vtp)
