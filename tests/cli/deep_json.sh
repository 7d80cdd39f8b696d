#!/usr/bin/env bash
# A small (200 kB) but deeply nested scene JSON must be rejected quickly and with a message naming
# the file, in bounded memory: 100000 nested arrays are ~10 MB as parsed JSON, so the run gets a
# 2 GB address-space limit and 60 s.
#
#   bash deep_json.sh ICVK WORKDIR
set -u
exe=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1

depth=100000
{
  printf '{"sky": {"radiance": 1}, "meshes": [], "description": '
  head -c "$depth" /dev/zero | tr '\0' '['
  head -c "$depth" /dev/zero | tr '\0' ']'
  printf '}\n'
} >deep.json

# Under ASan (scripts/test.sh --sanitize) the cap is left off: ASan reserves terabytes of address
# space for its shadow memory, and its own checks stand in for the bounded-memory one.
limit="ulimit -v 2000000"
[ -n "${ICVK_SANITIZED:-}" ] && limit=true
($limit && exec timeout -s KILL 60 "$exe" render deep.json -o out.exr) >stdout.txt 2>stderr.txt
rc=$?
fail() {
  echo "FAIL: $*"
  echo "--- stdout:"; cat stdout.txt
  echo "--- stderr:"; cat stderr.txt
  exit 1
}
[ "$rc" = 137 ] && fail "still running after 60 s (killed)"
[ "$rc" -ge 1 ] && [ "$rc" -le 125 ] || fail "exit code $rc, expected an ordinary failure"
grep -q 'deep\.json: ' stderr.txt || fail "the message does not name deep.json"
[ -e out.exr ] && fail "out.exr was written"
echo "ok: exit $rc: $(cat stderr.txt)"
