#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, write results to results/<run>/.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/demo.sh [SCENARIO.ssd]"
  echo "The main job: setup, build, run the default scenario (scenarios/city_scd.ssd: 60 s in the city with SUMO"
  echo "traffic, the ODE car, the driver model, LKA and ATC as OSEK tasks on two vECUs over CAN) or SCENARIO.ssd"
  echo "into results/<run>/, then report. 'adas-cosim run' writes results.csv, summary.json, drive.log (scenarios"
  echo "with a driver) and for vp scenarios can0.log (candump), vp_stats.json and the vECUs' task traces"
  echo "(<sc>_<ecu>.trace.csv with their names, <sc>_<ecu>.names.json); 'adas-cosim report' adds each trace's timing"
  echo "report (<sc>_<ecu>.tasks.json, .tasks.txt), the PNGs (lane_position, lka_steer, engine_speed, gear, clutch,"
  echo "vp_speed, tasks, plot) and report.md."
  exit 0
fi
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
scenario=${1:-scenarios/city_scd.ssd}
out=results/$(basename "$scenario" .ssd)
build/bin/adas-cosim run "$scenario" --out "$out"
# The paper-style figures, the task timing reports, report.md and the overview plot.png (docs/report.md).
build/bin/adas-cosim report "$out"
echo "demo: results in $out/:"
ls "$out"
