#!/usr/bin/env python3
"""Writes the glTF 2.0 test scene in this folder (standard library only; rerun after editing):

  textured.gltf + textured.bin + *.png   a Cornell-like room: an emissive ceiling panel
      (emissiveFactor with KHR_materials_emissive_strength), a checkerboard floor (base-colour
      texture, nearest filter, KHR_texture_transform scale 4), a normal-mapped back wall (a bump
      pattern, no TANGENT: the loader derives tangents), a box with a metallic-roughness texture
      and KHR_materials_specular, a glossy gold sphere (metallic 1, roughness 0.3), and two
      perspective cameras (one placed by TRS, one by a matrix).
  box.glb   one textured cube in a binary glTF, its PNG in a bufferView (the .glb path).

  make_textured.py --corpus DIR   also writes self-contained seeds for tests/fuzz/corpus/gltf/
      (buffers and images as data: URIs, small textures).
"""
import base64
import json
import math
import os
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png(width, height, pixel):
    """A PNG (8-bit RGB) of pixel(x, y) -> (r, g, b)."""
    rows = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


def checker(n):
    return png(n, n, lambda x, y: (230, 230, 230) if (x * 8 // n + y * 8 // n) % 2 == 0 else (40, 40, 40))


def bumps(n):
    """A tangent-space normal map of a grid of round bumps."""
    def pixel(x, y):
        cell = n / 4
        u, v = (x % cell) / cell - 0.5, (y % cell) / cell - 0.5
        r2 = u * u + v * v
        dx, dy = (-2 * u, -2 * v) if r2 < 0.16 else (0.0, 0.0)  # the slope of a paraboloid cap
        nx, ny, nz = -dx * 0.8, dy * 0.8, 1.0  # +v points down the image: y turns round
        length = math.sqrt(nx * nx + ny * ny + nz * nz)
        return tuple(int(round((c / length * 0.5 + 0.5) * 255)) for c in (nx, ny, nz))
    return png(n, n, pixel)


def metal_rough(n):
    """G = roughness, B = metallic (glTF 2.0 §3.9.2): stripes of rough dielectric and smooth metal."""
    return png(n, n, lambda x, y: (0, 200, 0) if (x * 4 // n) % 2 == 0 else (0, 60, 255))


class Builder:
    """Accumulates one binary buffer, its views and accessors, and the glTF JSON."""

    def __init__(self):
        self.bin = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "icvk make_textured.py"},
                    "buffers": [], "bufferViews": [], "accessors": [], "meshes": [], "nodes": [],
                    "materials": [], "textures": [], "images": [], "samplers": [], "cameras": [],
                    "scenes": [{"nodes": []}], "scene": 0}

    def view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            v["target"] = target
        self.bin += data
        self.doc["bufferViews"].append(v)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, values, kind, components, minmax=False):
        fmt = {"f": "<f", "H": "<H"}[kind]
        flat = [c for v in values for c in (v if isinstance(v, (tuple, list)) else (v,))]
        data = b"".join(struct.pack(fmt, c) for c in flat)
        a = {"bufferView": self.view(data, 34963 if kind == "H" else 34962),
             "componentType": 5126 if kind == "f" else 5123, "count": len(values),
             "type": {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}[components]}
        if minmax:
            a["min"] = [min(v[i] for v in values) for i in range(components)]
            a["max"] = [max(v[i] for v in values) for i in range(components)]
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def mesh(self, name, positions, normals, uvs, indices, material):
        attrs = {"POSITION": self.accessor(positions, "f", 3, True), "NORMAL": self.accessor(normals, "f", 3)}
        if uvs:
            attrs["TEXCOORD_0"] = self.accessor(uvs, "f", 2)
        prim = {"attributes": attrs, "indices": self.accessor(indices, "H", 1), "material": material}
        self.doc["meshes"].append({"name": name, "primitives": [prim]})
        return len(self.doc["meshes"]) - 1

    def node(self, **fields):
        self.doc["nodes"].append(fields)
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)
        return len(self.doc["nodes"]) - 1

    def material(self, **fields):
        self.doc["materials"].append(fields)
        return len(self.doc["materials"]) - 1

    def texture(self, image_bytes, name, sampler=None, embed=False, in_bin=False):
        image = {"name": name}
        if in_bin:
            image.update(bufferView=self.view(image_bytes), mimeType="image/png")
        elif embed:
            image["uri"] = "data:image/png;base64," + base64.b64encode(image_bytes).decode()
        else:
            image["uri"] = name + ".png"
            self.files[name + ".png"] = image_bytes
        self.doc["images"].append(image)
        tex = {"source": len(self.doc["images"]) - 1}
        if sampler is not None:
            tex["sampler"] = sampler
        self.doc["textures"].append(tex)
        return len(self.doc["textures"]) - 1


