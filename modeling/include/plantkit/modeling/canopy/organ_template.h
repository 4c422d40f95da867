#ifndef PLANTKIT_MODELING_CANOPY_ORGAN_TEMPLATE_H_
#define PLANTKIT_MODELING_CANOPY_ORGAN_TEMPLATE_H_

/// \file
/// Organ templates: the meshes the canopy instances on the branches. A
/// template is a mesh file (OBJ, PLY, glTF/GLB read with ReadScene, or a
/// flower description built by the flower modeller) or a built-in parametric
/// shape: a leaf blade (length, length/width ratio, outline, midrib
/// curvature, with UVs), a bud (leaf, flower or axillary proportions), a
/// fruit (surface of revolution of a profile) or a placeholder flower.
///
/// Organ frame (every template): origin at the insertion point, +X along the
/// organ (midrib toward the tip, bud or fruit axis), +Z the upper side (blade
/// normal), +Y = Z x X. `length` is the template's extent along +X: the
/// placement scales a template uniformly by organ length / template length.
///
/// A template of several materials (a flower description: petal, sepal,
/// stamen, ...; an inflorescence: its flowers' parts and the pedicels and
/// axes) keeps one part per material, each drawn with its own colour.
/// An inflorescence template turns the inflorescence's main axis (its base to
/// its tip, +Z of the inflorescence modeller) onto +X, its base at the origin.

#include <string>
#include <vector>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/species_canopy.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {
namespace canopy {

/// One material of a multi-part template.
struct OrganPart {
  /// Unique in its template: the material's organ word ("petal",
  /// "receptacle", "stem"), prefixed by the flower model when an
  /// inflorescence has several ("open/petal").
  std::string name;
  TriangleMesh mesh;                              ///< organ frame, metres
  Eigen::Vector4f color{1.0f, 1.0f, 1.0f, 1.0f};  ///< linear RGBA
};

/// A template ready to instance.
struct OrganTemplate {
  std::string name;
  std::string organ;             ///< "leaf", "bud", ... (species organ name)
  std::string position = "any";  ///< "top", "middle", "bottom", "any"
  std::string stage = "mature";  ///< "tender", "mature", "old"
  /// Organ frame, metres: the whole organ (every part merged), what light
  /// and visibility use.
  TriangleMesh mesh;
  double length = 0.0;  ///< [m] extent along +X (max x of the mesh), > 0
  double width = 0.0;   ///< [m] extent along Y
  Eigen::Vector4f color{0.25f, 0.5f, 0.15f, 1.0f};
  /// Two or more parts for a template of several materials (their meshes
  /// together are `mesh`); empty: one part, `mesh` drawn with `color`.
  std::vector<OrganPart> parts;
  int flowers = 0;  ///< inflorescence: its number of flowers, else 0
  /// [m] inflorescence: each flower's base in the organ frame, in the
  /// layout's order (the pedicel tip it sits on); empty otherwise.
  std::vector<Eigen::Vector3d> flower_bases;
};

/// The parts of `scene` (a flower or an inflorescence in its own frame) by
/// material, each part's nodes merged in scene coordinates; a part is named
/// by the last '/' segment of its material name, prefixed by the first when
/// two materials share that last segment. Parts in material order.
std::vector<OrganPart> PartsOfScene(const Scene& scene);

/// Relative width (0..1, greatest width 1) of a blade outline at s in [0, 1]
/// along the midrib from the base. False for an unknown outline name.
bool OutlineWidth(const std::string& outline, double s, double* width);

/// A leaf blade of `length` [m] and greatest width length / ratio, with
/// `segments` divisions along the midrib and 4 across (a midrib line and two
/// margins each side), UVs (u across in [0, 1], v along), normals, two-sided
/// by winding of the upper face only (+Z). The midrib bends by
/// midrib_bend_deg from base to tip, uniformly (a circular arc in XZ).
TriangleMesh LeafBladeMesh(double length,
                           double length_width_ratio,
                           const std::string& outline,
                           double midrib_bend_deg,
                           int segments);

/// A surface of revolution about +X of `profile` (x [m], radius [m]) with
/// `segments` around; ends with zero radius close the surface.
TriangleMesh RevolutionMesh(const std::vector<Eigen::Vector2d>& profile,
                            int segments);

/// A bud: an ogive of `length` and `radius` ("leaf" slender, "flower"
/// plump, "axillary" small and pressed to the axis).
TriangleMesh BudMesh(double length,
                     double radius,
                     const std::string& kind,
                     int segments);

/// A pome-like fruit of `length` (along +X, stalk at the origin) and
/// greatest `radius`, when no profile is given.
std::vector<Eigen::Vector2d> PomeProfile(double length, double radius);

/// A placeholder flower: `petals` elliptic petals of `radius` [m] spread in
/// the YZ plane at x = a short receptacle, facing +X.
TriangleMesh PlaceholderFlowerMesh(double radius, int petals, int segments);

/// A petiole ("handle") along +X from the origin: a thin square-section
/// stalk of `length` and `radius` [m].
TriangleMesh PetioleMesh(double length, double radius);

/// Builds every template of the species' library. File paths are relative
/// to canopy.base_directory. InvalidInput naming the species source and the
/// JSON path ("apple.json: /organs/templates/3/file: cannot read ...") when a
/// file is missing or unreadable, an inflorescence spec is bad or names an
/// unknown preset (".../inflorescence: ..."), or a mesh is empty or has no
/// extent along +X.
Status BuildOrganTemplates(const CanopySpec& canopy,
                           const std::string& source,
                           std::vector<OrganTemplate>* templates);

}  // namespace canopy
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_CANOPY_ORGAN_TEMPLATE_H_
