#!/usr/bin/env bash
# Cache files end to end (docs/cache-file.md) on a tiny Cornell box: --cache-out, then
# --cache-in --ic-reuse-only with the same seed gives the same image bits; --cache-in alone adds no
# records for the same camera; `icvk cache info` and `dump --csv` agree with the file; another
# scene, other settings, truncated and corrupted files, and misused options are clear errors with
# exit code 1. Radiance records (the glossy box) the same way, with their coefficients, and records
# of another order or kind refused. Usage: cache_file_cli.sh ICVK WORKDIR
set -euo pipefail
icvk=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export ICVK_PROGRESS=off
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_error REGEX ARGS...: icvk must exit with 1 and print REGEX (extended) on stderr.
expect_error() {
  local regex=$1
  shift
  local rc=0
  "$icvk" "$@" > out.txt 2> err.txt || rc=$?
  [ "$rc" -eq 1 ] || fail "exit code $rc, not 1, for: $* (stderr: $(cat err.txt))"
  grep -Eq -- "$regex" err.txt || fail "no /$regex/ in the error of: $* (stderr: $(cat err.txt))"
}

box=(cornell-box --method ic --resolution 32x32 --seed 7 --spp 4)
"$icvk" -q render "${box[@]}" -o a.exr --cache-out box.icc --stats-json a.json
[ -s box.icc ] || fail "no cache file written"
records=$(python3 -c "import json; print(json.load(open('a.json'))['ic']['records'])")
[ "$records" -gt 0 ] || fail "the first render made no records"
python3 - "$records" <<'PY' || fail "cache file size"
import os, sys
n = int(sys.argv[1])
assert os.path.getsize("box.icc") == 224 + 256 * n, (os.path.getsize("box.icc"), n)
PY

# The loaded records only, the same seed: the same bits in every layer (the EXR files are equal).
"$icvk" -q render "${box[@]}" -o b.exr --cache-in box.icc --ic-reuse-only --stats-json b.json
for layer in "" irradiance coverage indirect records; do
  "$icvk" diff b.exr a.exr --layer "$layer" --json "m.json" > /dev/null
  python3 -c "import json; d=json.load(open('m.json')); assert d['max_error'] == 0 and d['nonfinite'] == 0 and d['values'] > 0, d" \
    || fail "layer '$layer' differs after --cache-in --ic-reuse-only"
done
cmp -s a.exr b.exr || fail "the EXR files differ after --cache-in --ic-reuse-only"
python3 - "$records" <<'PY' || fail "reuse-only stats"
import json, sys
ic = json.load(open("b.json"))["ic"]
assert ic["records"] == int(sys.argv[1]) and ic["initial_records"] == int(sys.argv[1]), ic
assert ic["gather_rays"] == 0, ic
PY

# --cache-in alone for the same camera: the loaded records already cover every pixel.
"$icvk" -q render "${box[@]}" -o c.exr --cache-in box.icc --cache-out c.icc --stats-json c.json
python3 - "$records" <<'PY' || fail "--cache-in added records for the same camera"
import json, sys
ic = json.load(open("c.json"))["ic"]
assert ic["initial_records"] == int(sys.argv[1]) and ic["records"] == int(sys.argv[1]), ic
PY
cmp -s box.icc c.icc || fail "the records written back differ from the ones loaded"

# A larger image: --ic-reuse-only adds nothing; without it the build fills the gaps the loaded
# records leave at the finer pixel scale.
wide=(cornell-box --method ic --resolution 64x64 --seed 7 --spp 1 --cache-in box.icc)
"$icvk" -q render "${wide[@]}" --ic-reuse-only -o w1.exr --stats-json w1.json
"$icvk" -q render "${wide[@]}" -o w2.exr --stats-json w2.json
python3 - "$records" <<'PY' || fail "records added for another image size"
import json, sys
n = int(sys.argv[1])
only, grown = json.load(open("w1.json"))["ic"], json.load(open("w2.json"))["ic"]
assert only["records"] == n and only["initial_records"] == n and only["gather_rays"] == 0, only
assert grown["initial_records"] == n and grown["records"] > n and grown["gather_rays"] > 0, grown
PY

# info and dump.
"$icvk" cache info box.icc > info.txt
for word in "format       version 4" "scene hash" "camera" "ward metric, a = 0.4" "records      $records" "level 0" \
            "radius" "radius_v" "aspect (radius_v/radius)" "aspect-clamped" "geometric-Hessian" \
            "irradiance (luminance)" "translational gradient" "zero irradiance"; do
  grep -qF "$word" info.txt || fail "cache info printed no '$word': $(cat info.txt)"
done
"$icvk" cache dump box.icc --csv -o records.csv
"$icvk" cache dump box.icc --csv > stdout.csv
cmp -s records.csv stdout.csv || fail "dump to a file and to stdout differ"
python3 - "$records" <<'PY' || fail "dump --csv"
import csv, math, sys
rows = list(csv.DictReader(open("records.csv")))
assert len(rows) == int(sys.argv[1]), len(rows)
for col in ["index", "position_x", "position_z", "radius", "normal_y", "irradiance_x", "rot_grad_b_z", "trans_grad_r_x",
            "pixel_width", "site", "level_flags", "axis_u_x", "axis_u_z", "radius_v", "hess_r_x", "hess_b_z",
            "lambda_u", "lambda_v", "radius_v_unclamped", "horizon_0", "horizon_7", "overhead_3", "rel_error",
            "samples", "rays", "supersampled", "level"]:
    assert col in rows[0], (col, list(rows[0]))
