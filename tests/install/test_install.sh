#!/usr/bin/env bash
# The installed package is usable: install the build tree into a fresh prefix, build the C++
# examples against it alone (find_package(groundstar), no source tree), run one.
#   test_install.sh BUILD_DIR EXAMPLES_DIR WORK_DIR
set -euo pipefail
build=$1 examples=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
test -f "$work/prefix/lib/cmake/groundstar/groundstarConfig.cmake"
test -f "$work/prefix/include/groundstar/planner/planner.hpp"
cmake -S "$examples" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/build" -j 2 >"$work/build.log"
# Compiled against the installed headers, not the source tree's.
grep -q -- "$work/prefix/include" "$work/build/CMakeFiles/custom_world.dir/flags.make"
if grep -q -- "$(cd "$examples/../.." && pwd)/planner/include" \
  "$work/build/CMakeFiles/custom_world.dir/flags.make"; then
  echo "custom_world was compiled against the source tree" >&2
  exit 1
fi
"$work/build/custom_world"
