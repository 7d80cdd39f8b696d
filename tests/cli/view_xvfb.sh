#!/usr/bin/env bash
# `icvk view` end to end under Xvfb: scripted runs open the window, render, and read the swapchain
# image back. Checks: the path tracer's screenshot against `icvk render` of the same camera; a
# camera change with the cache (irradiance, and radiance records on the glossy box) keeps every
# record and adds new ones, and its image matches a fresh headless render of the new camera; a
# window resize keeps the records; the docked panel's image
# is `icvk render`'s beside its column; the panel draws; no display gives the clear message; bad
# camera paths and options name the problem; where libXtst is installed, keys, a drag, F2 (dock)
# and a drag-resize (one new renderer). Usage: view_xvfb.sh ICVK WORKDIR SCENE_DIR
set -euo pipefail
icvk=$1
work=$2
scenes=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export ICVK_PROGRESS=off ICVK_CACHE_DIR="$work/cache"
fail() { echo "FAIL: $*" >&2; exit 1; }
# The runs that re-create swapchains and renderers run under the validation layer: any message fails.
no_vulkan_messages() { ! grep -q "\[vulkan " "$1" || fail "validation messages in $1: $(grep -m 5 "\[vulkan " "$1")"; }

# No display: exit code 1 and the suggestion to use icvk render (needs no Xvfb).
set +e
env -u DISPLAY -u WAYLAND_DISPLAY "$icvk" view cornell-box --resolution 32x32 > nodisplay.txt 2>&1
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "no display: exit code $rc, expected 1: $(cat nodisplay.txt)"
grep -q "icvk view: no display (.*); use icvk render for headless images" nodisplay.txt ||
  fail "no display: message: $(cat nodisplay.txt)"

# A bad camera path is an error naming the file and keyframe, before any window opens.
echo '[{"position": [0, 1, 3], "target": [0, 1, 3]}]' > bad-path.json
set +e
env -u DISPLAY "$icvk" view cornell-box --frames 1 --camera-path bad-path.json > bad.txt 2>&1
rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "bad-path.json: keyframe 0: the camera's target must differ" bad.txt ||
  fail "bad camera path: exit $rc: $(cat bad.txt)"
echo '[{"position": [0, 1, 3], "target": [0, 1, 0]}, {"position": [0, 1, 3], "target": [0, 1, 0], "size": [8, 8]}]' \
  > bad-size.json
set +e
env -u DISPLAY "$icvk" view cornell-box --frames 1 --camera-path bad-size.json > bad-size.txt 2>&1
rc=$?
env -u DISPLAY "$icvk" view cornell-box --panel dock --no-panel > bad-panel.txt 2>&1
rc_panel=$?
set -e
[ "$rc" -eq 1 ] && grep -q "bad-size.json: keyframe 1: 'size' must be \[width, height\], whole numbers from 16 to 8192" \
  bad-size.txt || fail "bad keyframe size: exit $rc: $(cat bad-size.txt)"
[ "$rc_panel" -eq 1 ] && grep -q "no-panel contradicts --panel dock" bad-panel.txt ||
  fail "--panel dock --no-panel: exit $rc_panel: $(cat bad-panel.txt)"

if ! command -v xvfb-run > /dev/null; then
  echo "SKIP: xvfb-run is not installed (apt-get install xvfb xauth); the window tests did not run"
  exit 0
fi
xvfb() { xvfb-run -a -s "-screen 0 1024x768x24" "$@"; }

# Two cameras, and scene files with the same cameras for the headless renders.
cat > path.json <<'JSON'
[{"position": [0.3, 1.1, 3.9], "target": [0, 1, 0]},
 {"position": [-0.5, 1.2, 3.7], "target": [0.1, 0.9, 0]}]
JSON
python3 - "$scenes" <<'PY'
import json, sys, os
scenes = sys.argv[1]
base = json.load(open(os.path.join(scenes, "cornell-box.json")))
for mesh in base["meshes"]:
    mesh["file"] = os.path.join(scenes, mesh["file"])
path = json.load(open("path.json"))
for i, key in enumerate(path):
    s = json.loads(json.dumps(base))
    cam = {"position": key["position"], "target": key["target"], "up": [0, 1, 0], "fov": base["camera"]["fov"]}
    s["camera"] = cam
    json.dump(s, open(f"camera{i}.json", "w"))
json.dump(path[:1], open("path0.json", "w"))
# The glossy box at the second keyframe (section 3b).
glossy = json.load(open(os.path.join(scenes, "cornell-glossy.json")))
for mesh in glossy.get("meshes", []):
    mesh["file"] = os.path.join(scenes, mesh["file"])
key = path[1]
glossy["camera"] = {"position": key["position"], "target": key["target"], "up": [0, 1, 0], "fov": glossy["camera"]["fov"]}
json.dump(glossy, open("glossy-camera1.json", "w"))
PY

# A PNG decoder (zlib and the five row filters) so the comparison needs nothing beyond python3.
cat > png_diff.py <<'PY'
import struct, sys, zlib
def read_png(name):
    data = open(name, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", name
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6), (name, depth, ctype)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), w * bpp, [], bytearray(w * bpp)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b, c = prev[x], prev[x - bpp] if x >= bpp else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(v for i, v in enumerate(line) if i % bpp < 3))
        prev = line
    return w, h, b"".join(rows)
