#!/usr/bin/env bash
# Ctrl-C during the irradiance cache's build: once the build has made records (its progress line
# counts them), SIGINT must stop it after the current batch, finish the image from the records made
# (pixels they do not reach get the counted fallback), write it and exit with 130.
#
#   bash interrupt_ic_render.sh ICVK WORKDIR
set -u
exe=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1

fail() {
  echo "FAIL: $*"
  echo "--- stderr:"; cat stderr.txt
  exit 1
}

# a = 0.02 at 256x256 asks for tens of thousands of records: minutes of work on lavapipe.
ICVK_PROGRESS=plain "$exe" render cornell-box --method ic --ic-accuracy 0.02 --ic-min-px 0.5 --resolution 256x256 \
  --spp 1 -o out.exr >stdout.txt 2>stderr.txt &
pid=$!

started=0
for ((i = 0; i < 1200; ++i)); do
  if grep -Eq 'ic records .* [1-9][0-9]* records' stderr.txt; then started=1; break; fi
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
if [ "$started" != 1 ]; then
  kill -KILL "$pid" 2>/dev/null
  wait "$pid"
  fail "the cache build did not report records within 120 s (or exited early)"
fi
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
grep -Eq 'interrupted during the cache build after [1-9][0-9]* records in [1-9] levels .*; wrote out.exr' stderr.txt ||
  fail "stderr does not say how far the build got"
echo "ok: exit 130, $(grep -Eo 'after [0-9]+ records in [0-9]+ levels' stderr.txt)"
