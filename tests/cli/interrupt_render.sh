#!/usr/bin/env bash
# Ctrl-C during `icvk render`: starts a render far too long to finish, waits until it is really
# rendering (its progress line shows a finished sample), then sends SIGINT. It must stop after the
# current sample, write the partial image and exit with 130.
#
#   bash interrupt_render.sh ICVK WORKDIR
#
# Robust on a slow machine: the interrupt is sent only once the first sample is done (waiting up to
# 120 s for it), and then 2 s later; a render that ignores it is killed after 60 s.
set -u
exe=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1

fail() {
  echo "FAIL: $*"
  echo "--- stdout:"; cat stdout.txt
  echo "--- stderr:"; cat stderr.txt
  exit 1
}

"$exe" render cornell-box --spp 100000 --resolution 32x32 -o out.exr >stdout.txt 2>stderr.txt &
pid=$!

started=0
for ((i = 0; i < 1200; ++i)); do
  if grep -Eq '[1-9][0-9]*/100000 spp' stderr.txt; then started=1; break; fi
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
if [ "$started" != 1 ]; then
  kill -KILL "$pid" 2>/dev/null
  wait "$pid"
  fail "the render did not finish a first sample within 120 s (or exited early)"
fi
sleep 2
kill -INT "$pid" || fail "the render exited before it was interrupted"

for ((i = 0; i < 600; ++i)); do
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$pid" 2>/dev/null; then
  kill -KILL "$pid"
  wait "$pid"
  fail "still running 60 s after SIGINT"
fi
wait "$pid"
rc=$?

[ "$rc" = 130 ] || fail "exit code $rc, expected 130"
[ -s out.exr ] || fail "out.exr was not written"
[ "$(head -c 4 out.exr | od -An -tx1 | tr -d ' \n')" = 762f3101 ] || fail "out.exr is not an OpenEXR file"
grep -Eq 'interrupted after [1-9][0-9]* of 100000 samples; wrote out.exr' stderr.txt ||
  fail "stderr does not say how many samples were written"
leftover=$(ls -A | grep -v -x -e out.exr -e stdout.txt -e stderr.txt)
[ -z "$leftover" ] || fail "unexpected files left behind: $leftover"
echo "ok: exit 130, $(grep -Eo 'interrupted after [0-9]+ of 100000 samples' stderr.txt)"
