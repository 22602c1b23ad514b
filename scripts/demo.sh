#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, write results to results/<run>/.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/demo.sh [SCENARIO.ssd]"
  echo "The main job: setup, build, run the default scenario (or SCENARIO.ssd) into results/<run>/ with plots."
  exit 0
fi
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
scenario=${1:-scenarios/vehicle_country.ssd}
run=$(basename "$scenario" .ssd)
out=results/$run
build/bin/adas-cosim run "$scenario" --out "$out"
# Debian's python3 (with python3-matplotlib), not whatever python3 is first on PATH.
if [ "$scenario" = scenarios/vehicle_country.ssd ]; then
  /usr/bin/python3 scripts/plot_results.py "$out" --columns vehicle.speed vehicle.engine_rpm vehicle.gear \
    vehicle.lane_d_left vehicle.lane_d_right vehicle.veh_road_angle driver.steer_driver traffic.leader_gap traffic.vehicles
else
  /usr/bin/python3 scripts/plot_results.py "$out"
fi
echo "demo: results in $out/ (results.csv, summary.json, plot.png)"
