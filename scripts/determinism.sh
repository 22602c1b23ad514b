#!/usr/bin/env bash
# Determinism of the default scenario over its full 60 s (docs/failure.md "Determinism"): scenarios/city_scd.ssd run
# with 1 and 2 master threads and 1 and 2 VP threads, and repeated; every results.csv, CAN trace, drive log and
# OSEK task trace must be byte for byte the first run's. CTest runs the same check over 5 s
# (tests/determinism/test_determinism.py).
set -euo pipefail
usage() {
  cat <<'USAGE'
usage: scripts/determinism.sh [--stop SECONDS] [--runs 1x1,2x2,2x2,1x2,2x1] [--keep DIR] [--no-build]
  --stop SECONDS  simulated time (default 60, the scenario's)
  --runs LIST     MASTERxVP host threads per run; the first is the reference (default 1x1,2x2,2x2,1x2,2x1)
  --keep DIR      keep every run's output in DIR (default: a temporary directory, removed)
  --no-build      use build/ as it is
Exit status 0 when every run is bit-identical to the first, 1 otherwise.
USAGE
}
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
build=1
args=(--stop 60)
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --stop) args+=(--stop "$2"); shift 2 ;;
    --runs) args+=(--runs "$2"); shift 2 ;;
    --keep) args+=(--keep "$2"); shift 2 ;;
    --no-build) build=0; shift ;;
    *) echo "determinism.sh: unknown option '$1' (see scripts/determinism.sh --help)" >&2; exit 2 ;;
  esac
done
if [ "$build" = 1 ]; then
  [ -f "$build_dir/CMakeCache.txt" ] || cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
  cmake --build "$build_dir" -j "${JOBS:-$(nproc)}" --target adas-cosim traffic_fmu vehicle_fmu driver_fmu vp_fmu \
    fw_sc_scd_ecu1 fw_sc_scd_ecu2 sumo_nets
fi
build_abs=$(cd "$build_dir" && pwd)
exec /usr/bin/python3 tests/determinism/test_determinism.py --cosim "$build_abs/bin/adas-cosim" \
  --fmu-dir "$build_abs/fmus" --firmware-dir "$build_abs/firmware" "${args[@]}"
