# Prints the world-space extent of a model after Blender's default import, to check
# which way up a file stands (README, "Units and frames").
# Usage: blender -b --factory-startup --python tools/blender/print_extent.py -- MODEL.glb|.obj|.ply
import sys

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF add-on still uses the removed alias
import bpy

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
if path.endswith(".obj"):
    bpy.ops.wm.obj_import(filepath=path)
elif path.endswith(".ply"):
    bpy.ops.import_mesh.ply(filepath=path)
else:
    bpy.ops.import_scene.gltf(filepath=path)
lo = [float("inf")] * 3
hi = [float("-inf")] * 3
for ob in bpy.context.scene.objects:
    if ob.type != "MESH":
        continue
    for v in ob.data.vertices:
        w = ob.matrix_world @ v.co
        for i in range(3):
            lo[i] = min(lo[i], w[i])
            hi[i] = max(hi[i], w[i])
print("EXTENT", path.rsplit("/", 1)[-1],
      " ".join("%s=%.3f..%.3f" % (a, lo[i], hi[i]) for i, a in enumerate("xyz")))
