# Imports a GLB/glTF or OBJ into Blender (Debian 3.4, background mode) and checks that every
# material the file names with an image carries it: an Image Texture node with a loaded image
# (pixels readable, size > 0) linked to the Principled BSDF's Base Color. Optionally renders
# a small Cycles picture of the import to look at.
#
#   blender -b --factory-startup --python-exit-code 3 \
#     --python tools/blender/check_textured_import.py -- MODEL [--render OUT.png]
#
# Prints one JSON line {"file", "objects", "materials", "textured", "images": {...}, "alpha": [...]}
# ("alpha": materials whose image alpha is wired to the BSDF's Alpha, i.e. cut-out leaves);
# exits 0 when at least one material is textured and every textured one is wired, 1 otherwise.
import json
import sys

import numpy

numpy.bool = bool  # Blender 3.4's glTF add-on still uses the removed alias.
import bpy  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if not argv:
    print("usage: blender -b --python check_textured_import.py -- MODEL [--render OUT.png]")
    sys.exit(2)
path = argv[0]
render = argv[argv.index("--render") + 1] if "--render" in argv else None

bpy.ops.wm.read_factory_settings(use_empty=True)
lower = path.lower()
if lower.endswith((".glb", ".gltf")):
    bpy.ops.import_scene.gltf(filepath=path)
elif lower.endswith(".obj"):
    bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
else:
    print("unknown format: " + path)
    sys.exit(2)

report = {"file": path, "objects": 0, "materials": 0, "textured": 0, "images": {},
          "alpha": [], "problems": []}
report["objects"] = sum(1 for o in bpy.data.objects if o.type == "MESH")
for mat in bpy.data.materials:
    if not mat.users or not mat.use_nodes:
        continue
    report["materials"] += 1
    images = [n for n in mat.node_tree.nodes if n.type == "TEX_IMAGE" and n.image]
    if not images:
        continue
    bsdf = next((n for n in mat.node_tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    linked = False
    if bsdf is not None:
        for link in mat.node_tree.links:
            if link.to_node == bsdf and link.to_socket.name == "Base Color":
                # Directly or through a colour mix node the importer may insert.
                node = link.from_node
                linked = node in images or any(
                    l.from_node in images for l in mat.node_tree.links if l.to_node == node)
    image = images[0].image
    w, h = image.size[0], image.size[1]
    has_pixels = w > 0 and h > 0 and len(image.pixels) == w * h * image.channels
    if not linked:
        report["problems"].append(mat.name + ": image not linked to Base Color")
    if not has_pixels:
        report["problems"].append(mat.name + ": image '" + image.name + "' has no pixels")
    if linked and has_pixels:
        report["textured"] += 1
        report["images"][mat.name] = [image.name, w, h]
        # Cut-out leaves: the image's alpha drives the BSDF's Alpha.
        if bsdf is not None and bsdf.inputs["Alpha"].is_linked:
            report["alpha"].append(mat.name)

if render:
    scene = bpy.context.scene
    objs = [o for o in scene.objects if o.type == "MESH"]
    lo = [min((o.matrix_world @ v.co)[i] for o in objs for v in o.data.vertices) for i in range(3)]
    hi = [max((o.matrix_world @ v.co)[i] for o in objs for v in o.data.vertices) for i in range(3)]
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    extent = max(b - a for a, b in zip(lo, hi))
    cam_data = bpy.data.cameras.new("cam")
    cam_data.lens = 50
    cam = bpy.data.objects.new("cam", cam_data)
    scene.collection.objects.link(cam)
    cam.location = (centre[0] + 0.4 * 2.2 * extent, centre[1] - 2.2 * extent, centre[2] + 0.2 * extent)
    direction = [c - l for c, l in zip(centre, cam.location)]
    import mathutils
    cam.rotation_euler = mathutils.Vector(direction).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 4.0
    sun.rotation_euler = (0.7, 0.2, 0.6)
    scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs[0].default_value = (0.75, 0.8, 0.85, 1)
    world.node_tree.nodes["Background"].inputs[1].default_value = 0.8
    scene.world = world
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 16
    scene.cycles.use_denoising = False  # Debian builds Blender without OpenImageDenoise
    scene.render.resolution_x = scene.render.resolution_y = 360
    scene.render.filepath = render
    bpy.ops.render.render(write_still=True)

print("PLANTKIT_BLENDER " + json.dumps(report))
sys.exit(0 if report["textured"] > 0 and not report["problems"] else 1)
