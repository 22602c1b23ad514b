#!/usr/bin/env bash
# The mixed-traffic stress run (docs/stress.md): scenarios/city_stress_scd.ssd into results/city_stress_scd/, then
# the ego/traffic event report (scripts/drive_metrics.py: metrics.json, metrics.md) and a plot.
set -euo pipefail
usage() {
  cat <<'EOF'
usage: scripts/stress.sh [--stop SECONDS] [--scale SCALE] [--out DIR] [--no-build] [-- ADAS-COSIM-RUN-OPTIONS...]
The mixed-traffic stress test: the city with over 5000 background vehicles (cars, trucks, buses, motorcycles,
bicycles; SUMO every 100 ms), the ego car driven by the driver model with LKA and ATC as OSEK tasks on two vECUs
(SCD). Builds the targets it needs into build/ (unless --no-build), runs scenarios/city_stress_scd.ssd and writes
into results/city_stress_scd/ (or DIR): results.csv, summary.json (wall time, real-time factor), drive.log,
can0.log, vp_stats.json, metrics.json and metrics.md (min gap to the leader, lane departures, red-light violations,
collisions of the ego; teleports, collisions, peak/mean vehicles and mean speed of the traffic) and plot.png.
  --stop SECONDS   simulated time (default: the scenario's, 90 s)
  --scale SCALE    traffic.scale (default: the scenario's, 1 = the stress demand)
  --out DIR        results directory (default results/city_stress_scd)
  --no-build       use build/ as it is
EOF
}
cd "$(dirname "$0")/.."
out=results/city_stress_scd
build=1
run_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --stop) run_args+=(--stop "$2"); shift 2 ;;
    --scale) run_args+=(--param "traffic.scale=$2"); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --) shift; run_args+=("$@"); break ;;
    *) echo "stress.sh: unknown option '$1' (see scripts/stress.sh --help)" >&2; exit 2 ;;
  esac
done
if [ "$build" = 1 ]; then
  build_dir=${BUILD_DIR:-build}
  [ -f "$build_dir/CMakeCache.txt" ] || cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
  cmake --build "$build_dir" -j "${JOBS:-$(nproc)}" --target adas-cosim traffic_fmu vehicle_fmu driver_fmu vp_fmu \
    fw_sc_scd_ecu1 fw_sc_scd_ecu2 sumo_nets
fi
mkdir -p "$out"
# drive.log, can0.log, vp_stats.json and the task traces: a run writes them into its --out (docs/master.md "Outputs").
build/bin/adas-cosim run scenarios/city_stress_scd.ssd --out "$out" "${run_args[@]}"
/usr/bin/python3 scripts/drive_metrics.py "$out"
/usr/bin/python3 scripts/plot_results.py "$out" --columns vehicle.speed traffic.leader_gap traffic.tls_state \
  vehicle.lane_d_left vehicle.lane_d_right vp.steer_adas vehicle.gear traffic.vehicles traffic.mean_speed \
  traffic.collisions traffic.teleports
echo "stress: results in $out/"
