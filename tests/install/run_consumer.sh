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
args=("$source_dir/scenes/cornell-box.obj" light red shaft 256)
out=$("$work/build/patch_visibility" "${args[@]}")
echo "$out"
# The installed library must answer exactly as the build tree's: the same
# example built in the tree prints the same line, digit for digit.
in_tree="$build_dir/bin/example_patch_visibility"
[ -x "$in_tree" ] || { echo "build $in_tree first" >&2; exit 1; }
expected=$("$in_tree" "${args[@]}")
[ "$out" = "$expected" ] || { echo "installed: $out; build tree: $expected" >&2; exit 1; }
# The red wall sees the light and the tall block shadows part of it: a
# visibility strictly between 0 and 1.
awk '{v = $5 + 0; exit !(v > 0 && v < 1)}' <<< "$out"
