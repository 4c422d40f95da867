#include "plantkit/modeling/texture/procedural_texture.h"

#include <algorithm>
#include <cmath>

#include "plantkit/modeling/canopy/organ_template.h"

namespace plantkit {
namespace texture {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t SplitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from a lattice point and a seed.
double Hash01(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  const std::uint64_t h = SplitMix(
      seed ^ SplitMix(static_cast<std::uint64_t>(i) * 0x632BE59BD9B4E019ULL ^
                      SplitMix(static_cast<std::uint64_t>(j))));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

std::int64_t Wrap(std::int64_t i, int period) {
  const std::int64_t m = i % period;
  return m < 0 ? m + period : m;
}

double Smooth(double t) { return t * t * (3.0 - 2.0 * t); }
double Frac(double x) { return x - std::floor(x); }
double Clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }
double SmoothStep(double a, double b, double x) {
  return Smooth(Clamp01((x - a) / (b - a)));
}

// Fractal sum of periodic noise: octaves double the period, halve the weight.
double Fbm(double x, double y, int period, int octaves, std::uint64_t seed) {
  double sum = 0.0, weight = 0.0, a = 1.0;
  for (int k = 0; k < octaves; ++k) {
    sum += a * TileableNoise(x, y, period << k, seed + 1000003ULL * k);
    weight += a;
    a *= 0.5;
  }
  return sum / weight;
}

Eigen::Vector3d Mix(const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b,
                    double t) {
  return a + (b - a) * t;
}

void Put(const Eigen::Vector3d& linear,
         int alpha,
         std::uint8_t* px,
         int channels) {
  for (int c = 0; c < 3; ++c) {
    const float s = LinearToSrgb(static_cast<float>(Clamp01(linear[c])));
    px[c] = static_cast<std::uint8_t>(std::lround(255.0f * s));
  }
  if (channels == 4) px[3] = static_cast<std::uint8_t>(alpha);
}

Status Check(const ProceduralTextureOptions& options,
             const Eigen::Vector3f& color,
             const char* what) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput(std::string(what) + ": " + error);
  for (int c = 0; c < 3; ++c)
    if (!(color[c] >= 0.0f && color[c] <= 1.0f))
      return Status::InvalidInput(std::string(what) +
                                  ": color must be linear RGB in [0, 1]");
  return Status::Ok();
}

// Light dots, one chance per cell of a periodic grid of `cells` x `cells`
// (elongated across u when aspect > 1, like the lenticels of young bark).
double Dots(double u,
            double v,
            int cells,
            double density,
            double aspect,
            std::uint64_t seed) {
  if (density <= 0.0) return 0.0;
  const double x = u * cells, y = v * cells;
  const std::int64_t i = static_cast<std::int64_t>(std::floor(x));
  const std::int64_t j = static_cast<std::int64_t>(std::floor(y));
  const std::int64_t wi = Wrap(i, cells), wj = Wrap(j, cells);
  if (Hash01(wi, wj, seed) >= density) return 0.0;
  const double cx = i + 0.25 + 0.5 * Hash01(wi, wj, seed + 1);
  const double cy = j + 0.25 + 0.5 * Hash01(wi, wj, seed + 2);
  const double dx = (x - cx) / aspect, dy = y - cy;
  const double r2 = (dx * dx + dy * dy) / (0.12 * 0.12);
  return r2 < 1.0 ? 1.0 - r2 : 0.0;
}

}  // namespace

bool ProceduralTextureOptions::IsValid(std::string* error) const {
  const auto bad = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (width < 4 || width > kMaxTextureDimension)
    return bad("width = " + std::to_string(width) + " (must be in [4, " +
               std::to_string(kMaxTextureDimension) + "])");
  if (height < 4 || height > kMaxTextureDimension)
    return bad("height = " + std::to_string(height) + " (must be in [4, " +
               std::to_string(kMaxTextureDimension) + "])");
  if (require_power_of_two && (!IsPowerOfTwo(width) || !IsPowerOfTwo(height)))
    return bad("size " + std::to_string(width) + " x " +
               std::to_string(height) + " is not a power of two");
  return true;
}

