#!/usr/bin/env bash
# Configures and builds everything into build/ (binaries in build/bin, FMUs in build/fmus).
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/build.sh"
  echo "Configures and builds into build/ (BUILD_DIR, BUILD_TYPE, JOBS override; extra args go to cmake)."
  exit 0
fi
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} "$@"
cmake --build "$build_dir" -j "$jobs"
