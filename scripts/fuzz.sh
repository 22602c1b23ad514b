#!/usr/bin/env bash
# The libFuzzer campaigns of fuzz/ (docs/fuzzing.md): configures and builds the clang tree (build/fuzz,
# -DADAS_FUZZ=ON) and runs each target from its seed corpus for a number of executions or seconds, then prints the
# executions per target. A crash, sanitizer report, uncaught exception other than adas::error, time-out or memory
# blow-up stops that target; its input is saved under <build dir>/artifacts/<target>/ and the script exits 1.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: scripts/fuzz.sh [--time S | --runs N] [--build-dir DIR] [--no-build | --build-only] [--jobs J] [target...]
Builds the libFuzzer targets with clang (ASan + UBSan) and runs them; no target = all (fuzz/CMakeLists.txt).
  --time S       run each target for S seconds (default: 60)
  --runs N       run each target for N executions instead (the CTests use this)
  --build-dir D  the clang tree (default: build/fuzz)
  --no-build     use the targets already built in the tree
  --build-only   configure and build, run nothing
  --jobs J       targets run at the same time (default: 1), each on one core
New inputs that reach new code go to <build dir>/corpus/<target>/ (the seeds in fuzz/corpus/ are only read).
Prints one line per target: executions, exec/s, seconds, new corpus size, result; then the total.
EOF
}

root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build/fuzz"
time_s=60
runs=""
do_build=1
do_run=1
jobs=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --time) time_s="$2"; runs=""; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --build-dir) build="$(realpath -m "$2")"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --build-only) do_run=0; shift ;;
    --jobs) jobs="$2"; shift 2 ;;
    -*) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

if [ "$do_build" = 1 ]; then
  cc="$(command -v clang || true)"
  cxx="$(command -v clang++ || true)"
  if [ -z "$cc" ] || [ -z "$cxx" ]; then
    echo "fuzz.sh: clang not found: install clang and libclang-rt-14-dev (scripts/setup.sh)" >&2
    exit 2
  fi
  launcher=()
  if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  # -O1 with assertions on: the usual libFuzzer build (fast enough, and assert() failures are findings too).
  cmake -S "$root" -B "$build" -G Ninja -DADAS_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g" "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" \
    "${launcher[@]}" >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
  cmake --build "$build" --target fuzz_all -j "${BUILD_JOBS:-2}"
fi
[ "$do_run" = 1 ] || exit 0

if [ ! -f "$build/fuzz_targets.txt" ]; then
  echo "fuzz.sh: $build is not a fuzz tree (run without --no-build first)" >&2
  exit 2
fi
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets <"$build/fuzz_targets.txt"
fi

# run_target NAME: one libFuzzer run; writes its log to $build/logs/NAME.log and a summary line to NAME.result.
run_target() {
  local name="$1" bin="$build/bin/fuzz_$1"
  local log="$build/logs/$name.log" work="$build/corpus/$name" art="$build/artifacts/$name/"
  mkdir -p "$build/logs" "$work" "$art"
  if [ ! -x "$bin" ]; then
    echo "$name - - - - missing($bin)" >"$build/logs/$name.result"
    return
  fi
  local limit=(-max_total_time="$time_s")
  [ -n "$runs" ] && limit=(-runs="$runs")
  local dict=()
  [ -f "$root/fuzz/dict/$name.dict" ] && dict=(-dict="$root/fuzz/dict/$name.dict")
  local start end rc=0
  start=$(date +%s%N)
  # -timeout: an input that takes over 10 s is a hang; -rss_limit_mb: one that needs 2 GiB is a memory blow-up.
  "$bin" "${limit[@]}" "${dict[@]}" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$art" "$work" "$root/fuzz/corpus/$name" >"$log" 2>&1 || rc=$?
  end=$(date +%s%N)
  local execs rate units result=ok
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  units=$(find "$work" -type f | wc -l)
  [ "$rc" = 0 ] || result="FAILED(rc=$rc,see $log)"
  local ms=$(((end - start) / 1000000))
  printf '%s %s %s %d.%d %s %s\n' "$name" "${execs:-0}" "${rate:-0}" $((ms / 1000)) $((ms % 1000 / 100)) "$units" "$result" \
    >"$build/logs/$name.result"
}

mkdir -p "$build/logs"
running=0
for t in "${targets[@]}"; do
  rm -f "$build/logs/$t.result"
  if [ "$jobs" -le 1 ]; then
    run_target "$t"
  else
    run_target "$t" &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
  fi
done
wait

status=0
total=0
printf '%-18s %12s %8s %8s %7s  %s\n' target executions exec/s seconds corpus result
for t in "${targets[@]}"; do
  read -r name execs rate secs units result <"$build/logs/$t.result"
  printf '%-18s %12s %8s %8s %7s  %s\n' "$name" "$execs" "$rate" "$secs" "$units" "$result"
  [ "$result" = ok ] || status=1
  [[ "$execs" =~ ^[0-9]+$ ]] && total=$((total + execs))
done
echo "total executions: $total"
if [ "$status" != 0 ]; then
  echo "fuzz.sh: a target failed; the input that failed is in $build/artifacts/<target>/ (reproduce: $build/bin/fuzz_<target> FILE)" >&2
fi
exit "$status"
