#!/usr/bin/env bash
# Configures and builds everything into build/ (binaries in build/bin, FMUs in build/fmus).
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/build.sh"
  echo "Configures and builds into build/ (BUILD_DIR, BUILD_TYPE, JOBS override; extra args go to cmake; ccache is used when installed;"
  echo "ADAS_UNICORN=system builds against the system's libunicorn instead of .deps/unicorn)."
  exit 0
fi
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
launcher=()
# ccache, when installed, makes a rebuild (another worktree, a fresh clone on the same machine) cheap.
if command -v ccache >/dev/null && [ -z "${CCACHE_DISABLE:-}" ]; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
fi
unicorn=()
if [ "${ADAS_UNICORN:-}" = system ]; then
  unicorn=(-DUNICORN_ROOT=system)  # the system's libunicorn-dev instead of .deps/unicorn (docs/vp.md)
fi
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} "${launcher[@]}" "${unicorn[@]}" "$@"
cmake --build "$build_dir" -j "$jobs"