wa, ha, a = read_png(sys.argv[1])
wb, hb, b = read_png(sys.argv[2])
assert (wa, ha) == (wb, hb), ((wa, ha), (wb, hb))
diffs = [abs(x - y) for x, y in zip(a, b)]
mean = sum(diffs) / len(diffs)
print(f"{sys.argv[1]} vs {sys.argv[2]}: mean |diff| {mean:.4f} of 255, max {max(diffs)}")
if len(sys.argv) > 3 and mean > float(sys.argv[3]):
    sys.exit(f"mean |diff| {mean:.4f} above the tolerance {sys.argv[3]}")
PY

# 1. The path tracer: the window's image is the headless PNG's bytes. The view adds its
#    one-sample submissions in the headless render's groups, so they are expected to be equal;
#    the tolerance, 0.01 of 255 (mean), allows a rare rounding flip and nothing more.
xvfb "$icvk" view cornell-box --resolution 64x64 --spp 8 --frames 3 --camera-path path0.json --no-panel \
  --screenshot view-pt.png --stats-json view-pt.json > view-pt.txt
"$icvk" render camera0.json --resolution 64x64 --spp 8 -o render-pt.png -q
python3 png_diff.py view-pt.png render-pt.png 0.01 || fail "pt screenshot differs from icvk render"
python3 - <<'PY' || fail "pt stats"
import json
d = json.load(open("view-pt.json"))
k = d["keyframes"][0]
assert k["samples"] == 8 and k["frames"] >= 3, k
assert len(d["frames"]) >= 3 and all(f["ms"] > 0 for f in d["frames"]), d["frames"][:3]
assert d["swapchain"]["width"] == 64 and d["swapchain"]["height"] == 64, d["swapchain"]
PY

# 2. The cache, first view: the same records and pixels as the headless render (expected equal).
#    The pixel inspector's records at a floor pixel (their weights from the CPU twin of the splat's
#    weight function) sum to the GPU splat's weight and value there.
xvfb "$icvk" view cornell-box --method ic --resolution 96x96 --frames 2 --camera-path path0.json --no-panel \
  --inspect 40,80 --stats-json view-ic0.json --screenshot view-ic0.png > view-ic0.txt
"$icvk" render camera0.json --method ic --resolution 96x96 -o render-ic0.png -q
python3 png_diff.py view-ic0.png render-ic0.png 0.01 || fail "ic screenshot differs from icvk render"
python3 - <<'PY' || fail "pixel inspector"
import json
p = json.load(open("view-ic0.json"))["inspect"]
assert p["surface"] and len(p["records"]) > 0, p
w, gpu = p["weight_sum"], p["splat_coverage"]
assert abs(w - gpu) <= 1e-4 * gpu, ("inspector weights", w, "splat", gpu)
for c in range(3):
    assert abs(p["value"][c] - p["splat_value"][c]) <= 1e-3 * max(p["splat_value"]), (p["value"], p["splat_value"])
