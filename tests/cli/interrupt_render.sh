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
source "$(dirname "$0")/interrupt_lib.sh"
exe=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1

"$exe" render cornell-box --spp 100000 --resolution 32x32 -o out.exr >stdout.txt 2>stderr.txt &
pid=$!

wait_for_progress '[1-9][0-9]*/100000 spp'
sleep 2
interrupt_and_expect_130
[ -s out.exr ] || fail "out.exr was not written"
[ "$(head -c 4 out.exr | od -An -tx1 | tr -d ' \n')" = 762f3101 ] || fail "out.exr is not an OpenEXR file"
grep -Eq 'interrupted after [1-9][0-9]* of 100000 samples; wrote out.exr' stderr.txt ||
  fail "stderr does not say how many samples were written"
leftover=$(ls -A | grep -v -x -e out.exr -e stdout.txt -e stderr.txt)
[ -z "$leftover" ] || fail "unexpected files left behind: $leftover"
echo "ok: exit 130, $(grep -Eo 'interrupted after [0-9]+ of 100000 samples' stderr.txt)"
