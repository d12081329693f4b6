#!/usr/bin/env bash
# `cmake --install` gives a CMake package another project can use: install into a temporary
# prefix, build a small program with find_package(gransph) against it, and run it; the
# installed solver prints its version.
set -eu
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
"$work/prefix/bin/gransph" -version | grep -q "^gransph [0-9]" || { echo "FAIL: gransph -version"; exit 1; }
mkdir -p "$work/consumer"
cat > "$work/consumer/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(consumer C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gransph 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gransph::gransph_lib)
CMAKE
cat > "$work/consumer/main.cpp" <<'CPP'
#include <cstdio>
#include "gransph/physics/material.hpp"
int main() {
  gransph::MaterialSettings m;
  std::printf("%zu laws; pellets K = %g Pa\n", gransph::material_laws().size(), m.bulk_modulus());
  return gransph::material_laws().size() >= 2 ? 0 : 1;
}
CPP
cmake -S "$work/consumer" -B "$work/consumer/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/cmake.log" 2>&1 ||
  { tail -20 "$work/cmake.log"; exit 1; }
cmake --build "$work/consumer/build" > "$work/build.log" 2>&1 || { tail -20 "$work/build.log"; exit 1; }
"$work/consumer/build/consumer"
echo "ok: installed package found, linked and run"