print(f"inspector: {len(p['records'])} records at 40,80, weight {w:.4f} (splat {gpu:.4f})")
PY

# 3. The cache across a camera change: the second view starts from all the first view's records
#    and adds some; its image matches a fresh headless render of the second camera within the
#    cache's own variation (records placed differently): measured 0.55 of 255 (mean), tolerance 1.5.
xvfb "$icvk" view cornell-box --method ic --resolution 96x96 --frames 2 --camera-path path.json --no-panel \
  --screenshot view-ic.png --stats-json view-ic.json > view-ic.txt
"$icvk" render camera1.json --method ic --resolution 96x96 -o render-ic.png -q
python3 - <<'PY' || fail "ic record counts: $(cat view-ic.txt)"
import json
k0, k1 = json.load(open("view-ic.json"))["keyframes"]
assert k0["initial_records"] == 0 and k0["records"] > 0, k0
assert k1["initial_records"] == k0["records"], (k0, k1)
assert k1["records"] >= k0["records"] and k1["new_records"] > 0, (k0, k1)
assert k1["new_records"] < k0["records"], ("the move should reuse most records", k0, k1)
print("records", k0["records"], "->", k1["records"], "new", k1["new_records"])
PY
python3 png_diff.py view-ic.png render-ic.png 1.5 || fail "ic screenshot after the move differs from a fresh render"

# 3b. Radiance records (the glossy box, order 2) are kept across the move too, with their
#     coefficients: the second view starts from all of the first view's records, and its image
#     matches a fresh headless render of the second camera within the cache's own variation
#     (measured 2.0 of 255, mean; the fresh render with another seed differs by 3.5).
rc=(--method ic --resolution 64x64 --spp 4 --ic-rays 256 --rc-order 2)
xvfb "$icvk" view cornell-glossy "${rc[@]}" --frames 2 --camera-path path.json --no-panel --stats-json view-rc.json \
  --screenshot view-rc.png > view-rc.txt
"$icvk" render glossy-camera1.json "${rc[@]}" -o render-rc.png -q
python3 png_diff.py view-rc.png render-rc.png 3 || fail "glossy screenshot after the move differs from a fresh render"
python3 - <<'PY' || fail "radiance records across a move: $(cat view-rc.txt)"
import json
k0, k1 = json.load(open("view-rc.json"))["keyframes"]
assert k0["initial_records"] == 0 and k0["records"] > 0, k0
assert k1["initial_records"] == k0["records"] and k1["new_records"] < k0["records"], (k0, k1)
print("radiance records", k0["records"], "->", k1["records"], "new", k1["new_records"])
PY

# 4. Progressive display: the window shows each level of the build as it lands. A frame showing
#    the first levels (fewer records than the final cache) comes before the build is done, and its
#    screenshot is the scene (not black); the finished image still has the headless render's
#    bytes, though the frame budget cut the work into slices (the slices change no bits).
xvfb "$icvk" view cornell-box --method ic --resolution 128x128 --frames 2 --camera-path path0.json --no-panel \
  --frame-budget 20 --level-screenshots level --screenshot view-prog.png --stats-json view-prog.json > view-prog.txt
"$icvk" render camera0.json --method ic --resolution 128x128 -o render-prog.png -q
python3 png_diff.py view-prog.png render-prog.png 0.01 || fail "sliced ic screenshot differs from icvk render"
python3 - <<'PY' || fail "progressive levels: $(cat view-prog.txt)"
import json, os
exec(open("png_diff.py").read().split("wa, ha, a")[0])
d = json.load(open("view-prog.json"))
k = d["keyframes"][0]
assert k["complete"] and k["levels_done"] == k["levels"] > 1, k
early = [f for f in k["level_frames"] if f["level"] < f["levels"]]
assert early, ("no frame showed a level before the build was done", k["level_frames"])
first = early[0]
assert 0 < first["records"] < k["records"], (first, k["records"])
assert 0 <= k["first_image_ms"] <= k["first_level_ms"] < k["job_ms"], k
done_frames = [f["frame"] for f in d["frames"] if f["complete"]]
assert first["frame"] < done_frames[0], (first, done_frames[:1])
name = f"level-key0-level{first['level']}.png"
level_px, final_px = read_png(name)[2], read_png("view-prog.png")[2]
assert sum(level_px) > 0.5 * sum(final_px), ("the level image is too dark", sum(level_px), sum(final_px))
print(f"progressive: level {first['level']} of {first['levels']} shown at frame {first['frame']} with",
      f"{first['records']} of {k['records']} records; first image {k['first_image_ms']:.0f} ms,",
      f"first level {k['first_level_ms']:.0f} ms, final {k['job_ms']:.0f} ms")
