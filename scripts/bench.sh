#!/usr/bin/env bash
# Runs the benchmarks (on demand, not in CI) and writes JSON to bench/results/.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/bench.sh"
  echo "Build and run the benchmarks; JSON into bench/results/."
  exit 0
fi
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
mkdir -p bench/results
build/bin/bench_master --out bench/results/master.json "$@"
