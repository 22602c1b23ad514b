#!/usr/bin/env bash
# Runs the per-component benchmarks (on demand, not in CI) and writes one JSON per tool to bench/results/.
# The suite against the paper (MIPS vs quantum in SCA-SCD, co-simulation speed, speedup, traffic scaling, accuracy vs
# quantum; <date>.json + <date>.md) is bench/run (docs/benchmarks.md); `scripts/bench.sh --suite [ARGS]` runs it.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/bench.sh [--suite [bench/run options]]"
  echo "Build and run the per-component benchmarks; JSON into bench/results/."
  echo "--suite: run bench/run instead, the benchmark suite against the paper (docs/benchmarks.md)."
  exit 0
fi
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--suite" ]; then
  shift
  exec bench/run "$@"
fi
bash scripts/build.sh >/dev/null
mkdir -p bench/results
build/bin/bench_master --out bench/results/master.json "$@"
# SUMO traffic (docs/traffic.md, "Performance"): about 3 minutes on two cores.
build/bin/bench_traffic --out bench/results/traffic.json
# ODE vehicle (docs/vehicle.md, "Benchmark"): wall time per simulated second at 1 ms sub-steps; a few seconds.
build/bin/bench_vehicle --out bench/results/vehicle.json
# FIP tool coupling (docs/fip.md, "Benchmark"): round trips, tool vs in-process FMU, 1 vs 4 tools; about a minute.
build/bin/bench_fip --out bench/results/fip.json
# Virtual platform (docs/vp.md, "Measured"): MIPS per quantum for 1 and 2 vECUs, 2-thread speedup, idle regime, qemu-system-arm reference; about two minutes.
build/bin/bench_vp --out bench/results/vp.json
# CAN bus (docs/vp-can.md, "Benchmark"): a saturated bus alone and two vECUs ping-ponging; under a minute.
build/bin/bench_can --out bench/results/can.json
# OSEK kernel (docs/osek.md, "Measured"): kernel latencies from the periodic3 trace, wall time per simulated second; seconds.
build/bin/bench_osek --out bench/results/osek.json
# vp.fmu (docs/vp-residual-bus.md, "Measured"): cost of a 2 ms step with two echo vECUs, in process and through FIP; seconds.
build/bin/bench_vp_fmu --out bench/results/vp_fmu.json
# Live view (docs/live.md, "Measured"): frames/s at real time, bytes per frame, cost of --live unpaced; ~20 s.
/usr/bin/python3 bench/live/bench_live.py --cosim build/bin/adas-cosim --system scenarios/city_driver.ssd --out bench/results/live.json