PY

# 5. A camera move while the cache builds cancels the build between slices: the next view starts
#    from every record finished by then (at least those the window showed) and completes; its image
#    matches a fresh headless render of the second camera within the tolerance of part 3.
xvfb "$icvk" view cornell-box --method ic --resolution 128x128 --frames 2 --camera-path path.json --no-panel \
  --frame-budget 20 --advance-at-level 1 --screenshot view-cancel.png --stats-json view-cancel.json > view-cancel.txt
"$icvk" render camera1.json --method ic --resolution 128x128 -o render-cancel.png -q
python3 - <<'PY' || fail "move during the build: $(cat view-cancel.txt)"
import json
k0, k1 = json.load(open("view-cancel.json"))["keyframes"]
full = json.load(open("view-prog.json"))["keyframes"][0]["records"]
assert k0["advanced"] and not k0["complete"] and 1 <= k0["levels_done"] < k0["levels"], k0
assert k1["complete"] and not k1["advanced"], k1
assert k0["records"] <= k1["initial_records"] < full, (k0["records"], k1["initial_records"], full)
assert k1["new_records"] > 0, k1
print(f"cancel: moved at level {k0['levels_done']} of {k0['levels']} ({k0['records']} records shown);",
      f"the next view kept {k1['initial_records']} (a full build makes {full}) and added {k1['new_records']}")
PY
python3 png_diff.py view-cancel.png render-cancel.png 1.5 || fail "ic screenshot after a cancelled build differs"
# 6. A resize keeps the records: the second keyframe has the first's camera and asks for a larger
#    window (128x112, through glfwSetWindowSize: the path of a user's resize). The new renderer
#    starts from every record of the first view and adds records only where the larger image leaves
#    pixels uncovered (measured 65 new of 1183); its image matches a fresh headless render of that
#    size within the cache's own variation (measured mean 0.45 of 255, tolerance 1.5).
cat > path-resize.json <<'JSON'
[{"position": [0.3, 1.1, 3.9], "target": [0, 1, 0]},
 {"position": [0.3, 1.1, 3.9], "target": [0, 1, 0], "size": [128, 112]}]
JSON
xvfb "$icvk" --validation view cornell-box --method ic --resolution 96x96 --frames 2 --camera-path path-resize.json \
  --no-panel --screenshot view-resize.png --stats-json view-resize.json > view-resize.txt 2> view-resize.err ||
  fail "resize run: $(cat view-resize.txt view-resize.err)"
no_vulkan_messages view-resize.err
"$icvk" render camera0.json --method ic --resolution 128x112 -o render-resize.png -q
python3 - <<'PY' || fail "resize: $(cat view-resize.txt)"
import json
exec(open("png_diff.py").read().split("wa, ha, a")[0])
d = json.load(open("view-resize.json"))
k0, k1 = d["keyframes"]
assert (k0["width"], k0["height"]) == (96, 96) and (k1["width"], k1["height"]) == (128, 112), (k0, k1)
assert k0["records"] > 0 and k1["initial_records"] == k0["records"], ("the resize lost records", k0, k1)
assert k1["new_records"] < 0.25 * k0["records"], ("the resize should reuse most records", k0, k1)
assert len(d["renderers"]) == 1 and d["renderers"][0]["kept_records"] == k0["records"], d["renderers"]
assert (d["swapchain"]["width"], d["swapchain"]["height"]) == (128, 112), d["swapchain"]
assert read_png("view-resize.png")[:2] == (128, 112)
print("resize: records", k0["records"], "kept, new", k1["new_records"], "; re-created in", round(d["renderers"][0]["ms"]), "ms")
PY
python3 png_diff.py view-resize.png render-resize.png 1.5 || fail "the resized view differs from a fresh render of its size"

