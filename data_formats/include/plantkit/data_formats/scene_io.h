#ifndef PLANTKIT_DATA_FORMATS_SCENE_IO_H_
#define PLANTKIT_DATA_FORMATS_SCENE_IO_H_

// Reading and writing Scenes as mesh files: GLB/glTF, OBJ (+MTL) and PLY.
//
// Frames. plantkit is Z up, metres. glTF is Y up, metres: the glTF writer maps
// a position or normal (x, y, z) to (x, z, -y) and the reader maps it back, so
// a tree stands upright in three.js, Blender and the Khronos viewer. OBJ has
// no declared up axis and its importers (Blender, three.js) read it Y up, so
// it is written Y up the same way by default (SceneWriteOptions::obj_up) and
// its header comment names the frame for ReadScene. PLY stays in the plantkit
// frame (Z up), which CloudCompare and MeshLab users of plant scans expect.
//
// Texture coordinates. plantkit UVs have their origin at the bottom left of
// the image (OpenGL, OBJ, PLY). glTF puts it at the top left, so the glTF
// writer stores (u, 1 - v) and the reader undoes it.
//
// Hierarchy and instancing (scene.h). glTF keeps both: one glTF mesh per
// mesh of the pool that has triangles, referenced by every node that draws
// it; one glTF node per SceneNode with its name, local transform (TRS),
// children and `extras` (the metadata, plus `organ` from the typed tag). With
// SceneWriteOptions::gpu_instancing, organ nodes without children that share
// a mesh and a parent become one glTF node with the EXT_mesh_gpu_instancing
// extension (per-instance TRANSLATION, ROTATION, SCALE): fewer draw calls,
// but the per-organ names and extras of those nodes are not kept. OBJ and PLY
// have neither, so their writers expand instances: every node's mesh is
// written in scene coordinates, once per node.
//
// What each format keeps:
//   .glb   one self-contained binary file (the default choice).
//   .gltf  JSON with the buffer embedded as a base64 data URI: one file, so it
//          is written all or nothing like every other output; prefer .glb for
//          large meshes (base64 costs a third more bytes).
//   Both keep node names, the hierarchy and transforms, shared meshes,
//   materials (PBR metallic-roughness), node metadata as node `extras`
//   (three.js `userData`) and scene metadata as scene `extras`. The reader
//   fills Scene the same way: one SceneMesh per (glTF mesh, triangle
//   primitive), read once however many nodes use it; a glTF mesh with k > 1
//   primitives gives its node the first and k - 1 child nodes "<name>_<p>"
//   for the others; an EXT_mesh_gpu_instancing node gets one child node per
//   instance, "<name>_<i>". Node `matrix` must be a TRS (as glTF requires).
//   .obj   `o` per node with a mesh, `v`/`vt`/`vn`, `usemtl`; materials go to
//          a `.mtl` beside it (same stem) with Kd/d and the PBR extension
//          Pr/Pm. Metadata and hierarchy are not kept; whitespace in material
//          names becomes '_'; meshes without a material use an MTL material
//          named "default" (read back as a material of that name). The reader
//          makes one root node and one mesh per `o` (or per material change),
//          numbering vertices in the order of their `v` lines.
//   .ply   one merged mesh (node names, materials and metadata are not kept).
//
// Scenes with no triangle at all are refused (kInvalidInput) by every writer:
// an empty model file is almost always a pipeline bug, not a wanted output.
//
// All writers go through WriteFileAtomically: on failure no output file (nor
// .mtl) is left behind.

#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/ply_encoding.h"
#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// How a glTF/GLB file maps SceneNodes to glTF nodes.
enum class GltfNodeLayout {
  /// One named glTF node per SceneNode (hierarchy, transforms and metadata in
  /// `extras` kept), one glTF mesh per pool mesh shared by its nodes; what the
  /// viewer needs to pick organs.
  kNodePerSceneNode,
  /// One glTF node holding one mesh with one primitive per material, every
  /// instance expanded in scene coordinates: fewest draw calls. Node names,
  /// hierarchy and metadata are lost.
  kMerged,
};
const char* ToString(GltfNodeLayout layout);
/// "node_per_scene_node" or "merged"; false on anything else.
bool FromString(const std::string& text, GltfNodeLayout* layout);

/// PlyEncoding (ply_encoding.h) is shared with the skeleton PLY writer.
const char* ToString(PlyEncoding encoding);
/// "binary_little_endian" or "ascii"; false on anything else.
bool FromString(const std::string& text, PlyEncoding* encoding);

