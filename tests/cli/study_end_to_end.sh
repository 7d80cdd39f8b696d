#!/usr/bin/env bash
# `icvk reference`, `icvk diff` and `icvk study` end to end on a tiny Cornell box: the reference's
# EXR layers and header, diff's figures and heatmap, and a study's CSV, JSON, plots and report,
# then a second study that must reuse the reference. Usage: study_end_to_end.sh ICVK WORKDIR
set -euo pipefail
icvk=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export ICVK_PROGRESS=off ICVK_CACHE_DIR="$work/cache"
fail() { echo "FAIL: $*" >&2; exit 1; }

# A reference with a fixed count, and a path-traced image to compare with it.
"$icvk" reference cornell-box --resolution 24x24 --spp 64 --pixel-centres -o ref.exr > ref.txt
grep -q "spp        64" ref.txt || fail "reference did not say its spp: $(cat ref.txt)"
"$icvk" render cornell-box --resolution 24x24 --spp 4 --pixel-centres -o pt.exr -q
"$icvk" diff pt.exr ref.exr --heatmap heat.png --json diff.json > diff.txt
for word in "MSE" "rel. RMSE" "relMSE" "SMAPE" "mean bias" "max error" "z-test" "corrected"; do
  grep -q "$word" diff.txt || fail "diff printed no '$word': $(cat diff.txt)"
done
[ -s heat.png ] || fail "no heatmap"
python3 - <<'PY' || fail "diff.json"
import json
d = json.load(open("diff.json"))
assert d["values"] == 24 * 24 * 3, d
# 4 spp against 64: a clear error, and the reference's noise is less than the difference.
assert 0.05 < d["rel_rmse"] < 3, d
assert 0 < d["rel_rmse_corrected"] < d["rel_rmse"], d
assert 0 <= d["z_fraction"] <= 1, d
PY
# The same image against itself: zero error; a crop; the indirect layer.
"$icvk" diff ref.exr ref.exr --json self.json > /dev/null
python3 -c "import json; d=json.load(open('self.json')); assert d['mse'] == 0 and d['max_error'] == 0, d" || fail "self diff"
"$icvk" diff pt.exr ref.exr --crop 4,4,8,8 --layer indirect | grep -q "values        192 (crop)" || fail "crop"

# A tiny study: two methods, short ladders, one record budget.
"$icvk" -q study cornell-box --resolution 24x24 --methods pt,ic-ward-grad --spp 4,16 --accuracies 0.6,0.4 \
  --budgets 150 --reference-max-spp 1024 --out study > study.txt
for f in results.csv results.json report.html images/cornell-box/reference.png; do
  [ -s "study/$f" ] || fail "study wrote no $f"
done
python3 - <<'PY' || fail "study results"
import json, csv
r = json.load(open("study/results.json"))
s = r["scenes"][0]
runs = s["runs"]
assert [x["method"] for x in runs] == ["pt", "pt", "ic-ward-grad", "ic-ward-grad", "ic-ward-grad"], runs
assert all(x["wall_ms"] > 0 and x["error"] >= 0 and x["finite"] for x in runs), runs
assert runs[-1]["knob"] == "budget" and runs[-1]["budget"] == 150, runs[-1]
assert any(x["headline"] for x in runs)
assert "faster" in s["headline"], s["headline"]
assert s["reference"]["spp"] >= 16 and not s["reference"]["reused"], s["reference"]
rows = list(csv.DictReader(open("study/results.csv")))
assert len(rows) == 5 and float(rows[2]["records"]) > 0, rows
PY
grep -q "faster" study/report.html || fail "the report states no speed-up"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  for p in error-vs-time indirect-error-vs-time error-vs-records time-per-pass; do
    [ -s "study/plots/cornell-box-$p.png" ] && [ -s "study/plots/cornell-box-$p.svg" ] || fail "no plot $p"
  done
fi

# A second study of the same scene and size reuses the reference.
"$icvk" -q study cornell-box --resolution 24x24 --methods pt --spp 4 --reference-max-spp 1024 --out study2 > /dev/null
python3 -c "import json; s=json.load(open('study2/results.json'))['scenes'][0]; assert s['reference']['reused'], s['reference']" \
  || fail "the second study did not reuse the reference"
echo "study end to end: ok"