# 7. The docked panel: the window is 400x200, the column the right half (at most half the window),
#    the image 200x200 at the left: byte for byte the headless PNG of that size (pt); the column
#    holds the panel.
xvfb "$icvk" --validation view cornell-box --resolution 400x200 --spp 2 --frames 2 --camera-path path0.json --panel dock \
  --screenshot view-dock.png --stats-json view-dock.json > view-dock.txt 2> view-dock.err ||
  fail "dock run: $(cat view-dock.txt view-dock.err)"
no_vulkan_messages view-dock.err
"$icvk" render camera0.json --resolution 200x200 --spp 2 -o render-dock.png -q
python3 - <<'PY' || fail "dock: $(cat view-dock.txt)"
import json
exec(open("png_diff.py").read().split("wa, ha, a")[0])
d = json.load(open("view-dock.json"))
k = d["keyframes"][0]
assert d["panel"] == "dock" and (k["width"], k["height"]) == (200, 200), (d["panel"], k)
w, h, shot = read_png("view-dock.png")
wr, hr, ref = read_png("render-dock.png")
assert (w, h) == (400, 200) and (wr, hr) == (200, 200), ((w, h), (wr, hr))
image = b"".join(shot[3 * w * y:3 * w * y + 3 * wr] for y in range(h))
column = b"".join(shot[3 * w * y + 3 * wr:3 * w * (y + 1)] for y in range(h))
diff = sum(abs(a - b) for a, b in zip(image, ref)) / len(ref)
assert diff <= 0.01, ("the docked image differs from icvk render", diff)
moved = sum(abs(a - b) for a, b in zip(column, image)) / len(image)
assert moved > 5, ("the column shows no panel", moved)
print(f"dock: image part vs icvk render mean {diff:.3f}; column vs image {moved:.1f} of 255")
PY

# 7b. HiDPI: with Xft.dpi 192 (what GLFW reads as the content scale on X11; set on the root window as
#    xrdb would, on a server that keeps it: -noreset) the docked column is 2 x 320 px and the panel's
#    font and spacing twice as large; the image is the rest of the framebuffer, 1400 - 640 px wide.
cat > set_dpi.py <<'PY'
import ctypes, sys
x11 = ctypes.CDLL("libX11.so.6")
x11.XOpenDisplay.restype = ctypes.c_void_p
x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
x11.XDefaultRootWindow.restype = ctypes.c_ulong
x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
x11.XInternAtom.restype = ctypes.c_ulong
x11.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
x11.XChangeProperty.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_int,
                                ctypes.c_int, ctypes.c_char_p, ctypes.c_int]
x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
d = x11.XOpenDisplay(None)
assert d, "cannot open the display"
text = f"Xft.dpi:\t{sys.argv[1]}\n".encode()
XA_STRING, PROP_MODE_REPLACE = 31, 0
x11.XChangeProperty(d, x11.XDefaultRootWindow(d), x11.XInternAtom(d, b"RESOURCE_MANAGER", 0), XA_STRING, 8,
                    PROP_MODE_REPLACE, text, len(text))
x11.XCloseDisplay(d)
PY
xvfb-run -a -s "-screen 0 1600x768x24 -noreset" bash -c "python3 set_dpi.py 192 && \"$icvk\" --validation view cornell-box \
  --resolution 1400x300 --spp 1 --frames 2 --camera-path path0.json --panel dock --stats-json view-hidpi.json" \
  > view-hidpi.txt 2>&1 || fail "HiDPI run: $(cat view-hidpi.txt)"
no_vulkan_messages view-hidpi.txt
python3 - <<'PY' || fail "HiDPI: $(cat view-hidpi.txt)"
import json
k = json.load(open("view-hidpi.json"))["keyframes"][0]
assert (k["width"], k["height"]) == (760, 300), ("a 640 px column at content scale 2", k["width"], k["height"])
PY

# 8. The panel draws over the image (the screenshot differs from the image alone).
xvfb "$icvk" view cornell-box --resolution 64x64 --spp 2 --frames 2 --camera-path path0.json \
  --screenshot view-panel.png > view-panel.txt
