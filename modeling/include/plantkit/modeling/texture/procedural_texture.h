#ifndef PLANTKIT_MODELING_TEXTURE_PROCEDURAL_TEXTURE_H_
#define PLANTKIT_MODELING_TEXTURE_PROCEDURAL_TEXTURE_H_

/// \file
/// Built-in textures drawn in the UV space of plantkit's meshes, seeded and
/// deterministic (the same options give the same bytes on every machine):
///
///   bark   u around the axis, v along it (branch_mesh.h): vertical furrows
///          and colour noise, periodic in u and v so the image tiles without
///          a seam; deeper, wider-spaced furrows on old wood (trunk) than on
///          young wood (shoots get lenticel dots on smooth bark).
///   leaf   the blade as a picture of a leaf: v from the base (0) to the
///          tip (1), u across the greatest width (0.5 the midrib; see
///          LeafImageUv), midrib and pinnate secondary veins; the alpha
///          channel is the template's outline curve with serrate teeth, so
///          the blade's margin is the curve (and its teeth) between the
///          polygon's rows, and a scanned leaf image maps the same way.
///   petal  a placeholder-flower petal's disc (centre at uv (0.5, 0.5)):
///          radial gradient, deeper at the base, and faint radial veins.
///   fruit  a surface of revolution (u around, v from the stalk to the
///          calyx): gradient along v, a blush on one side and lenticels
///          (also used for buds).
///
/// Colours come in linear RGB (the species' `color`) and are written sRGB
/// encoded; the material's base colour is then white.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/data_formats/texture_image.h"

namespace plantkit {
namespace texture {

struct ProceduralTextureOptions {
  int width = 256;   ///< [pixels] in [4, kMaxTextureDimension]
  int height = 256;  ///< [pixels]
  /// Refuse sizes that are not powers of two (mipmaps and REPEAT in WebGL 1,
  /// and the validator's IMAGE_NPOT_DIMENSIONS note).
  bool require_power_of_two = true;
  std::uint64_t seed = 1;
  /// False with the field and value in *error.
  bool IsValid(std::string* error) const;
};

/// How the bark of one branch type looks.
struct BarkParameters {
  Eigen::Vector3f color{0.45f, 0.32f, 0.22f};  ///< linear RGB, mean bark
  int furrows = 6;         ///< furrows around the circumference, >= 1
  double depth = 0.5;      ///< furrow darkness in [0, 1]
  double plates = 0.5;     ///< cross cracks splitting ridges into plates [0, 1]
  double noise = 0.25;     ///< colour noise amplitude in [0, 1]
  double lenticels = 0.0;  ///< density of light lenticel dots in [0, 1]
};
/// The built-in look of `type` with the species' bark colour: trunk 8 deep
/// furrows with plates; main branch 6; lateral 5 shallower; leaf-cluster
/// branch 4 with a few lenticels; shoot smooth with lenticels.
BarkParameters BarkParametersFor(BranchType type, const Eigen::Vector3f& color);

struct LeafParameters {
  Eigen::Vector3f color{0.25f, 0.5f, 0.15f};  ///< linear RGB of the blade
  /// The template's outline ("elliptic", "ovate", ..., OutlineWidth).
  std::string outline = "elliptic";
  int vein_pairs = 7;         ///< secondary veins each side, >= 0
  int teeth = 28;             ///< serration teeth along each margin, >= 0
  double tooth_depth = 0.06;  ///< tooth depth / local half-width, [0, 0.5)
};

/// RGB (bark, petal, fruit) or RGBA (leaf) images of options' size.
/// InvalidInput for invalid options or parameters, naming the field.
Status BarkTexture(const BarkParameters& bark,
                   const ProceduralTextureOptions& options,
                   TextureImage* image);
Status LeafTexture(const LeafParameters& leaf,
                   const ProceduralTextureOptions& options,
                   TextureImage* image);
Status PetalTexture(const Eigen::Vector3f& color,
                    const ProceduralTextureOptions& options,
                    TextureImage* image);
Status FruitTexture(const Eigen::Vector3f& color,
                    const ProceduralTextureOptions& options,
                    TextureImage* image);

/// Where a leaf image is sampled: LeafBladeMesh's UVs run from margin (0)
/// to margin (1) on every row; a leaf picture has its margin at
/// 0.5 +- 0.5 w(v) (w the outline's relative width, at least 1e-3 as in the
/// mesh). Returns (0.5 + (u - 0.5) w(v), v); false for an unknown outline.
bool LeafImageUv(const std::string& outline,
                 const Eigen::Vector2f& blade_uv,
                 Eigen::Vector2f* image_uv);

/// Linear <-> sRGB transfer of one channel in [0, 1].
float LinearToSrgb(float linear);
float SrgbToLinear(float srgb);

/// Periodic value noise in [0, 1] at (x, y) in [0, 1)^2 with `period` cells
/// per unit along both axes (so it tiles), cubic-smoothed, seeded.
double TileableNoise(double x, double y, int period, std::uint64_t seed);

}  // namespace texture
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_TEXTURE_PROCEDURAL_TEXTURE_H_
