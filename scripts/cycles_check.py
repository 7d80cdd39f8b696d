# Renders an icvk JSON scene with Blender Cycles, for checking icvk against an independent path
# tracer (never a test dependency; docs/materials.md has what it measured):
#   blender -b --factory-startup -P scripts/cycles_check.py -- SCENE.json OUT.exr [SIZE] [SPP]
# then: icvk diff ours.exr OUT.exr (icvk rendered with the same --resolution).
# Handles what a Cornell-box variant uses: "file" meshes (OBJ, MTL Kd/Ke), the camera, and
# materials of type diffuse (Diffuse BSDF) and conductor with f0 = 1 (Glossy BSDF, GGX: Cycles'
# Glossy has no Fresnel, which matches Schlick only at F0 = 1). Anything else is refused.
import json
import math
import os
import sys

import bpy
from mathutils import Vector

argv = sys.argv[sys.argv.index("--") + 1:]
scene_path, out_path = argv[0], argv[1]
size = int(argv[2]) if len(argv) > 2 else 128
spp = int(argv[3]) if len(argv) > 3 else 1024
desc = json.load(open(scene_path))
base = os.path.dirname(os.path.abspath(scene_path))

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = spp
scene.cycles.use_denoising = False
scene.cycles.use_adaptive_sampling = False
scene.cycles.max_bounces = scene.cycles.diffuse_bounces = scene.cycles.glossy_bounces = 8
scene.cycles.sample_clamp_direct = scene.cycles.sample_clamp_indirect = 0.0
scene.cycles.caustics_reflective = scene.cycles.caustics_refractive = True
scene.cycles.blur_glossy = 0.0
scene.cycles.pixel_filter_type = "BOX"
scene.cycles.filter_width = 1.0
scene.render.resolution_x = scene.render.resolution_y = size
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.color_mode = "RGB"
scene.view_settings.view_transform = "Standard"
scene.world = bpy.data.worlds.new("black")
scene.world.use_nodes = True
scene.world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0

overrides = desc.get("materials", {})


def set_material(mat, name, kd, ke):
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    o = overrides.get(name, {})
    kind = o.get("type", "diffuse")
    if "emission" in o:
        e = o["emission"]
        ke = e if isinstance(e, list) else [e] * 3
    if "albedo" in o:
        a = o["albedo"]
        kd = a if isinstance(a, list) else [a] * 3
    if kind == "diffuse":
        shader = nodes.new("ShaderNodeBsdfDiffuse")
        shader.inputs["Color"].default_value = (*kd, 1.0)
    elif kind == "conductor":
        f0 = o.get("f0", 0.9)
        f0 = f0 if isinstance(f0, list) else [f0] * 3
        if min(f0) < 1.0:
            sys.exit(f"{name}: conductor f0 must be 1 here (Cycles' Glossy BSDF has no Fresnel)")
        shader = nodes.new("ShaderNodeBsdfGlossy")
        shader.distribution = "GGX"
        shader.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        # Cycles squares it into alpha, as icvk does.
        shader.inputs["Roughness"].default_value = o.get("roughness", 0.5)
    else:
        sys.exit(f"{name}: material type {kind} has no Cycles counterpart here")
    if max(ke) > 0.0:
        emit = nodes.new("ShaderNodeEmission")
        emit.inputs["Color"].default_value = (*ke, 1.0)
        # Radiance = colour x strength, from the front face only as icvk emits (Cycles emits from
        # both): strength = 1 - backfacing.
        geometry = nodes.new("ShaderNodeNewGeometry")
        front = nodes.new("ShaderNodeMath")
        front.operation = "SUBTRACT"
        front.inputs[0].default_value = 1.0
        links.new(geometry.outputs["Backfacing"], front.inputs[1])
        links.new(front.outputs[0], emit.inputs["Strength"])
        add = nodes.new("ShaderNodeAddShader")
        links.new(shader.outputs[0], add.inputs[0])
        links.new(emit.outputs[0], add.inputs[1])
        shader = add
    links.new(shader.outputs[0], out.inputs["Surface"])


def read_mtl(path):
    mats, cur = {}, None
    for line in open(path):
        w = line.split()
        if not w:
            continue
        if w[0] == "newmtl":
            cur = w[1]
            mats[cur] = {"Kd": [0.0] * 3, "Ke": [0.0] * 3}
        elif cur and w[0] in ("Kd", "Ke"):
            mats[cur][w[0]] = [float(x) for x in w[1:4]]
    return mats


for mesh in desc["meshes"]:
    if "file" not in mesh or mesh.get("type", "obj") != "obj":
        sys.exit("only OBJ file meshes are handled")
    obj_path = os.path.join(base, mesh["file"])
    # No axis conversion: Blender's coordinates are the scene's.
    bpy.ops.wm.obj_import(filepath=obj_path, forward_axis="Y", up_axis="Z")
    mtl = {}
    for line in open(obj_path):
        if line.startswith("mtllib"):
            mtl.update(read_mtl(os.path.join(os.path.dirname(obj_path), line.split()[1])))
    for ob in bpy.context.selected_objects:
        for slot in ob.material_slots:
            m = mtl.get(slot.material.name, {"Kd": [0.8] * 3, "Ke": [0.0] * 3})
            set_material(slot.material, slot.material.name, m["Kd"], m["Ke"])

cam_desc = desc["camera"]
cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(cam)
scene.camera = cam
cam.data.sensor_fit = "VERTICAL"
cam.data.angle_y = math.radians(cam_desc.get("fov", 45.0))
cam.location = Vector(cam_desc["position"])
direction = Vector(cam_desc["direction"]) if "direction" in cam_desc else Vector(cam_desc["target"]) - cam.location
up = Vector(cam_desc.get("up", [0, 1, 0]))
# Blender cameras look down -Z with +Y up: build that frame from direction and up.
z = -direction.normalized()
x = up.cross(z).normalized()
y = z.cross(x)
from mathutils import Matrix  # noqa: E402

cam.matrix_world = Matrix(((x.x, y.x, z.x, cam.location.x), (x.y, y.y, z.y, cam.location.y),
                           (x.z, y.z, z.z, cam.location.z), (0, 0, 0, 1)))
scene.render.filepath = out_path
bpy.ops.render.render(write_still=True)
print(f"cycles_check: wrote {out_path} ({size}x{size}, {spp} spp)")