def quad(corners, normal, uv_scale=1.0):
    """Corners counter-clockwise seen from the front; UV (0,0) at corner 0, v along 0->3."""
    uvs = [(0, 1), (1, 1), (1, 0), (0, 0)]
    return corners, [normal] * 4, [(u * uv_scale, v * uv_scale) for u, v in uvs], [0, 1, 2, 0, 2, 3]


def cube():
    positions, normals, uvs, indices = [], [], [], []
    for axis in range(3):
        for sign in (-1, 1):
            n = [0, 0, 0]
            n[axis] = sign
            u_axis, v_axis = (axis + 1) % 3, (axis + 2) % 3
            base = len(positions)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis], p[u_axis], p[v_axis] = 0.5 * sign, 0.5 * du, 0.5 * dv
                positions.append(tuple(p))
                normals.append(tuple(float(c) for c in n))
                uvs.append(((du + 1) / 2, (1 - dv) / 2))
            # u x v = +axis: counter-clockwise from +axis; turn round for the -axis face.
            quad_indices = [0, 1, 2, 0, 2, 3] if sign > 0 else [0, 2, 1, 0, 3, 2]
            indices += [base + i for i in quad_indices]
    return positions, normals, uvs, indices


def sphere(rings, segments):
    positions, normals, uvs, indices = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            positions.append(n)
            normals.append(n)
            uvs.append((s / segments, r / rings))
    for r in range(rings):
        for s in range(segments):
            a, b = r * (segments + 1) + s, (r + 1) * (segments + 1) + s
            indices += [a, b, a + 1, a + 1, b, b + 1]
    return positions, normals, uvs, indices


def look_at_matrix(eye, target):
    """A column-major node matrix placing a glTF camera (looking down -Z, +Y up) at eye."""
    f = [t - e for t, e in zip(target, eye)]
    fl = math.sqrt(sum(c * c for c in f))
    f = [c / fl for c in f]
    up = (0.0, 1.0, 0.0)
    s = [f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]]
    sl = math.sqrt(sum(c * c for c in s))
    s = [c / sl for c in s]
    u = [s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]]
    back = [-c for c in f]
    return [*s, 0.0, *u, 0.0, *back, 0.0, *eye, 1.0]


