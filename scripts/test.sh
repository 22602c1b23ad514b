#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run every test with CTest.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/test.sh [--long]"
  echo "Setup, build, and run the whole test suite with CTest (JOBS sets the parallelism), then the ASan + UBSan"
  echo "subset in build-asan/ (scripts/sanitize.sh asan --ci; SANITIZE=0 skips it)."
  echo "The long set (CTest label long: every stock scenario driven for 10 simulated minutes, an hour or more of"
  echo "wall time) is left out unless --long is given; 'cd build && ctest -L long' runs it alone."
  exit 0
fi
labels=(-LE long)
if [ "${1:-}" = "--long" ]; then
  labels=()
fi
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 600 "${labels[@]}"
# ASan + UBSan on the host-side subset (docs/sanitizers.md, "What CI runs").
if [ "${SANITIZE:-1}" != 0 ]; then
  cd ..
  bash scripts/sanitize.sh asan --ci
fi
