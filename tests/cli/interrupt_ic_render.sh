#!/usr/bin/env bash
# Ctrl-C during the irradiance cache's build: once the build has made records (its progress line
# counts them), SIGINT must stop it after the current batch, finish the image from the records made
# (pixels they do not reach get the counted fallback), write it and exit with 130.
#
#   bash interrupt_ic_render.sh ICVK WORKDIR
set -u
source "$(dirname "$0")/interrupt_lib.sh"
exe=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1

# a = 0.02 at 256x256 asks for tens of thousands of records: minutes of work on lavapipe.
ICVK_PROGRESS=plain "$exe" render cornell-box --method ic --ic-accuracy 0.02 --ic-min-px 0.5 --resolution 256x256 \
  --spp 1 -o out.exr >stdout.txt 2>stderr.txt &
pid=$!

wait_for_progress 'ic records .* [1-9][0-9]* records'
interrupt_and_expect_130
[ -s out.exr ] || fail "out.exr was not written"
grep -Eq 'interrupted during the cache build after [1-9][0-9]* records in [1-9] levels .*; wrote out.exr' stderr.txt ||
  fail "stderr does not say how far the build got"
echo "ok: exit 130, $(grep -Eo 'after [0-9]+ records in [0-9]+ levels' stderr.txt)"
