#!/usr/bin/env bash
# Sanitizer builds (docs/sanitizers.md): configures build-asan/ (ASan + UBSan) or build-tsan/ (TSan), builds,
# and runs CTest there with the sanitizer runtime options and the repo's suppression files (tests/sanitizers/).
set -euo pipefail
usage() {
  echo "usage: scripts/sanitize.sh asan|tsan [--ci|--parallel] [ctest args...]"
  echo "  asan        ASan + UBSan build in build-asan/ (LeakSanitizer on), every report fails the test"
  echo "  tsan        TSan build in build-tsan/"
  echo "  --ci        only the subset CI runs (host parsers, master, FIP, OSEK host, VP units; docs/sanitizers.md)"
  echo "  --parallel  only the tests of the parallel master and the parallel VP (the TSan targets)"
  echo "Extra args go to ctest (e.g. -R 'Fip|Execution'); without them every built test runs."
  echo "TARGETS (space-separated) builds only those targets instead of everything; JOBS sets the parallelism;"
  echo "BUILD_DIR overrides the build directory. ccache is used when installed."
}
if [ $# -lt 1 ] || [ "$1" = "--help" ] || [ "$1" = "-h" ]; then
  usage
  exit 0
fi
kind=$1
shift
cd "$(dirname "$0")/.."
root=$PWD
supp=$root/tests/sanitizers
case "$kind" in
  asan)
    sanitize="address;undefined"
    build_dir=${BUILD_DIR:-build-asan}
    ;;
  tsan)
    sanitize="thread"
    build_dir=${BUILD_DIR:-build-tsan}
    ;;
  *)
    usage >&2
    exit 2
    ;;
esac
jobs=${JOBS:-$(nproc)}

# Subsets: the targets to build. Their tests are what ctest finds built; the tests of targets not built
# (<target>_NOT_BUILT) and the script-only checks (python, no sanitized code) are left out.
ci_targets=(test_fip_frame test_fip_values test_fip_transport test_fip_tool test_oil test_model_description
  test_fmu_package test_fmu_instance test_system_structure test_step_thread test_execution fmu_smoke)
parallel_targets=(test_step_thread test_execution test_live_server test_vp_determinism test_vp_quantum_keeper test_vp_can test_vp_firmware
  test_vp_platform_config test_vp_run)
subset_exclude='_NOT_BUILT$|^fuzz_|^(sumo_nets_sources_up_to_date|sc_scenarios_up_to_date|drive_metrics|live_city_driver|live_browser|live_city_scd|city_stress_scd_short|determinism_city_scd|route_end_city_short|route_end_country_short|nets_import|adas_metrics|catalogue_up_to_date|adas_cosim_test|broken_firmware|resim|catalogue_short|vehicle_manoeuvres)$|^long_|^own_network_'
subset=()
case "${1:-}" in
  --ci) subset=("${ci_targets[@]}"); shift ;;
  --parallel) subset=("${parallel_targets[@]}"); shift ;;
esac

launcher=()
if command -v ccache >/dev/null && [ -z "${CCACHE_DISABLE:-}" ]; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
# Benchmarks measure speed, which a sanitizer changes by 2-15x: they are not built here.
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DADAS_SANITIZE=$sanitize" \
  -DADAS_BUILD_BENCH=OFF "${launcher[@]}"
if [ ${#subset[@]} -gt 0 ]; then
  cmake --build "$build_dir" -j "$jobs" --target "${subset[@]}"
elif [ -n "${TARGETS:-}" ]; then
  # shellcheck disable=SC2086 # TARGETS is a list of target names
  cmake --build "$build_dir" -j "$jobs" --target $TARGETS
else
  cmake --build "$build_dir" -j "$jobs"
fi

# halt_on_error: the first report ends the process with an error, so a test cannot pass over one.
# The children (tool processes, SUMO through libsumo, FMUs in the master) inherit these variables.
# Every report goes to a file of its own in $reports (log_path, named <kind>.<program>.<pid>): a tool process's report
# would otherwise only show as a warning in its FMU's log (the master survives a tool that exits with an error), and a
# test could pass over it. After CTest, any file there fails the run.
reports="$root/$build_dir/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
log="log_exe_name=1:log_path=$reports/$kind"
case "$kind" in
  asan)
    export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1:detect_odr_violation=0:$log${ASAN_EXTRA:+:$ASAN_EXTRA}"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp:$log"
    export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
    ;;
  tsan)
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp:$log${TSAN_EXTRA:+:$TSAN_EXTRA}"
    ;;
esac
cd "$build_dir"

ctest_args=()
if [ ${#subset[@]} -gt 0 ] || [ -n "${TARGETS:-}" ]; then
  # fmu_smoke is a plain CTest test (no gtest discovery): left out when its program was not built.
  [ -x bin/fmu_smoke ] || subset_exclude="$subset_exclude|^fmu_smoke\$"
  ctest_args=(-E "$subset_exclude")
fi
status=0
ctest --output-on-failure -j "$jobs" --timeout 600 "${ctest_args[@]}" "$@" || status=$?

shopt -s nullglob
found=("$reports"/*)
if [ ${#found[@]} -gt 0 ]; then
  echo "sanitize.sh: ${#found[@]} sanitizer report(s) in $reports (a failed test above may be one of them):" >&2
  for f in "${found[@]}"; do
    echo "---- $(basename "$f")" >&2
    head -n 40 "$f" >&2
  done
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "sanitize.sh: CTest failed (exit $status) with no sanitizer report: the failures above are the tests' own" >&2
else
  echo "sanitize.sh: no sanitizer report"
fi
exit "$status"
