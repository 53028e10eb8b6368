# Compile flags shared by every target of the project, as INTERFACE targets.
add_library(lcts_warnings INTERFACE)
target_compile_options(lcts_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(lcts_warnings INTERFACE -Wno-restrict)
endif()

add_library(lcts_flags INTERFACE)
if(LCTS_NATIVE)
  target_compile_options(lcts_flags INTERFACE -march=native)
endif()
if(LCTS_SANITIZE)
  target_compile_options(lcts_flags INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(lcts_flags INTERFACE -fsanitize=address,undefined)
endif()
