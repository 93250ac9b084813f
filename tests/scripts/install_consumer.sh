#!/usr/bin/env bash
# cmake --install of a build tree into a scratch prefix, then examples/ built
# on its own against it with find_package(agvsim), and one example run: the
# installed package is complete (libraries, headers, dependencies).
#   bash tests/scripts/install_consumer.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
source=$(realpath "$2")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log"
test -f "$scratch/prefix/lib/cmake/agvsim/agvsimConfig.cmake"
test -f "$scratch/prefix/include/agvsim/core/simulation.hpp"
cmake -S "$source/examples" -B "$scratch/examples" -DCMAKE_PREFIX_PATH="$scratch/prefix" \
  -DAGVSIM_SOURCE_DIR="$source" -DCMAKE_BUILD_TYPE=Release > "$scratch/configure.log"
cmake --build "$scratch/examples" -j 2 > "$scratch/build.log"
"$scratch/examples/example_route" | grep -E "route Door -> A24: [0-9]+ nodes"
echo "install_consumer: examples built and ran against the installed agvsim"
