#!/usr/bin/env bash
# Runs each libFuzzer target for a fixed time, two at a time (one per core), from the one
# instrumented build (cmake/instrumented.cmake: clang, ASan + UBSan, libFuzzer coverage; the
# build that `./dev.sh test` runs the suite in), then prints per target the executions,
# executions per second and crashes. Exits non-zero when any target crashed (or failed to run).
#
#   fuzz/run.sh [SECONDS] [TARGET...]     SECONDS per target (default 60); all targets by default
#
# Each run starts from the committed seeds (fuzz/corpus/TARGET), the crashes found before
# (fuzz/regressions/TARGET) and what earlier runs in the same build directory found
# (BUILD/fuzz-corpus/TARGET, where new inputs go). A crash, leak, timeout or out-of-memory input
# is saved as BUILD/fuzz-artifacts/TARGET/crash-* (etc.); reproduce it with
# `BUILD/bin/TARGET FILE`. Environment: FCGRASP_FUZZ_BUILD_DIR (BUILD, default build-asan; it is
# configured here when it is not yet), FCGRASP_JOBS (build jobs, 2), FCGRASP_FUZZ_PARALLEL
# (targets run at once, 2), FCGRASP_FUZZ_TIMEOUT (seconds one input may take, 20).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
build=${FCGRASP_FUZZ_BUILD_DIR:-build-asan}
jobs=${FCGRASP_JOBS:-2}
parallel=${FCGRASP_FUZZ_PARALLEL:-2}
timeout=${FCGRASP_FUZZ_TIMEOUT:-20}
all=(fuzz_load_pcd fuzz_load_ply fuzz_load_obj fuzz_load_stl fuzz_load_off fuzz_load_xyz
  fuzz_cloud fuzz_planner)
targets=("$@")
((${#targets[@]})) || targets=("${all[@]}")

if ! grep -q '^FCGRASP_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  cmake -S . -B "$build" -G Ninja -C cmake/instrumented.cmake \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
fi
cmake --build "$build" -j"$jobs" --target "${targets[@]}"

# Leaks are findings too, but PCL's OpenMP thread pool keeps its memory until exit.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# One target: its log, and a line "EXECS RATE CRASHES RC" in BUILD/fuzz-logs/TARGET.result.
run_one() {
  local t=$1 corpus="$build/fuzz-corpus/$1" artifacts="$build/fuzz-artifacts/$1"
  local log="$build/fuzz-logs/$1.log" rc=0 dict=() seeds=("fuzz/corpus/$1")
  case $t in
    fuzz_load_*) dict=(-dict=fuzz/dict/${t#fuzz_load_}.dict) ;;
    fuzz_cloud) dict=(-dict=fuzz/dict/cloud.dict) ;;
  esac
  [ -d "fuzz/regressions/$t" ] && seeds+=("fuzz/regressions/$t")
  "$build/bin/$t" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2560 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" "$corpus" "${seeds[@]}" \
    >"$log" 2>&1 || rc=$?
  local execs rate crashes
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  # crash-, leak-, timeout- and oom- inputs fail the run; a slow-unit- one (over 10 s, under the
  # timeout) is kept for a look but is not a failure.
  crashes=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
    -o -name 'oom-*' \) | wc -l)
  local slow
  slow=$(find "$artifacts" -type f -name 'slow-unit-*' | wc -l)
  if ((slow > 0)); then echo "fuzz/run.sh: $t: $slow slow input(s) kept in $artifacts" >>"$log"; fi
  echo "${execs:-?} ${rate:-?} $crashes $rc" >"$build/fuzz-logs/$t.result"
}

mkdir -p "$build/fuzz-logs"
running=0
for t in "${targets[@]}"; do
  mkdir -p "$build/fuzz-corpus/$t" "$build/fuzz-artifacts/$t"
  rm -f "$build/fuzz-artifacts/$t"/* "$build/fuzz-logs/$t.result"
  echo "fuzz/run.sh: $t for $seconds s (log $build/fuzz-logs/$t.log)"
  run_one "$t" &
  running=$((running + 1))
  if ((running >= parallel)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

status=0
summary=()
for t in "${targets[@]}"; do
  read -r execs rate crashes rc <"$build/fuzz-logs/$t.result" || {
    execs='?' rate='?' crashes='?' rc=1
  }
  log="$build/fuzz-logs/$t.log"
  if ((rc != 0)) && [ "$crashes" = 0 ]; then crashes="? (exit $rc)"; fi
  summary+=("$(printf '%-15s %8s s %12s %9s %s' "$t" "$seconds" "$execs" "$rate" "$crashes")")
  if ((rc != 0)) || [ "$crashes" != 0 ]; then
    status=1
    echo "fuzz/run.sh: $t FAILED (exit $rc); its log ends:"
    grep -E "ERROR|SUMMARY|invariant violated|Test unit written|deadly signal" "$log" | head -20 || true
    tail -n 30 "$log"
    find "$build/fuzz-artifacts/$t" -type f -printf '  input: %p\n'
  fi
done

echo
printf '%-15s %10s %12s %9s %s\n' target time executions execs/s crashes
printf '%s\n' "${summary[@]}"
exit $status