bool LeafImageUv(const std::string& outline,
                 const Eigen::Vector2f& blade_uv,
                 Eigen::Vector2f* image_uv) {
  double w = 0.0;
  if (!canopy::OutlineWidth(outline, Clamp01(blade_uv.y()), &w)) return false;
  w = std::max(w, 1e-3);
  *image_uv = Eigen::Vector2f(
      static_cast<float>(0.5 + (blade_uv.x() - 0.5) * w), blade_uv.y());
  return true;
}

float LinearToSrgb(float l) {
  return l <= 0.0031308f ? 12.92f * l
                         : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
}
float SrgbToLinear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

double TileableNoise(double x, double y, int period, std::uint64_t seed) {
  period = std::max(1, period);
  const double fx = x * period, fy = y * period;
  const std::int64_t i = static_cast<std::int64_t>(std::floor(fx));
  const std::int64_t j = static_cast<std::int64_t>(std::floor(fy));
  const double tx = Smooth(fx - i), ty = Smooth(fy - j);
  const auto at = [&](std::int64_t a, std::int64_t b) {
    return Hash01(Wrap(a, period), Wrap(b, period), seed);
  };
  const double a = at(i, j) + (at(i + 1, j) - at(i, j)) * tx;
  const double b = at(i, j + 1) + (at(i + 1, j + 1) - at(i, j + 1)) * tx;
  return a + (b - a) * ty;
}

BarkParameters BarkParametersFor(BranchType type,
                                 const Eigen::Vector3f& color) {
  BarkParameters p;
  p.color = color;
  switch (type) {
    case BranchType::kTrunk:
      p.furrows = 8, p.depth = 0.65, p.plates = 0.8, p.noise = 0.3;
      break;
    case BranchType::kMainBranch:
      p.furrows = 6, p.depth = 0.5, p.plates = 0.5, p.noise = 0.25;
      break;
    case BranchType::kLateralBranch:
      p.furrows = 5, p.depth = 0.35, p.plates = 0.3, p.noise = 0.2;
      break;
    case BranchType::kLeafClusterBranch:
      p.furrows = 4, p.depth = 0.2, p.plates = 0.1, p.noise = 0.15,
      p.lenticels = 0.15;
      break;
    case BranchType::kShoot:
      p.furrows = 3, p.depth = 0.08, p.plates = 0.0, p.noise = 0.1,
      p.lenticels = 0.3;
      break;
    default:
      break;
  }
  return p;
}

