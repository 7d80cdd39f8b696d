#!/usr/bin/env bash
# Injected faults (docs/reliability.md), each a check of its own; the first failing one ends the
# script. Usage: fault_injection.sh ICVK WORKDIR [CHECK ...]  (no CHECK: all of them)
#   gpu_timeout    a submission past ICVK_GPU_TIMEOUT_S names the stuck pass; the process exits 1
#                  cleanly (validation on, no message), writing nothing
#   device_memory  an image too big for ICVK_DEVICE_MEMORY_LIMIT_MB names the buffer, its size and
#                  what was in use, and writes nothing
#   full_disk      a file-size limit (ulimit -f) during EXR, PNG, stats, cache and study writes:
#                  each old file kept whole, no partial or temporary file left
#   interrupt      SIGINT at every phase (ICVK_FAULT_INTERRUPT): exit 130, and each output either
#                  absent or complete and readable, never a partial or temporary file
set -u
exe=$1
dir=$2
shift 2
checks=("$@")
((${#checks[@]})) || checks=(gpu_timeout device_memory full_disk interrupt)
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
export ICVK_PROGRESS=off

fail() {
  echo "FAIL [$check]: $*"
  for f in stdout.txt stderr.txt; do [ -f "$f" ] && { echo "--- $f:"; cat "$f"; }; done
  exit 1
}
# Runs icvk with the arguments given; its exit code in $rc, its output in stdout.txt/stderr.txt.
run() {
  "$exe" "$@" >stdout.txt 2>stderr.txt
  rc=$?
}
expect_rc() { [ "$rc" = "$1" ] || fail "exit code $rc, expected $1"; }
expect_stderr() { grep -Eq "$1" stderr.txt || fail "stderr does not match '$1'"; }
no_temporary_files() {
  local left
  left=$(find . -name '*.tmp-*')
  [ -z "$left" ] || fail "temporary files left: $left"
}
fresh() { rm -rf "$1" && mkdir -p "$1" && cd "$1" || exit 1; }

check_gpu_timeout() {
  fresh "$dir/gpu_timeout"
  # 1 ms: far shorter than any pass at 128x128 on any device; the render setup's first pass stalls.
  ICVK_GPU_TIMEOUT_S=0.001 run --validation render cornell-box --resolution 128x128 --spp 16 -o out.exr
  expect_rc 1
  expect_stderr "did not finish within 0\.001.* s \(stuck in pass '[a-z ]+'\)"
  expect_stderr "ICVK_GPU_TIMEOUT_S raises the limit"
  ! grep -Eq "VUID|Validation Error|validation error" stderr.txt || fail "validation messages during the clean exit"
  [ ! -e out.exr ] || fail "out.exr written after a timeout"
  no_temporary_files
}

check_device_memory() {
  fresh "$dir/device_memory"
  ICVK_DEVICE_MEMORY_LIMIT_MB=4 run render cornell-box --resolution 1024x1024 --spp 1 -o out.exr
  expect_rc 1
  expect_stderr "out of GPU memory allocating (buffer|image) '[^']+' \([0-9]+ MiB, with [0-9]+ MiB already in use of the 4 MiB limit ICVK_DEVICE_MEMORY_LIMIT_MB sets\)"
  [ ! -e out.exr ] || fail "out.exr written without the memory to render it"
  # A render small enough fits within the same limit: the failure was the large image's.
  ICVK_DEVICE_MEMORY_LIMIT_MB=4 run render cornell-box --resolution 16x16 --spp 1 -o small.exr
  expect_rc 0
  no_temporary_files
}

# Each output kept whole when a write passes the file-size limit: `old` is what was there.
full_disk_case() {
  local name=$1 kib=$2 target=$3
  shift 3
  echo "old $name" >"$target"
  cp "$target" old.bak
  (ulimit -f "$kib" && exec "$exe" "$@") >stdout.txt 2>stderr.txt
  rc=$?
  expect_rc 1
  expect_stderr "$target: .*(File too large|cannot write)"
  cmp -s "$target" old.bak || fail "$name: $target was changed by the failed write"
  no_temporary_files
}

check_full_disk() {
  fresh "$dir/full_disk"
  # Sizes: the 64x64 EXR is about 70 KiB, the PNG about 9 KiB, a 16x16 cache 50 KiB; 4 KiB stops each.
  full_disk_case exr 4 out.exr render cornell-box --resolution 64x64 --spp 1 -o out.exr
  full_disk_case png 4 out.png render cornell-box --resolution 64x64 --spp 1 -o out.png
  full_disk_case cache 4 c.iccache render cornell-box --resolution 16x16 --spp 1 --method ic -o small.png --cache-out c.iccache
  full_disk_case stats 1 stats.json render cornell-box --resolution 8x8 --spp 1 -o tiny.png --stats-json stats.json \
    --method ic --ic-rays 64
  # A study writes its reference into the cache directory, then images, CSV, JSON and the report:
  # the first write past the limit fails, and the file it names must be what it was before.
  export ICVK_CACHE_DIR=$PWD/cache
  mkdir -p study
  for f in results.csv results.json report.html; do echo "old $f" >"study/$f"; done
  cp -r study study.old
  local pass
  for pass in reference outputs; do
    (ulimit -f 4 && exec "$exe" -q study cornell-box --resolution 16x16 --methods pt --spp 1,2 --reference-max-spp 16 \
       --out study) >stdout.txt 2>stderr.txt
    rc=$?
    check="full_disk study ($pass)"
    expect_rc 1
    expect_stderr ": cannot write: File too large"
    local named
    named=$(sed -n 's/^icvk: error: \(.*\): cannot write: File too large.*/\1/p' stderr.txt | head -1)
    [ -n "$named" ] || fail "the error names no file"
    case $pass in
      reference) [[ $named == */cache/* ]] || fail "expected the reference write to fail first, got $named" ;;
      outputs) [[ $named == *study/* ]] || fail "expected a study output to fail, got $named" ;;
    esac
    local old="study.old/${named##*study/}"
    if [ -f "$old" ]; then
      cmp -s "$named" "$old" || fail "$named was changed by the failed write"
    else
      [ ! -e "$named" ] || fail "$named was left behind by the failed write"
    fi
    no_temporary_files
    # The reference, cached by a study without the limit, lets the second pass reach the outputs.
    [ $pass = reference ] && ICVK_PROGRESS=off "$exe" -q study cornell-box --resolution 16x16 --methods pt --spp 1 \
       --reference-max-spp 16 --out warm >/dev/null 2>&1
  done
}

# The phases a render passes through (src/util/fault.h), and those an ic render adds.
check_interrupt() {
  local phase method
  for method in pt ic; do
    local phases=(load bvh write)
    [ $method = ic ] && phases=(load bvh direct level:1 level:2 splat write)
    for phase in "${phases[@]}"; do
      fresh "$dir/interrupt/$method-${phase/:/-}"
      local args=(render cornell-box --resolution 32x32 --spp 2 --method $method -o out.exr)
      [ $method = ic ] && args+=(--cache-out c.iccache)
      ICVK_FAULT_INTERRUPT=$phase run "${args[@]}"
      check="interrupt $method at $phase"
      expect_rc 130
      expect_stderr "interrupted"
      if [ -e out.exr ]; then
        "$exe" diff out.exr out.exr >diff.txt 2>&1 || fail "out.exr is not a readable image: $(cat diff.txt)"
        grep -q "values  *3072" diff.txt || fail "out.exr is not the whole 32x32 image: $(cat diff.txt)"
      fi
      if [ -e c.iccache ]; then
        "$exe" cache info c.iccache >info.txt 2>&1 || fail "c.iccache is not a valid cache file: $(cat info.txt)"
      fi
      case $phase in
        load | bvh) [ ! -e out.exr ] || fail "an image written though no pass ran" ;;
        splat | write) [ -e out.exr ] || fail "no image, though the render had finished" ;;
      esac
      no_temporary_files
    done
  done
}

for check in "${checks[@]}"; do
  "check_$check"
  echo "ok: $check"
done
