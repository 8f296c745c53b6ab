#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) in build-fuzz/ and runs
# each for a fixed time, then prints per target the executions, executions per second and
# crashes. Exits non-zero when any target crashed (or failed to run).
#
#   fuzz/run.sh [SECONDS] [TARGET...]     SECONDS per target (default 60); all targets by default
#
# Each run starts from the committed seeds (fuzz/corpus/TARGET), the crashes found before
# (fuzz/regressions/TARGET) and what earlier runs in the same build directory found
# (build-fuzz/fuzz-corpus/TARGET, where new inputs go). A crash, leak,
# timeout or out-of-memory input is saved as build-fuzz/fuzz-artifacts/TARGET/crash-* (etc.);
# reproduce it with `build-fuzz/bin/TARGET FILE`. Environment: FCGRASP_FUZZ_BUILD_DIR (build-fuzz),
# FCGRASP_JOBS (build jobs, 2), FCGRASP_FUZZ_TIMEOUT (seconds one input may take, 20).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
build=${FCGRASP_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${FCGRASP_JOBS:-2}
timeout=${FCGRASP_FUZZ_TIMEOUT:-20}
all=(fuzz_load_pcd fuzz_load_ply fuzz_load_obj fuzz_load_stl fuzz_load_off fuzz_load_xyz
  fuzz_cloud fuzz_planner)
targets=("$@")
((${#targets[@]})) || targets=("${all[@]}")

# -O2 without NDEBUG: Eigen's and CGAL's assertions stay on (an out-of-range coefficient or a
# broken precondition is a finding too); line tables for the sanitizers' stack traces. No tests,
# no ROS build (fuzz_cloud compiles the message conversion against Debian's headers directly).
cmake -S . -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=None -DCMAKE_C_FLAGS="-O2 -gline-tables-only" \
  -DCMAKE_CXX_FLAGS="-O2 -gline-tables-only" -DFCGRASP_BUILD_FUZZERS=ON \
  -DFCGRASP_BUILD_TESTS=OFF -DBUILD_TESTING=OFF -DFCGRASP_BUILD_ROS=OFF >/dev/null
# A catkin workspace linking this tree must not descend into the build directory.
touch "$build/CATKIN_IGNORE"
cmake --build "$build" -j"$jobs" --target "${targets[@]}"

# Leaks are findings too, but PCL's OpenMP thread pool keeps its memory until exit.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

status=0
summary=()
for t in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$t"
  artifacts="$build/fuzz-artifacts/$t"
  log="$build/fuzz-logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  rm -f "$artifacts"/*
  dict=()
  case $t in
    fuzz_load_*) dict=(-dict=fuzz/dict/${t#fuzz_load_}.dict) ;;
    fuzz_cloud) dict=(-dict=fuzz/dict/cloud.dict) ;;
  esac
  seeds=("fuzz/corpus/$t")
  [ -d "fuzz/regressions/$t" ] && seeds+=("fuzz/regressions/$t")
  echo "fuzz/run.sh: $t for $seconds s (log $log)"
  rc=0
  "$build/bin/$t" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2560 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" "$corpus" "${seeds[@]}" \
    >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  crashes=$(find "$artifacts" -type f | wc -l)
  if ((rc != 0 && crashes == 0)); then crashes="? (exit $rc)"; fi
  summary+=("$(printf '%-15s %8s s %12s %9s %s' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "$crashes")")
  if ((rc != 0)) || [ "$crashes" != 0 ]; then
    status=1
    echo "fuzz/run.sh: $t FAILED (exit $rc); its log ends:"
    grep -E "ERROR|SUMMARY|invariant violated|Test unit written|deadly signal" "$log" | head -20 || true
    tail -n 30 "$log"
    find "$artifacts" -type f -printf '  input: %p\n'
  fi
done

echo
printf '%-15s %10s %12s %9s %s\n' target time executions execs/s crashes
printf '%s\n' "${summary[@]}"
exit $status