/// The up axis of a written OBJ. OBJ has no frame of its own; Blender's and
/// three.js's default OBJ import take +Y as up, so plantkit's +Z is written
/// as +Y by default: file (x, y, z) = plantkit (x, z, -y), as in glTF.
enum class ObjUpAxis {
  kY,  ///< Y up (default; what Blender and three.js expect)
  kZ,  ///< plantkit's own frame, Z up (CloudCompare, GIS tools)
};
const char* ToString(ObjUpAxis up);  ///< "y" or "z"
/// "y" or "z"; false on anything else.
bool FromString(const std::string& text, ObjUpAxis* up);

struct SceneWriteOptions {
  /// glTF/GLB only.
  GltfNodeLayout gltf_layout = GltfNodeLayout::kNodePerSceneNode;
  /// glTF/GLB with kNodePerSceneNode only: EXT_mesh_gpu_instancing for
  /// childless nodes sharing a mesh and a parent (see above).
  bool gpu_instancing = false;
  /// .gltf only: indented JSON (bigger, for reading by eye).
  bool pretty_json = false;
  /// .ply only. Binary is what MeshLab and CloudCompare load fastest.
  PlyEncoding ply_encoding = PlyEncoding::kBinaryLittleEndian;
  /// .ply only: per-vertex red green blue (uchar) from each node's material
  /// (bark colour of its branch type, organ colours), which MeshLab and
  /// CloudCompare show.
  bool ply_vertex_colors = true;
  /// .obj only; the file's header comment names the frame, which ReadScene
  /// undoes.
  ObjUpAxis obj_up = ObjUpAxis::kY;
  /// Write vertex normals / UVs when the meshes have them.
  bool write_normals = true;
  bool write_uvs = true;
  /// glTF asset.generator and a comment line in OBJ/PLY. One line, non-empty.
  std::string generator = "plantkit";

  /// False (and why, naming the field) if an option is unusable.
  bool IsValid(std::string* error) const;
};

/// Writes `scene` to `path`; the format follows the extension (.glb, .gltf,
/// .obj, .ply, any case). Errors: kInvalidInput for an unknown extension, bad
/// options, an empty scene, an inconsistent mesh (index out of range,
/// attribute count, non-finite position), naming the mesh, or a node whose
/// mesh or parent index is out of range or whose transform is not finite, not
/// unit or has a zero scale, naming the node; kIoError when the
/// file cannot be written. Normals are normalized on output; a zero normal
/// becomes +Z.
Status WriteScene(const std::string& path,
                  const Scene& scene,
                  const SceneWriteOptions& options = SceneWriteOptions());

/// Reads a .glb, .gltf, .obj (with the .mtl files it names, looked up beside
/// it) or .ply (ascii, binary little or big endian; vertex + face elements)
/// into `scene` (replaced), converting to the plantkit frame. glTF nodes keep
/// their hierarchy and transforms (Scene::Merged gives the geometry in scene
/// coordinates); polygons are split into triangle fans. Errors name the file
/// (and the line for OBJ and ascii PLY).
Status ReadScene(const std::string& path, Scene* scene);

/// OBJ from memory (what ReadScene and the fuzz target use). `source` names
/// the text in errors ("tree.obj:12: ..."). Materials named by `usemtl` are
/// added with default properties; the `mtllib` file names are appended to
/// `mtllibs` (may be null) for the caller to resolve with ParseMtl.
Status ParseObj(const std::string& text,
                const std::string& source,
                Scene* scene,
                std::vector<std::string>* mtllibs = nullptr);

/// MTL from memory: each `newmtl` updates the scene material of that name (or
/// adds one) from Kd, d / Tr, Pr, Pm.
Status ParseMtl(const std::string& text,
                const std::string& source,
                Scene* scene);

/// PLY from memory (ascii, binary_little_endian or binary_big_endian). Vertex
/// x y z, optional nx ny nz and texture_u texture_v (or s t, or u v); face
/// vertex_indices (or vertex_index). Other elements are skipped. The result is
/// one SceneNode and one SceneMesh named after `source`'s stem.
Status ParsePly(const std::string& bytes,
                const std::string& source,
                Scene* scene);

/// One element declared in a PLY header.
struct PlyElementInfo {
  std::string name;  ///< e.g. "vertex", "face", "edge"
  std::int64_t count = 0;
  std::vector<std::string> properties;  ///< property names in order
};

/// Reads only the header of a PLY file: lets `plantkit info` tell a skeleton
/// (vertex + edge, no face) from a mesh without parsing the body.
Status ReadPlyHeader(const std::string& path,
                     std::vector<PlyElementInfo>* elements);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SCENE_IO_H_