def room(embed=False, texture_size=64, rings=16, segments=24):
    b = Builder()
    b.files = {}
    d = b.doc
    d["extensionsUsed"] = ["KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_specular"]
    d["samplers"] = [{"magFilter": 9728, "wrapS": 10497, "wrapT": 10497}, {}]
    checker_tex = b.texture(checker(texture_size), "checker", sampler=0, embed=embed)
    bumps_tex = b.texture(bumps(texture_size), "bumps", sampler=1, embed=embed)
    mr_tex = b.texture(metal_rough(texture_size // 2), "metal-rough", embed=embed)

    white = b.material(name="white", pbrMetallicRoughness={"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0,
                                                           "roughnessFactor": 1})
    red = b.material(name="red", pbrMetallicRoughness={"baseColorFactor": [0.7, 0.1, 0.1, 1], "metallicFactor": 0,
                                                       "roughnessFactor": 1})
    green = b.material(name="green", pbrMetallicRoughness={"baseColorFactor": [0.1, 0.6, 0.1, 1], "metallicFactor": 0,
                                                           "roughnessFactor": 1})
    floor = b.material(name="checker floor", pbrMetallicRoughness={
        "baseColorTexture": {"index": checker_tex, "extensions": {"KHR_texture_transform": {"scale": [4, 4]}}},
        "metallicFactor": 0, "roughnessFactor": 0.8})
    wall = b.material(name="bumpy wall", normalTexture={"index": bumps_tex, "scale": 1.0},
                      pbrMetallicRoughness={"baseColorFactor": [0.75, 0.75, 0.7, 1], "metallicFactor": 0,
                                            "roughnessFactor": 0.9})
    lamp = b.material(name="lamp", emissiveFactor=[1.0, 0.9, 0.8],
                      extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 12.0}},
                      pbrMetallicRoughness={"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0})
    box = b.material(name="striped box", pbrMetallicRoughness={
        "baseColorFactor": [0.6, 0.6, 0.65, 1], "metallicRoughnessTexture": {"index": mr_tex},
        "metallicFactor": 1, "roughnessFactor": 1},
        extensions={"KHR_materials_specular": {"specularFactor": 0.5, "specularColorFactor": [1.0, 0.9, 0.8]}})
    gold = b.material(name="glossy gold", pbrMetallicRoughness={"baseColorFactor": [0.9, 0.7, 0.3, 1],
                                                                "metallicFactor": 1, "roughnessFactor": 0.3})

    walls = [  # name, corners (counter-clockwise from inside), normal, material, uv scale
        ("floor", [(-1, 0, 1), (1, 0, 1), (1, 0, -1), (-1, 0, -1)], (0, 1, 0), floor),
        ("ceiling", [(-1, 2, -1), (1, 2, -1), (1, 2, 1), (-1, 2, 1)], (0, -1, 0), white),
        ("back wall", [(-1, 0, -1), (1, 0, -1), (1, 2, -1), (-1, 2, -1)], (0, 0, 1), wall),
        ("left wall", [(-1, 0, 1), (-1, 0, -1), (-1, 2, -1), (-1, 2, 1)], (1, 0, 0), red),
        ("right wall", [(1, 0, -1), (1, 0, 1), (1, 2, 1), (1, 2, -1)], (-1, 0, 0), green),
    ]
    for name, corners, normal, material, in walls:
        p, n, uv, idx = quad([tuple(float(c) for c in q) for q in corners], tuple(float(c) for c in normal))
        b.node(name=name, mesh=b.mesh(name, p, n, uv, idx, material))
    # The lamp: a unit quad facing down, placed and sized by its node.
    p, n, uv, idx = quad([(-0.5, 0.0, -0.5), (0.5, 0.0, -0.5), (0.5, 0.0, 0.5), (-0.5, 0.0, 0.5)], (0.0, -1.0, 0.0))
    b.node(name="lamp", mesh=b.mesh("lamp", p, n, uv, idx, lamp), translation=[0, 1.98, 0], scale=[0.6, 1, 0.6])
    angle = math.radians(20)
    b.node(name="box", mesh=b.mesh("box", *cube(), box), translation=[-0.4, 0.3, -0.3],
           rotation=[0, math.sin(angle / 2), 0, math.cos(angle / 2)], scale=[0.5, 0.6, 0.5])
    b.node(name="sphere", mesh=b.mesh("sphere", *sphere(rings, segments), gold), translation=[0.45, 0.35, 0.2],
           scale=[0.35, 0.35, 0.35])
    d["cameras"] = [{"name": "front", "type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": 1.0, "znear": 0.01}},
                    {"name": "corner", "type": "perspective", "perspective": {"yfov": 0.9, "aspectRatio": 1.5, "znear": 0.01}}]
    b.node(name="front camera", camera=0, translation=[0, 1, 3.4])
    b.node(name="corner camera", camera=1, matrix=look_at_matrix((0.8, 1.6, 2.4), (0.0, 0.8, -0.5)))
    return b


def finish(b, uri):
    if uri is None:
        b.doc["buffers"] = [{"byteLength": len(b.bin)}]
    else:
        b.doc["buffers"] = [{"byteLength": len(b.bin), "uri": uri}]
    for k in [k for k, v in b.doc.items() if v == []]:
        del b.doc[k]
    return b.doc


def glb(doc, binary):
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def box_glb():
    b = Builder()
    b.files = {}
    tex = b.texture(checker(16), "checker", in_bin=True)
    mat = b.material(name="checker box", pbrMetallicRoughness={"baseColorTexture": {"index": tex}, "metallicFactor": 0,
                                                               "roughnessFactor": 0.5})
    b.node(name="box", mesh=b.mesh("box", *cube(), mat))
    return glb(finish(b, None), b.bin)


def write(path, data):
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def main():
    b = room()
    doc = finish(b, "textured.bin")
    write(os.path.join(HERE, "textured.gltf"), json.dumps(doc, indent=1) + "\n")
    write(os.path.join(HERE, "textured.bin"), bytes(b.bin))
    for name, data in b.files.items():
        write(os.path.join(HERE, name), data)
    write(os.path.join(HERE, "box.glb"), box_glb())
    if len(sys.argv) == 3 and sys.argv[1] == "--corpus":
        out = sys.argv[2]
        small = room(embed=True, texture_size=8, rings=4, segments=6)
        uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(small.bin)).decode()
        write(os.path.join(out, "room-embedded.gltf"), json.dumps(finish(small, uri), separators=(",", ":")))
        write(os.path.join(out, "box.glb"), box_glb())


if __name__ == "__main__":
    main()
