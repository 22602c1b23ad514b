#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, write results to results/<run>/.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/demo.sh [SCENARIO.ssd]"
  echo "The main job: setup, build, run the default scenario (scenarios/city_scd.ssd: 60 s in the city with SUMO"
  echo "traffic, the ODE car, the driver model, LKA and ATC as OSEK tasks on two vECUs over CAN) or SCENARIO.ssd"
  echo "into results/<run>/: results.csv, summary.json, drive.log, the report's PNGs (lane_position, lka_steer,"
  echo "engine_speed, gear, clutch, vp_speed, tasks, plot) with report.md, and for vp scenarios can0.log (candump), vp_stats.json"
  echo "and the vECUs' task traces with their timing reports."
  exit 0
fi
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
scenario=${1:-scenarios/city_scd.ssd}
run=$(basename "$scenario" .ssd)
out=results/$run
mkdir -p "$out"
args=(--out "$out")
# The drive log (replay it with --replay) when the scenario has a driver component; the CAN trace for vp.fmu.
grep -q 'build/fmus/driver.fmu' "$scenario" && args+=(--record-drive "$out/drive.log")
uses_vp=0
if grep -q 'build/fmus/vp.fmu' "$scenario"; then
  uses_vp=1
  args+=(--param "vp.can_trace=$out/can0.log" --param "vp.stats_file=$out/vp_stats.json")
fi
build/bin/adas-cosim run "$scenario" "${args[@]}"
# OSEK task traces: the platform files of the configurations write them to build/<sc>_<ecu>.trace.csv; with each
# its task and ISR names (oil-gen's os_cfg-names.json) and its timing report.
if [ "$uses_vp" = 1 ]; then
  sc=${run##*_}
  for trace in build/"$sc"_*.trace.csv build/"$sc".trace.csv; do
    [ -f "$trace" ] || continue
    ecu=$(basename "$trace" .trace.csv)
    cp "$trace" "$out/"
    names=build/firmware/osek/sc_$ecu/os_cfg-names.json
    [ -f "$names" ] || continue
    cp "$names" "$out/$ecu.names.json"
    /usr/bin/python3 scripts/task_trace.py "$out/$ecu.trace.csv" --names "$names" --json "$out/$ecu.tasks.json" \
      > "$out/$ecu.tasks.txt"
  done
fi
# The paper-style figures, report.md and the overview plot.png (docs/report.md).
build/bin/adas-cosim report "$out"
echo "demo: results in $out/:"
ls "$out"
