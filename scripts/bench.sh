#!/usr/bin/env bash
# Runs the benchmarks (on demand, not in CI) and writes JSON to bench/results/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
mkdir -p bench/results
build/bin/bench_master --out bench/results/master.json "$@"