# 52 words before leak control, two sets of eight sector reaches, four noise words.
assert len(rows[0]) == 1 + 52 + 16 + 4 + 1, len(rows[0])
for r in rows:
    assert float(r["radius"]) > 0 and math.isfinite(float(r["irradiance_y"])), r
    assert abs(math.hypot(float(r["normal_x"]), float(r["normal_y"]), float(r["normal_z"])) - 1) < 1e-3, r
    assert int(r["level"]) == int(r["level_flags"]) & 255, r
    assert float(r["radius_v"]) == float(r["radius"]), r  # split-sphere records are circles
    assert all(float(r["horizon_%d" % s]) >= 0 and float(r["overhead_%d" % s]) >= 0 for s in range(8)), r
    assert int(r["samples"]) > 0 and int(r["rays"]) >= int(r["samples"]), r
assert [int(r["index"]) for r in rows] == list(range(len(rows)))
PY

# Other settings: an accuracy change is reported and allowed; metric and bounces are errors.
"$icvk" render "${box[@]}" -o d.exr --cache-in box.icc --ic-reuse-only --ic-accuracy 0.3 2> d.txt
grep -q "box.icc: reusing records made with other settings: --ic-accuracy: the file's 0.4, this render's 0.3" d.txt \
  || fail "no note of the accuracy difference: $(cat d.txt)"
expect_error "box.icc: its records were made with other settings.*" render "${box[@]}" -o e.exr --cache-in box.icc --ic-metric tl
grep -q "metric: the file's ward, this render's tl" err.txt || fail "metric not named: $(cat err.txt)"
expect_error "box.icc: its records were made" render "${box[@]}" -o e.exr --cache-in box.icc --bounces 2
grep -q "gather bounces: the file's 7, this render's 2" err.txt || fail "bounces not named: $(cat err.txt)"

# Another scene.
expect_error "box.icc: made for another scene \(scene hash [0-9a-f]{16} in the file, [0-9a-f]{16} for .*furnace" \
  render furnace --method ic --resolution 32x32 -o f.exr --cache-in box.icc
[ ! -e f.exr ] || fail "an image was written despite the error"

# Damaged files: truncated at a few lengths, a flipped byte, not a cache file at all.
size=$(stat -c %s box.icc)
for n in 0 7 100 223 $((size - 1)) $((size - 209)); do
  head -c "$n" box.icc > cut.icc
  expect_error "cut.icc: (truncated|empty)" render "${box[@]}" -o g.exr --cache-in cut.icc
  expect_error "cut.icc: (truncated|empty)" cache info cut.icc
done
python3 - <<'PY'
b = bytearray(open("box.icc", "rb").read())
b[300] ^= 0x04
open("flip.icc", "wb").write(bytes(b))
PY
expect_error "flip.icc: checksum mismatch \(stored [0-9a-f]{16}, computed [0-9a-f]{16}\): the file is corrupt" \
  render "${box[@]}" -o g.exr --cache-in flip.icc
expect_error "flip.icc: checksum mismatch" cache dump flip.icc --csv
expect_error "a.exr: not an icvk cache file" cache info a.exr
expect_error "missing.icc: cannot read: No such file" render "${box[@]}" -o g.exr --cache-in missing.icc
python3 - <<'PY'
b = bytearray(open("box.icc", "rb").read())
b[8] = 9
open("v9.icc", "wb").write(bytes(b))
PY
expect_error "v9.icc: cache file format version 9, but this icvk reads only version 4" cache info v9.icc
# A version 1 file (the format before Hessian records: 200-byte header, 144-byte records): refused
# by its version, both named.
python3 - <<'PY'
import struct
b = bytearray(b"ICVKCACH" + struct.pack("<IIII", 1, 200, 144, 0) + struct.pack("<Q", 1))
b += bytes(200 + 144 - len(b))
h = 0xcbf29ce484222325
for x in b:
    h = ((h ^ x) * 0x100000001b3) & 0xffffffffffffffff
open("v1.icc", "wb").write(bytes(b) + struct.pack("<Q", h))
PY
expect_error "v1.icc: cache file format version 1, but this icvk reads only version 4 \(write the cache again" cache info v1.icc
expect_error "v1.icc: cache file format version 1" render "${box[@]}" -o g.exr --cache-in v1.icc

# Hessian records: info shows the Hessian settings and the ellipses, the CSV their fields.
hess=(cornell-box --method ic --ic-metric hessian --hessian radiometric --ic-error 4e-6 --ic-max-aspect 3 \
      --ic-rays 64 --resolution 32x32 --seed 7 --spp 1)
