# libFuzzer targets for the scene readers (clang only; see README.md here).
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

# One target per reader; `fuzz_targets` builds them all with their seeds.
add_custom_target(fuzz_targets)
set(id 0)
foreach(format obj mtl nff ply)
  math(EXPR id "${id} + 1")
  set(target fuzz_${format})
  add_executable(${target} fuzz_loader.cpp)
  target_compile_definitions(${target} PRIVATE LCTS_FUZZ_FORMAT=${id}
    LCTS_FUZZ_MTL_DIR="${seeds}/mtl")
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE lcts_readers_fuzz lcts_warnings)
  add_dependencies(${target} fuzz_seeds)
  add_dependencies(fuzz_targets ${target})

  # A bounded run from the seeds; new inputs go to a scratch corpus, crashes
  # to artifacts/ (copy them into regressions/ once fixed).
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${format})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  add_test(NAME ${target} COMMAND ${target} -max_total_time=${LCTS_FUZZ_SECONDS}
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
    -artifact_prefix=${artifacts}/${format}- ${corpus} ${seeds}/${format})
  math(EXPR timeout "${LCTS_FUZZ_SECONDS} + 120")
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT ${timeout})

  # Every input that once failed, run once.
  add_test(NAME ${target}_regressions COMMAND ${target} -runs=0
    ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${format})
  set_tests_properties(${target}_regressions PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
