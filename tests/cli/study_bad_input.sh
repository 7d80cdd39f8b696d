#!/usr/bin/env bash
# Bad input to `icvk diff`, `icvk reference` and `icvk study`: each must fail with a message that
# names the problem (and the file), never crash or write garbage. Usage: study_bad_input.sh ICVK WORKDIR
set -uo pipefail
icvk=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export ICVK_PROGRESS=off ICVK_CACHE_DIR="$work/cache"
failures=0
# expect_failure REGEX ARGS...: icvk must exit 1..125 and print something matching REGEX.
expect_failure() {
  local regex=$1
  shift
  local out rc
  out=$("$icvk" "$@" 2>&1)
  rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -gt 125 ]; then
    echo "FAIL: icvk $* exited $rc"; echo "$out"; failures=$((failures + 1))
  elif ! grep -Eq "$regex" <<<"$out"; then
    echo "FAIL: icvk $*: no match for /$regex/ in:"; echo "$out"; failures=$((failures + 1))
  fi
}

"$icvk" -q render cornell-box --resolution 16x16 --spp 2 -o a16.exr
"$icvk" -q render cornell-box --resolution 20x16 --spp 2 -o a20.exr
printf 'not an exr' > junk.exr

expect_failure "images differ in size: 20x16x3 vs reference 16x16x3" diff a20.exr a16.exr
expect_failure "a16.exr: no layer 'nope'" diff a16.exr a16.exr --layer nope
expect_failure "crop '1,2' is not X,Y,W,H" diff a16.exr a16.exr --crop 1,2
expect_failure "crop 10,10,8,8 is not inside the 16x16 image" diff a16.exr a16.exr --crop 10,10,8,8
expect_failure "junk.exr" diff junk.exr a16.exr
expect_failure "missing.exr|does not exist|File does not exist" diff missing.exr a16.exr
expect_failure "excludes" reference cornell-box --spp 32 --rel-error 0.1 -o r.exr
expect_failure "no-such-dir/r.exr" reference cornell-box --spp 32 -o no-such-dir/r.exr
expect_failure "unknown method 'ic-bogus'" study cornell-box --methods pt,ic-bogus --out s
expect_failure "no scene named 'no-such-scene'" study no-such-scene --out s2
# A plain render as the reference works, without the z-test, and says why.
out=$("$icvk" diff a16.exr a16.exr 2>&1) || { echo "FAIL: diff with a plain reference: $out"; failures=$((failures + 1)); }
grep -q "z-test        n/a" <<<"$out" || { echo "FAIL: no n/a z-test: $out"; failures=$((failures + 1)); }
# Nothing half-written was left: no r.exr, no temporary files.
leftover=$(ls -A | grep -Ev '^(a16.exr|a20.exr|junk.exr|cache)$' || true)
[ -z "$leftover" ] || { echo "FAIL: files left behind: $leftover"; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] && echo "study bad input: ok"
exit "$failures"