"$icvk" -q render "${hess[@]}" -o hess.exr --cache-out hess.icc
"$icvk" cache info hess.icc > hinfo.txt
for word in "hessian metric" "hessian radiometric, error 4e-06, max aspect 3" "aspect-clamped" "radius_v" \
            "aspect (radius_v/radius)"; do
  grep -qF "$word" hinfo.txt || fail "cache info of Hessian records printed no '$word': $(cat hinfo.txt)"
done
"$icvk" cache dump hess.icc --csv -o hess.csv
python3 - <<'PY' || fail "dump --csv of Hessian records"
import csv, math
rows = list(csv.DictReader(open("hess.csv")))
assert rows and len(rows[0]) == 1 + 52 + 16 + 4 + 1, len(rows[0]) if rows else 0
for r in rows:
    ru, rv = float(r["radius"]), float(r["radius_v"])
    assert 0 < ru <= rv <= 3 * ru * (1 + 1e-6), r
    u = [float(r["axis_u_" + a]) for a in "xyz"]
    n = [float(r["normal_" + a]) for a in "xyz"]
    assert abs(math.hypot(*u) - 1) < 1e-3 and abs(sum(a * b for a, b in zip(u, n))) < 1e-3, r
PY

# Radiance records (the glossy box at order 2): the coefficients travel with the records, so reuse
# gives the same bits; info and dump show them; another order or kind of record is refused, naming
# the file and both.
glossy=(cornell-glossy --method ic --resolution 32x32 --seed 7 --spp 4 --ic-rays 256 --rc-order 2)
"$icvk" -q render "${glossy[@]}" -o ga.exr --cache-out glossy.icc --stats-json ga.json
"$icvk" -q render "${glossy[@]}" -o gb.exr --cache-in glossy.icc --ic-reuse-only --stats-json gb.json
cmp -s ga.exr gb.exr || fail "the glossy box's EXR files differ after --cache-in --ic-reuse-only"
grecords=$(python3 - <<'PY' || fail "radiance records' stats or file size"
import json, os
a, b = json.load(open("ga.json"))["ic"], json.load(open("gb.json"))["ic"]
n = a["records"]
assert n > 0 and a["rc_order"] == 2 and a["rc_pixels"] > 0, a
assert b["records"] == n and b["initial_records"] == n and b["gather_rays"] == 0 and b["rc_pixels"] == a["rc_pixels"], b
# 224 bytes of header and checksum, 256 per record and 4 coefficients of 15 floats each.
assert os.path.getsize("glossy.icc") == 224 + n * (256 + 4 * 15 * 4), (os.path.getsize("glossy.icc"), n)
print(n)
PY
)
"$icvk" cache info glossy.icc > ginfo.txt
for word in "format       version 4" "records      $grecords" "radiance     order 2: 4 coefficients per record, 240 bytes" \
            "light per band 0: "; do
  grep -qF "$word" ginfo.txt || fail "cache info of radiance records printed no '$word': $(cat ginfo.txt)"
done
"$icvk" cache dump glossy.icc --csv -o glossy.csv
python3 - "$grecords" <<'PY' || fail "dump --csv of radiance records"
import csv, math, sys
rows = list(csv.DictReader(open("glossy.csv")))
assert len(rows) == int(sys.argv[1]), len(rows)
# The record's columns, then 4 coefficients x 5 parts x 3 channels.
assert len(rows[0]) == 1 + 52 + 16 + 4 + 1 + 4 * 15, len(rows[0])
for col in ["hsh_0_0_mu_r", "hsh_1_-1_mu_g", "hsh_1_1_trans_x_b", "hsh_1_0_rot_y_r"]:
    assert col in rows[0], (col, list(rows[0])[-8:])
for r in rows:
    # Irradiance is the first coefficient, scaled (shared/hsh.h hsh_irradiance: sqrt(2 pi) mu00).
    e, mu = float(r["irradiance_y"]), float(r["hsh_0_0_mu_g"])
    assert abs(math.sqrt(2 * math.pi) * mu - e) <= 1e-4 * max(1.0, e), (e, mu)
PY
expect_error "glossy.icc: its records are radiance records of order 2, and this render's cache makes radiance records of order 3" \
  render cornell-glossy --method ic --resolution 32x32 --seed 7 --spp 4 --ic-rays 256 --rc-order 3 -o gc.exr --cache-in glossy.icc
expect_error "glossy.icc: its records are radiance records of order 2, and this render's cache makes irradiance records" \
  render "${glossy[@]}" --no-radiance-cache -o gc.exr --cache-in glossy.icc
[ ! -e gc.exr ] || fail "an image was written despite records of another order"

# Misused options, all before anything renders.
expect_error "need --method ic" render cornell-box --resolution 32x32 -o h.exr --cache-out h.icc
expect_error "need --method ic" render cornell-box --method pt --resolution 32x32 -o h.exr --cache-in box.icc
expect_error "--ic-reuse-only needs --cache-in" render "${box[@]}" -o h.exr --ic-reuse-only
expect_error "no-such-dir/h.icc: cannot write" render "${box[@]}" -o h.exr --cache-out no-such-dir/h.icc
[ ! -e h.exr ] || fail "an image was written despite a bad --cache-out"
echo "cache file CLI: all checks passed ($records records)"
