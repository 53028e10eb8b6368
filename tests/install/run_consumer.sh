#!/usr/bin/env bash
# Installs liblcts from BUILD_DIR into a temporary prefix, builds the example
# against it as an outside project and runs it on the Cornell box.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > /dev/null
# The tools are installed with the library.
"$work/prefix/bin/radiosity" --version
if [ -x "$build_dir/bin/radiosity-view" ]; then test -x "$work/prefix/bin/radiosity-view"; fi
cmake -S "$source_dir/tests/install" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DEXAMPLE_SOURCE="$source_dir/examples/patch_visibility.cpp" \
  > /dev/null
cmake --build "$work/build" -j2 > /dev/null
out=$("$work/build/patch_visibility" "$source_dir/scenes/cornell-box.obj" light red shaft 256)
echo "$out"
# The red wall sees the light, the tall block shadows part of it.
awk '{v = $5 + 0; exit !(v > 0.5 && v < 1.0)}' <<< "$out"