Status BarkTexture(const BarkParameters& bark,
                   const ProceduralTextureOptions& options,
                   TextureImage* image) {
  Status s = Check(options, bark.color, "BarkTexture");
  if (!s.ok()) return s;
  if (bark.furrows < 1 || !(bark.depth >= 0 && bark.depth <= 1) ||
      !(bark.plates >= 0 && bark.plates <= 1) ||
      !(bark.noise >= 0 && bark.noise <= 1) ||
      !(bark.lenticels >= 0 && bark.lenticels <= 1))
    return Status::InvalidInput(
        "BarkTexture: furrows >= 1 and depth, plates, noise, lenticels in "
        "[0, 1]");
  TextureImage out = TextureImage::Blank(options.width, options.height, 3);
  const std::uint64_t seed = SplitMix(options.seed);
  const Eigen::Vector3d base = bark.color.cast<double>();
  const Eigen::Vector3d light =
      Mix(base, Eigen::Vector3d(0.75, 0.72, 0.62), 0.5);
  for (int y = 0; y < out.height; ++y) {
    const double v = 1.0 - (y + 0.5) / out.height;
    for (int x = 0; x < out.width; ++x) {
      const double u = (x + 0.5) / out.width;
      // Furrows wander sideways along the axis (a periodic warp keeps the
      // image tileable) and vary in width from ridge to ridge.
      const double warp = Fbm(u, v, 3, 3, seed) - 0.5;
      const double wiggle = Fbm(u, v, 12, 2, seed + 3) - 0.5;
      const double phase =
          (u + 0.9 * warp / bark.furrows + 0.25 * wiggle / bark.furrows) *
          bark.furrows;
      const double f = Frac(phase);
      const std::int64_t column =
          Wrap(static_cast<std::int64_t>(std::floor(phase)), bark.furrows);
      const double width = 0.18 + 0.25 * Hash01(column, 1, seed + 5);
      const double edge = std::min(f, 1.0 - f);  // 0 in the furrow
      const double ridge = SmoothStep(0.0, width, edge);
      // Cross cracks at a random, slanting height per ridge, three per image
      // height, broken by noise so plates are irregular.
      const double g = Frac(3.0 * v + Hash01(column, 0, seed + 11) +
                            0.3 * (f - 0.5) * (Hash01(column, 2, seed) - 0.5) +
                            0.15 * wiggle);
      const double gap = std::min(g, 1.0 - g);
      const double crack = bark.plates * std::exp(-std::pow(gap / 0.02, 2)) *
                           SmoothStep(0.35, 0.6, Fbm(u, v, 8, 2, seed + 19));
      double shade = 1.0 - bark.depth * (1.0 - ridge) - 0.5 * crack * ridge;
      const double fine = Fbm(u, v, 32, 3, seed + 7) - 0.5;
      const double blotch = Fbm(u, v, 4, 3, seed + 23) - 0.5;
      const double streak = Fbm(u, v * 0.25, 32, 2, seed + 13) - 0.5;
      shade *= 1.0 + bark.noise * (1.4 * fine + 1.0 * blotch + 0.8 * streak);
      Eigen::Vector3d c = base * std::max(0.05, shade);
      // Greyer on the ridges' crowns (weathered), browner in the furrows.
      c = Mix(c, Eigen::Vector3d::Constant(c.mean()),
              0.35 * ridge * bark.depth);
      const double dot = Dots(u, v, 24, bark.lenticels, 2.5, seed + 17);
      c = Mix(c, light, 0.8 * dot);
      Put(c, 255, out.At(x, y), 3);
    }
  }
  *image = std::move(out);
  return Status::Ok();
}

Status LeafTexture(const LeafParameters& leaf,
                   const ProceduralTextureOptions& options,
                   TextureImage* image) {
  Status s = Check(options, leaf.color, "LeafTexture");
  if (!s.ok()) return s;
  double probe = 0.0;
  if (!canopy::OutlineWidth(leaf.outline, 0.5, &probe))
    return Status::InvalidInput("LeafTexture: unknown outline '" +
                                leaf.outline + "'");
  if (leaf.vein_pairs < 0 || leaf.teeth < 0 ||
      !(leaf.tooth_depth >= 0 && leaf.tooth_depth < 0.5))
    return Status::InvalidInput(
        "LeafTexture: vein_pairs >= 0, teeth >= 0 and tooth_depth in "
        "[0, 0.5)");
  TextureImage out = TextureImage::Blank(options.width, options.height, 4);
  const std::uint64_t seed = SplitMix(options.seed);
  const Eigen::Vector3d base = leaf.color.cast<double>();
  const Eigen::Vector3d vein =
      Mix(base, Eigen::Vector3d(0.55, 0.65, 0.25), 0.45);
  for (int y = 0; y < out.height; ++y) {
    const double sv = 1.0 - (y + 0.5) / out.height;  // along the midrib
    double w = 0.0;
    canopy::OutlineWidth(leaf.outline, sv, &w);
    // Serrate: each tooth rises toward the tip, then drops.
    double margin = w;
    if (leaf.teeth > 0)
      margin *= 1.0 - leaf.tooth_depth * Frac(sv * leaf.teeth);
    for (int x = 0; x < out.width; ++x) {
      // Across the greatest width (-1 .. 1); `at` is the same position as a
      // fraction of the local half-width, what veins follow.
      const double ta = std::fabs(2.0 * (x + 0.5) / out.width - 1.0);
      const double at = std::min(1.0, ta / std::max(w, 1e-3));
      double shade = 1.0 - 0.12 * at;
      shade *= 1.0 + 0.12 * (Fbm((x + 0.5) / out.width, sv, 8, 3, seed) - 0.5);
      Eigen::Vector3d c = base * shade;
      // Secondary veins leave the midrib and curve toward the tip.
      if (leaf.vein_pairs > 0) {
        const double along =
            (sv - 0.25 * std::pow(at, 0.8)) * (leaf.vein_pairs + 1);
        const double d = std::fabs(along - std::round(along));
        const int k = static_cast<int>(std::round(along));
        if (k >= 1 && k <= leaf.vein_pairs && at > 0.02)
          c = Mix(c, vein, 0.6 * SmoothStep(0.07, 0.02, d) * (1.0 - 0.6 * at));
      }
      const double midrib = 0.03 * (1.0 - 0.7 * sv);
      c = Mix(c, vein, 0.85 * SmoothStep(midrib, 0.4 * midrib, ta));
      Put(c, ta <= margin ? 255 : 0, out.At(x, y), 4);
    }
  }
  *image = std::move(out);
  return Status::Ok();
}

