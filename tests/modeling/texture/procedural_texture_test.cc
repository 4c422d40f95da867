#include "plantkit/modeling/texture/procedural_texture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "plantkit/modeling/canopy/organ_template.h"

namespace plantkit {
namespace texture {
namespace {

ProceduralTextureOptions Size(int n, std::uint64_t seed = 1) {
  ProceduralTextureOptions o;
  o.width = o.height = n;
  o.seed = seed;
  return o;
}

double Luma(const TextureImage& im, int x, int y) {
  const std::uint8_t* p = im.At(x, y);
  return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
}

// Mean absolute luma step between columns a and b.
double ColumnStep(const TextureImage& im, int a, int b) {
  double sum = 0;
  for (int y = 0; y < im.height; ++y)
    sum += std::fabs(Luma(im, a, y) - Luma(im, b, y));
  return sum / im.height;
}
double RowStep(const TextureImage& im, int a, int b) {
  double sum = 0;
  for (int x = 0; x < im.width; ++x)
    sum += std::fabs(Luma(im, x, a) - Luma(im, x, b));
  return sum / im.width;
}

TEST(ProceduralTexture, NoiseIsPeriodicAndInUnitRange) {
  for (double x : {0.0, 0.13, 0.5, 0.77})
    for (double y : {0.0, 0.31, 0.9}) {
      const double n = TileableNoise(x, y, 8, 3);
      EXPECT_GE(n, 0.0);
      EXPECT_LE(n, 1.0);
      EXPECT_NEAR(n, TileableNoise(x + 1.0, y, 8, 3), 1e-12);
      EXPECT_NEAR(n, TileableNoise(x, y + 1.0, 8, 3), 1e-12);
    }
  EXPECT_NE(TileableNoise(0.3, 0.3, 8, 3), TileableNoise(0.3, 0.3, 8, 4));
}

TEST(ProceduralTexture, BarkIsSeededDeterministicAndTilesWithoutSeam) {
  const BarkParameters trunk =
      BarkParametersFor(BranchType::kTrunk, {0.30f, 0.22f, 0.15f});
  TextureImage a, b, c;
  ASSERT_TRUE(BarkTexture(trunk, Size(128), &a).ok());
  ASSERT_TRUE(BarkTexture(trunk, Size(128), &b).ok());
  ASSERT_TRUE(BarkTexture(trunk, Size(128, 2), &c).ok());
  EXPECT_EQ(a.channels, 3);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
  // The wrap-around step (last column to first, last row to first) is no
  // larger than a typical step inside the image: u wraps around the axis
  // and v repeats along it.
  double inside_u = 0, inside_v = 0;
  for (int k = 0; k + 1 < 128; ++k) {
    inside_u += ColumnStep(a, k, k + 1) / 127;
    inside_v += RowStep(a, k, k + 1) / 127;
  }
  EXPECT_LT(ColumnStep(a, 127, 0), 2.0 * inside_u);
  EXPECT_LT(RowStep(a, 127, 0), 2.0 * inside_v);
}

TEST(ProceduralTexture, BarkFurrowsRunAlongTheAxis) {
  TextureImage im;
  ASSERT_TRUE(
      BarkTexture(BarkParametersFor(BranchType::kTrunk, {0.3f, 0.22f, 0.15f}),
                  Size(128), &im)
          .ok());
  // Furrows are vertical: luma varies more across u (between columns) than
  // along v (between rows).
  double across = 0, along = 0;
  for (int k = 0; k + 1 < 128; ++k) {
    across += ColumnStep(im, k, k + 1);
    along += RowStep(im, k, k + 1);
  }
  EXPECT_GT(across, 1.5 * along);
  // Old wood is more contrasted than a shoot of the same colour.
  TextureImage shoot;
  ASSERT_TRUE(
      BarkTexture(BarkParametersFor(BranchType::kShoot, {0.3f, 0.22f, 0.15f}),
                  Size(128), &shoot)
          .ok());
  const auto spread = [](const TextureImage& t) {
    double mean = 0, var = 0;
    const int n = t.width * t.height;
    for (int y = 0; y < t.height; ++y)
      for (int x = 0; x < t.width; ++x) mean += Luma(t, x, y) / n;
    for (int y = 0; y < t.height; ++y)
      for (int x = 0; x < t.width; ++x)
        var += std::pow(Luma(t, x, y) - mean, 2) / n;
    return std::sqrt(var);
  };
  EXPECT_GT(spread(im), 1.5 * spread(shoot));
}

// The leaf image is a picture of the blade: its opaque area and each row's
// opaque extent are the outline's, and a blade's margin vertices mapped onto
// it (LeafImageUv) sit on that extent.
TEST(ProceduralTexture, LeafAlphaIsTheOutlineAndCoversTheBlade) {
  for (const char* outline : {"elliptic", "ovate", "lanceolate"}) {
    LeafParameters leaf;
    leaf.outline = outline;
    leaf.teeth = 0;
    TextureImage im;
    ASSERT_TRUE(LeafTexture(leaf, Size(256), &im).ok());
    ASSERT_EQ(im.channels, 4);
    int opaque = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) opaque += im.At(x, y)[3] == 255;
    double outline_area = 0;  // of the unit square: mean relative width
    for (int k = 0; k < 100000; ++k) {
      double w = 0;
      canopy::OutlineWidth(outline, (k + 0.5) / 1e5, &w);
      outline_area += w / 1e5;
    }
    EXPECT_NEAR(double(opaque) / (256 * 256), outline_area, 0.02 * outline_area)
        << outline;
    // Row by row the opaque extent is the outline's half-width...
    for (int y = 4; y < 252; ++y) {
      double w = 0;
      canopy::OutlineWidth(outline, 1.0 - (y + 0.5) / 256, &w);
      int x = 128;
      while (x < 255 && im.At(x + 1, y)[3] == 255) ++x;
      EXPECT_NEAR(x + 1 - 128, 128 * w, 1.5) << outline << " row " << y;
    }
    // ... and a blade's margin vertices, mapped by LeafImageUv, sit on it.
    const TriangleMesh blade = canopy::LeafBladeMesh(0.07, 2, outline, 20, 8);
    for (const Eigen::Vector2f& uv : blade.uvs) {
      if (uv.x() != 1.0f || uv.y() < 0.02f || uv.y() > 0.98f) continue;
      Eigen::Vector2f mapped;
      ASSERT_TRUE(LeafImageUv(outline, uv, &mapped));
      const int y = std::min(255, int((1 - mapped.y()) * 256));
      int x = 128;
      while (x < 255 && im.At(x + 1, y)[3] == 255) ++x;
      EXPECT_NEAR(mapped.x() * 256, x + 1, 2.0) << outline << " v " << uv.y();
    }
  }
}

TEST(ProceduralTexture, LeafHasMidribVeinsAndSerrateMargin) {
  LeafParameters leaf;
  leaf.color = {0.2f, 0.45f, 0.12f};
  TextureImage im;
  ASSERT_TRUE(LeafTexture(leaf, Size(256), &im).ok());
  // The midrib column is opaque from base to tip and lighter than the blade
  // a little to its side.
  double midrib = 0, blade = 0;
  for (int y = 8; y < 248; ++y) {
    EXPECT_EQ(im.At(128, y)[3], 255) << y;
    midrib += Luma(im, 128, y);
    blade += Luma(im, 112, y);
  }
  EXPECT_GT(midrib, 1.1 * blade);
  // The margin, as a fraction of the outline's half-width, drops by the
  // tooth depth once per tooth.
  std::vector<double> extent;
  for (int y = 40; y < 216; ++y) {
    int x = 128;
    while (x < 255 && im.At(x + 1, y)[3] == 255) ++x;
    double w = 0;
    canopy::OutlineWidth(leaf.outline, 1.0 - (y + 0.5) / 256, &w);
    extent.push_back((x + 0.5 - 128) / (128 * w));
  }
  int jumps = 0;
  for (size_t k = 1; k < extent.size(); ++k)
    jumps += std::fabs(extent[k] - extent[k - 1]) > 0.5 * leaf.tooth_depth;
  const int teeth_in_range = static_cast<int>(leaf.teeth * 176.0 / 256.0);
  EXPECT_GE(jumps, teeth_in_range - 2);
  EXPECT_LE(jumps, teeth_in_range + 2);
  // Secondary veins: along a column between midrib and margin the luma has
  // one bright band per vein pair.
  std::vector<double> column;
  for (int y = 20; y < 236; ++y) column.push_back(Luma(im, 104, y));
  double mean = 0;
  for (double c : column) mean += c / column.size();
  int bands = 0;
  for (size_t y = 1; y < column.size(); ++y)
    bands += column[y] > mean + 6 && column[y - 1] <= mean + 6;
  EXPECT_GE(bands, leaf.vein_pairs - 2);
  EXPECT_LE(bands, leaf.vein_pairs + 1);
}

TEST(ProceduralTexture, PetalAndFruitGradients) {
  TextureImage petal, fruit;
  ASSERT_TRUE(PetalTexture({0.9f, 0.8f, 0.85f}, Size(128), &petal).ok());
  // Deeper at the base (disc centre) than at the margin.
  EXPECT_LT(Luma(petal, 64, 64) + 20, Luma(petal, 64, 2));
  ASSERT_TRUE(FruitTexture({0.55f, 0.6f, 0.15f}, Size(128), &fruit).ok());
  // The blush side (u = 0) is redder than the opposite side (u = 0.5).
  const auto redness = [&](int x) {
    double r = 0;
    for (int y = 40; y < 88; ++y) r += fruit.At(x, y)[0] - fruit.At(x, y)[1];
    return r / 48;
  };
  EXPECT_GT(redness(2), redness(64) + 20);
  // Stalk end darker than the middle of the fruit.
  double end = 0, middle = 0;
  for (int x = 0; x < 128; ++x)
    end += Luma(fruit, x, 126), middle += Luma(fruit, x, 64);
  EXPECT_LT(end, middle);
}

TEST(ProceduralTexture, InvalidOptionsNameTheField) {
  TextureImage im;
  ProceduralTextureOptions o = Size(96);
  Status s = BarkTexture(BarkParameters(), o, &im);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("power of two"), std::string::npos);
  o.require_power_of_two = false;
  EXPECT_TRUE(BarkTexture(BarkParameters(), o, &im).ok());
  EXPECT_EQ(im.width, 96);
  LeafParameters leaf;
  leaf.outline = "spiky";
  s = LeafTexture(leaf, Size(64), &im);
  EXPECT_NE(s.message().find("spiky"), std::string::npos);
  s = PetalTexture({2.0f, 0.f, 0.f}, Size(64), &im);
  EXPECT_NE(s.message().find("color"), std::string::npos);
}

}  // namespace
}  // namespace texture
}  // namespace plantkit
