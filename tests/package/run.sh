#!/usr/bin/env bash
# Installs the development component of BUILD under a prefix, configures and builds
# tests/package against it (find_package(airsusp), airsusp::control alone) and runs it.
# Usage: run.sh BUILD WORK CXX_FLAGS LINKER_FLAGS
set -euo pipefail
build=$1 work=$2 cxx_flags=$3 linker_flags=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
cmake --install "$build" --component development --prefix "$work/prefix" >/dev/null
# The control layer alone needs none of the other layers' packages: they are hidden here.
without="-DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON -DCMAKE_DISABLE_FIND_PACKAGE_fmt=ON"
without+=" -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON"
# shellcheck disable=SC2086
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" $without \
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

# Without COMPONENTS every layer is found (and with them their packages); an unknown
# component is refused by name.
probe="$work/probe"
mkdir -p "$probe"
cat >"$probe/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(airsusp_probe LANGUAGES CXX)
find_package(airsusp 0.1 REQUIRED ${PROBE_COMPONENTS})
foreach(t physics control sim metrics analysis io experiments core)
  if(NOT TARGET airsusp::${t})
    message(FATAL_ERROR "no target airsusp::${t}")
  endif()
endforeach()
CMAKE
cmake -S "$probe" -B "$probe/all" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
if out=$(cmake -S "$probe" -B "$probe/unknown" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DPROBE_COMPONENTS="COMPONENTS;controll" 2>&1); then
  echo "an unknown component was accepted"; exit 1
fi
[[ $out == *"airsusp has no component 'controll'"* ]] || { echo "unclear refusal: $out"; exit 1; }

# Optional components: one airsusp does not have, and one whose packages are hidden, are
# reported not found, and the required control layer is found all the same.
mkdir -p "$probe/optional"
cat >"$probe/optional/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(airsusp_optional LANGUAGES CXX)
find_package(airsusp 0.1 REQUIRED COMPONENTS control OPTIONAL_COMPONENTS sim foo)
if(NOT airsusp_control_FOUND OR airsusp_sim_FOUND OR airsusp_foo_FOUND)
  message(FATAL_ERROR "control ${airsusp_control_FOUND} sim ${airsusp_sim_FOUND} foo ${airsusp_foo_FOUND}")
endif()
CMAKE
# shellcheck disable=SC2086
cmake -S "$probe/optional" -B "$probe/optional/build" -DCMAKE_PREFIX_PATH="$work/prefix" $without \
  >/dev/null || { echo "optional components failed the search"; exit 1; }
# A physics-only consumer needs no package at all (Eigen hidden too).
mkdir -p "$probe/physics"
cat >"$probe/physics/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(airsusp_physics LANGUAGES CXX)
find_package(airsusp 0.1 REQUIRED COMPONENTS physics)
CMAKE
# shellcheck disable=SC2086
cmake -S "$probe/physics" -B "$probe/physics/build" -DCMAKE_PREFIX_PATH="$work/prefix" $without \
  -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON >/dev/null || { echo "physics needed a package"; exit 1; }
