#!/usr/bin/env bash
# Installs the development component of BUILD under a prefix, configures and builds
# tests/package against it (find_package(airsusp), airsusp::control alone) and runs it.
# Usage: run.sh BUILD WORK CXX_FLAGS LINKER_FLAGS
set -euo pipefail
build=$1 work=$2 cxx_flags=$3 linker_flags=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
cmake --install "$build" --component development --prefix "$work/prefix" >/dev/null
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$linker_flags" >/dev/null
cmake --build "$work/build" >/dev/null
# Its link line names the control and physics layers and nothing of SUNDIALS, yaml or fmt.
link=$(cat "$work/build/CMakeFiles/control_alone.dir/link.txt")
for library in libairsusp_control.a libairsusp_physics.a; do
  [[ $link == *"$library"* ]] || { echo "not linked: $library in: $link"; exit 1; }
done
for unwanted in sundials yaml fmt airsusp_sim airsusp_io; do
  [[ $link != *"$unwanted"* ]] || { echo "linked: $unwanted in: $link"; exit 1; }
done
"$work/build/control_alone"