xvfb "$icvk" view cornell-box --resolution 64x64 --spp 2 --frames 2 --camera-path path0.json --no-panel \
  --screenshot view-nopanel.png > view-nopanel.txt
if python3 png_diff.py view-panel.png view-nopanel.png 0.0 > panel-diff.txt 2>&1; then
  fail "the panel drew nothing: $(cat panel-diff.txt)"
fi
# 9. Interactive input, where libXtst (X's input-faking extension; libxtst6) is there to send it:
#    P saves the window, a left drag orbits (the render restarts), = raises the exposure, Esc quits.
if python3 -c 'import ctypes; ctypes.CDLL("libXtst.so.6"); ctypes.CDLL("libX11.so.6")' 2> /dev/null; then
  cat > xinput.py <<'PY'
# X test events (keys, the pointer) and the helpers both drivers use.
import ctypes, os, sys, time
x11, xt = ctypes.CDLL("libX11.so.6"), ctypes.CDLL("libXtst.so.6")
x11.XOpenDisplay.restype = ctypes.c_void_p
x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
x11.XFlush.argtypes = [ctypes.c_void_p]
x11.XKeysymToKeycode.argtypes = [ctypes.c_void_p, ctypes.c_ulong]
xt.XTestFakeKeyEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
xt.XTestFakeButtonEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
xt.XTestFakeMotionEvent.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_ulong]
d = x11.XOpenDisplay(None)
assert d, "cannot open the display"
def key(sym):
    kc = x11.XKeysymToKeycode(d, sym)
    for down in (1, 0):
        xt.XTestFakeKeyEvent(d, kc, down, 0); x11.XFlush(d); time.sleep(0.15)
def wait_for(name):
    for _ in range(120):
        if os.path.exists(name): return
        key(0x70); time.sleep(0.5)  # P, until the window answers
    sys.exit("no " + name)
PY
  cat > drive.py <<'PY'
from xinput import *
wait_for("view-cornell-box-0.png")
xt.XTestFakeMotionEvent(d, -1, 64, 64, 0); x11.XFlush(d); time.sleep(0.2)
xt.XTestFakeButtonEvent(d, 1, 1, 0); x11.XFlush(d)
for i in range(20):
    xt.XTestFakeMotionEvent(d, -1, 64 + 3 * i, 64, 0); x11.XFlush(d); time.sleep(0.05)
xt.XTestFakeButtonEvent(d, 1, 0, 0); x11.XFlush(d)
time.sleep(3)
key(0x70); time.sleep(1)  # P
key(0x3d); key(0x3d); time.sleep(1)  # = twice: +1 EV
key(0x70); time.sleep(1)  # P
key(0xff1b)  # Esc
PY
  xvfb bash -c "\"$icvk\" -q view cornell-box --resolution 128x128 --spp 1000 --no-panel --stats-json view-input.json &
                pid=\$!; python3 drive.py; wait \$pid" > view-input.txt 2>&1 || fail "interactive run: $(cat view-input.txt)"
  python3 - <<'PY' || fail "interactive input"
import json
exec(open("png_diff.py").read().split("wa, ha, a")[0])
jobs = {f["job"] for f in json.load(open("view-input.json"))["frames"]}
assert len(jobs) > 1, ("the drag did not move the camera", jobs)
a, b, c = (read_png(f"view-cornell-box-{i}.png")[2] for i in range(3))
moved = sum(abs(x - y) for x, y in zip(a, b)) / len(a)
assert moved > 2, ("the orbit did not change the image", moved)
assert sum(c) > 1.1 * sum(b), ("+1 EV did not brighten the image", sum(b), sum(c))
print(f"input: {len(jobs)} jobs, orbit changed the image by {moved:.1f} of 255 (mean)")
PY
  # A click on the panel's title-bar arrow collapses it; F2 docks it (a new renderer for the
  # narrower image), collapsed still; then a drag-like resize by another X client: 25 sizes 20 ms
  # apart make one more renderer (the debounce), of the final size, and the panel stays collapsed.
  cat > resize.py <<'PY'