Status PetalTexture(const Eigen::Vector3f& color,
                    const ProceduralTextureOptions& options,
                    TextureImage* image) {
  Status s = Check(options, color, "PetalTexture");
  if (!s.ok()) return s;
  TextureImage out = TextureImage::Blank(options.width, options.height, 3);
  const std::uint64_t seed = SplitMix(options.seed);
  const Eigen::Vector3d base = color.cast<double>();
  const Eigen::Vector3d inner =
      Mix(base, Eigen::Vector3d(0.55, 0.6, 0.15), 0.35);
  const Eigen::Vector3d outer = Mix(base, Eigen::Vector3d(1, 1, 1), 0.3);
  for (int y = 0; y < out.height; ++y) {
    const double v = 1.0 - (y + 0.5) / out.height;
    for (int x = 0; x < out.width; ++x) {
      const double u = (x + 0.5) / out.width;
      const double dx = u - 0.5, dy = v - 0.5;
      const double r = 2.0 * std::sqrt(dx * dx + dy * dy);
      const double a = std::atan2(dy, dx);
      Eigen::Vector3d c = Mix(inner, outer, SmoothStep(0.0, 0.8, r));
      const double wobble = Fbm(u, v, 6, 2, seed) - 0.5;
      c *= 1.0 - 0.07 * (0.5 + 0.5 * std::cos(48.0 * a + 6.0 * wobble));
      Put(c, 255, out.At(x, y), 3);
    }
  }
  *image = std::move(out);
  return Status::Ok();
}

Status FruitTexture(const Eigen::Vector3f& color,
                    const ProceduralTextureOptions& options,
                    TextureImage* image) {
  Status s = Check(options, color, "FruitTexture");
  if (!s.ok()) return s;
  TextureImage out = TextureImage::Blank(options.width, options.height, 3);
  const std::uint64_t seed = SplitMix(options.seed);
  const Eigen::Vector3d base = color.cast<double>();
  const Eigen::Vector3d ends = Mix(base, Eigen::Vector3d(0.2, 0.3, 0.05), 0.5);
  const Eigen::Vector3d blush(std::min(1.0, 0.9 * base.x() + 0.25),
                              0.45 * base.y(), 0.45 * base.z());
  const Eigen::Vector3d speck = Mix(base, Eigen::Vector3d(0.9, 0.85, 0.6), 0.6);
  for (int y = 0; y < out.height; ++y) {
    const double v = 1.0 - (y + 0.5) / out.height;
    for (int x = 0; x < out.width; ++x) {
      const double u = (x + 0.5) / out.width;
      const double streak = Fbm(u, v * 0.5, 24, 3, seed) - 0.5;
      // Blush on one side (periodic in u), streaked along the fruit.
      const double side =
          0.5 + 0.5 * std::cos(2.0 * kPi * u +
                               2.0 * (Fbm(u, v, 3, 2, seed + 5) - 0.5));
      Eigen::Vector3d c =
          Mix(base, blush, Clamp01(side * side * (0.8 + streak)));
      // Stalk cavity and calyx darker and greener.
      const double end =
          std::max(SmoothStep(0.18, 0.0, v), SmoothStep(0.85, 1.0, v));
      c = Mix(c, ends, end);
      c = Mix(c, speck, 0.7 * Dots(u, v, 40, 0.35, 1.0, seed + 9));
      Put(c, 255, out.At(x, y), 3);
    }
  }
  *image = std::move(out);
  return Status::Ok();
}

}  // namespace texture
}  // namespace plantkit
