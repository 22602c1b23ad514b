#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, write results to results/<run>/.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/demo.sh [SCENARIO.ssd]"
  echo "The main job: setup, build, run the default scenario (scenarios/catalogue/country_curves/scd.ssd: 100 s on the"
  echo "country road from standstill through its S-curves, SUMO traffic, the ODE car, the driver's hands off, LKA and"
  echo "ATC as OSEK tasks on two vECUs over CAN) or SCENARIO.ssd into results/<run>/, then report and, for a"
  echo "catalogue entry (a criteria.txt beside it), its verdicts. 'adas-cosim run' writes results.csv, summary.json, drive.log (scenarios"
  echo "with a driver) and for vp scenarios can0.log (candump), vp_stats.json and the vECUs' task traces"
  echo "(<sc>_<ecu>.trace.csv with their names, <sc>_<ecu>.names.json); 'adas-cosim report' adds each trace's timing"
  echo "report (<sc>_<ecu>.tasks.json, .tasks.txt), the PNGs (lane_position, lka_steer, engine_speed, gear, clutch,"
  echo "vp_speed, tasks, plot) and report.md."
  exit 0
fi
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
scenario=${1:-scenarios/catalogue/country_curves/scd.ssd}
dir=$(dirname "$scenario")
criteria="$dir/criteria.txt"
# A catalogue entry's scenarios are named by configuration (scd.ssd): its run is <entry>_<configuration>.
if [ -f "$criteria" ]; then
  out=results/$(basename "$dir")_$(basename "$scenario" .ssd)
else
  out=results/$(basename "$scenario" .ssd)
fi
build/bin/adas-cosim run "$scenario" --out "$out"
# The paper-style figures, the task timing reports, report.md and the overview plot.png (docs/report.md).
build/bin/adas-cosim report "$out"
status=0
if [ -f "$criteria" ]; then
  # The verdicts of the entry's criteria (docs/testing.md): metrics.json/.md, a plot per failing criterion.
  /usr/bin/python3 scripts/drive_metrics.py "$out" --criteria "$criteria" --plots "$out/criteria" > /dev/null || status=$?
  echo "demo: verdicts ($criteria; in $out/metrics.md):"
  sed -n '/^| group | criterion | result |/,$p' "$out/metrics.md"
fi
echo "demo: results in $out/:"
ls "$out"
exit $status
