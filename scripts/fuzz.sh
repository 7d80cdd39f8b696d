#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz; clang 14 with ASan and UBSan, the core only) and runs
# each for SECONDS (default 60), two at a time, on a copy of its committed seed corpus. Fails if
# any harness reports a finding (a crash, a sanitizer report, a leak, a timeout, an escaped
# exception); the input is then under build-fuzz/findings/. Prints the executions each one ran.
#   scripts/fuzz.sh [SECONDS]          time-bounded (what .ci/run does)
#   scripts/fuzz.sh --runs N           N executions per harness instead (docs/reliability.md's figures)
#   scripts/fuzz.sh ... -- ARGS        extra libFuzzer arguments
# A finding becomes a regression input: copy it to tests/fuzz/regressions/<harness>/ (the normal
# suite replays that folder: ctest -R fuzz.replay), fix the parser, and rerun.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
runs=""
extra=()
while (($#)); do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) seconds=$1; shift ;;
  esac
done

build_dir=${ICVK_FUZZ_BUILD_DIR:-build-fuzz}
harnesses=(scene_json obj cache_file reference_header gltf)
targets=()
for h in "${harnesses[@]}"; do targets+=("icvk_fuzz_$h"); done

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DICVK_FUZZ=ON -DICVK_BUILD_HOST=OFF >/dev/null
cmake --build "$build_dir" -j "${ICVK_JOBS:-$(nproc)}" --target "${targets[@]}"

# The harnesses write each input to a file (the parsers read files): on tmpfs that is 5x faster.
if [ -z "${TMPDIR:-}" ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
findings="$PWD/$build_dir/findings"
rm -rf "$findings" && mkdir -p "$findings"

run_one() {
  local h=$1 work="$build_dir/corpus/$1" log="$build_dir/fuzz-$1.log"
  mkdir -p "$work"
  local args=(-timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1
              "-artifact_prefix=$findings/$h-")
  [ -f "tests/fuzz/$h.dict" ] && args+=("-dict=tests/fuzz/$h.dict")
  if [ -n "$runs" ]; then args+=("-runs=$runs"); else args+=("-max_total_time=$seconds"); fi
  # New inputs go to the working corpus in the build tree; the committed seeds are only read.
  "$build_dir/tests/fuzz/icvk_fuzz_$h" "${args[@]}" "${extra[@]}" "$work" "tests/fuzz/corpus/$h" >"$log" 2>&1
}

status=0
pids=()
for h in "${harnesses[@]}"; do
  run_one "$h" &
  pids+=($!)
  if ((${#pids[@]} >= ${ICVK_JOBS:-$(nproc)})); then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done

printf '%-18s %12s %10s %8s %s\n' harness executions exec/s corpus result
for h in "${harnesses[@]}"; do
  log="$build_dir/fuzz-$h.log"
  n=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo "?")
  rate=$(grep -Eo 'stat::average_exec_per_sec: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo "?")
  size=$(find "$build_dir/corpus/$h" -type f | wc -l)
  if compgen -G "$findings/$h-*" >/dev/null || grep -Eq '^==[0-9]+==ERROR|runtime error:|deadly signal|escaped' "$log"; then
    result="FINDING (see $log and $findings/)"
    status=1
  else
    result=ok
  fi
  printf '%-18s %12s %10s %8s %s\n' "$h" "$n" "$rate" "$size" "$result"
done
exit $status