from xinput import *
x11.XDefaultRootWindow.restype = ctypes.c_ulong
x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
x11.XQueryTree.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_ulong), ctypes.POINTER(ctypes.c_ulong),
                           ctypes.POINTER(ctypes.POINTER(ctypes.c_ulong)), ctypes.POINTER(ctypes.c_uint)]
x11.XFetchName.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_char_p)]
x11.XResizeWindow.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_uint, ctypes.c_uint]
def find_window():
    root, parent, children, n = ctypes.c_ulong(), ctypes.c_ulong(), ctypes.POINTER(ctypes.c_ulong)(), ctypes.c_uint()
    x11.XQueryTree(d, x11.XDefaultRootWindow(d), ctypes.byref(root), ctypes.byref(parent), ctypes.byref(children),
                   ctypes.byref(n))
    for i in range(n.value):
        name = ctypes.c_char_p()
        if x11.XFetchName(d, children[i], ctypes.byref(name)) and name.value and name.value.startswith(b"icvk view"):
            return children[i]
    sys.exit("no icvk view window")
wait_for("view-cornell-box-0.png")
xt.XTestFakeMotionEvent(d, -1, 17, 17, 0); x11.XFlush(d); time.sleep(0.3)  # the collapse arrow
xt.XTestFakeButtonEvent(d, 1, 1, 0); x11.XFlush(d); time.sleep(0.1)
xt.XTestFakeButtonEvent(d, 1, 0, 0); x11.XFlush(d); time.sleep(0.5)
xt.XTestFakeMotionEvent(d, -1, 100, 100, 0); x11.XFlush(d); time.sleep(0.3)
key(0xffbf); time.sleep(2)  # F2: dock
key(0x70); time.sleep(1)  # P
win = find_window()
for i in range(1, 26):
    x11.XResizeWindow(d, win, 400 + 5 * i, 160 + 3 * i); x11.XFlush(d); time.sleep(0.02)
time.sleep(2)
key(0x70); time.sleep(1)  # P
key(0xff1b)  # Esc
PY
  rm -f view-cornell-box-*.png
  xvfb bash -c "\"$icvk\" -q --validation view cornell-box --resolution 400x160 --spp 1000 --stats-json view-dock-input.json &
                pid=\$!; python3 resize.py; wait \$pid" > view-dock-input.txt 2>&1 || fail "dock and resize run: $(cat view-dock-input.txt)"
  no_vulkan_messages view-dock-input.txt
  python3 - <<'PY' || fail "F2 and the drag-resize"
import json, os
exec(open("png_diff.py").read().split("wa, ha, a")[0])
d = json.load(open("view-dock-input.json"))
sizes = [(r["width"], r["height"]) for r in d["renderers"]]
# F2 at 400x160: the column is half the window. After the drag, 525x235: a 262 px column. A drag
# without the debounce would make 25 renderers; a stalled machine may let one or two intermediate
# sizes settle, so up to 4 in all pass.
assert sizes[0] == (200, 160) and sizes[-1] == (263, 235) and len(sizes) <= 4, ("F2, then one renderer after the drag", sizes)
assert (d["swapchain"]["width"], d["swapchain"]["height"]) == (525, 235), d["swapchain"]
shots = sorted(int(f[len("view-cornell-box-"):-4]) for f in os.listdir(".") if f.startswith("view-cornell-box-") and f.endswith(".png"))
assert len(shots) >= 3, shots
docked, resized = (read_png(f"view-cornell-box-{i}.png") for i in shots[-2:])
assert docked[:2] == (400, 160) and resized[:2] == (525, 235), (docked[:2], resized[:2])
# Collapsed: below its title bar the column is only the cleared background.
for (w, h, px), x0 in ((docked, 200), (resized, 263)):
    below = [v for y in range(40, h) for v in px[3 * (w * y + x0):3 * w * (y + 1)]]
    assert max(below) == 0, ("the collapsed panel did not stay collapsed", w, h)
print("F2 and drag-resize: renderers", sizes, "in", [round(r["ms"]) for r in d["renderers"]], "ms")
PY
else
  echo "note: libXtst is not installed (libxtst6): the interactive-input part did not run"
fi
echo "PASS"
