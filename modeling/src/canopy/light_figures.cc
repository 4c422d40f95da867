#include "plantkit/modeling/canopy/light_figures.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "plantkit/data_formats/enum_names.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

constexpr EnumName<SkyWeighting> kWeightingNames[] = {
    {SkyWeighting::kSolidAngle, "solid_angle"},
    {SkyWeighting::kUniformOvercast, "uoc"},
    {SkyWeighting::kStandardOvercast, "soc"},
};

// den Dulk's turtle: (elevation, azimuth) of the 46 sector centres and the
// RATP weights per elevation band (uniform and standard overcast).
struct TurtleBand {
  double elevation_deg;
  int count;
  double first_azimuth_deg;
  double uoc;
  double soc;
};
constexpr TurtleBand kTurtleBands[] = {
    {9.23, 10, 0.0, 0.007, 0.0043},    // azimuths listed below
    {10.81, 5, 36.0, 0.0086, 0.0055},  // every 72 deg
    {26.57, 5, 0.0, 0.017, 0.014},     //
    {31.08, 10, 0.0, 0.0224, 0.0197},  // azimuths listed below
    {47.41, 5, 0.0, 0.0317, 0.0336},   //
    {52.62, 5, 36.0, 0.036, 0.0399},   //
    {69.16, 5, 0.0, 0.0405, 0.0495},   //
    {90.0, 1, 180.0, 0.0377, 0.0481},  // zenith
};
// The two 10-direction bands sit in pairs around the 72-degree spokes.
constexpr double kBand923Azimuths[] = {12.23,  59.77,  84.23,  131.77, 156.23,
                                       203.77, 228.23, 275.77, 300.23, 347.77};
constexpr double kBand3108Azimuths[] = {23.27,  48.73,  95.27,  120.73, 167.27,
                                        192.73, 239.27, 264.73, 311.27, 336.73};

Status Invalid(const std::string& what) {
  return Status::InvalidInput("ERROR (ComputeLightFigures): " + what);
}

Eigen::Vector3d DirectionOf(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * kPi / 180.0;
  const double a = azimuth_deg * kPi / 180.0;
  return Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a),
                         std::sin(e));
}

std::vector<SkyDirection> NormalisedSky(const LightFiguresOptions& options) {
  std::vector<SkyDirection> sky =
      options.sky.empty() ? TurtleSky46(options.weighting) : options.sky;
  double sum = 0.0;
  for (const SkyDirection& s : sky) sum += s.weight;
  for (SkyDirection& s : sky) {
    s.weight /= sum;
    s.direction.normalize();
  }
  return sky;
}

}  // namespace

const char* ToString(SkyWeighting weighting) {
  return NameOf(kWeightingNames, weighting);
}

bool FromString(const std::string& name, SkyWeighting* weighting) {
  return ValueOf(kWeightingNames, name, weighting);
}

std::vector<SkyDirection> TurtleSky46(SkyWeighting weighting) {
  std::vector<SkyDirection> sky;
  for (const TurtleBand& band : kTurtleBands) {
    for (int k = 0; k < band.count; ++k) {
      SkyDirection s;
      s.elevation_deg = band.elevation_deg;
      if (band.count == 10) {
        s.azimuth_deg = band.elevation_deg < 10.0 ? kBand923Azimuths[k]
                                                  : kBand3108Azimuths[k];
      } else {
        s.azimuth_deg = band.first_azimuth_deg + 72.0 * k;
      }
      s.direction = DirectionOf(s.elevation_deg, s.azimuth_deg);
      s.weight = weighting == SkyWeighting::kSolidAngle        ? 1.0
                 : weighting == SkyWeighting::kUniformOvercast ? band.uoc
                                                               : band.soc;
      sky.push_back(s);
    }
  }
  double sum = 0.0;
  for (const SkyDirection& s : sky) sum += s.weight;
  for (SkyDirection& s : sky) s.weight /= sum;
  return sky;
}

bool LightFiguresOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  double sum = 0.0;
  for (size_t i = 0; i < sky.size(); ++i) {
    if (!sky[i].direction.allFinite() || !(sky[i].direction.norm() > 0.0)) {
      return fail("sky[" + std::to_string(i) +
                  "].direction is not a direction");
    }
    if (!(sky[i].weight >= 0.0) || !std::isfinite(sky[i].weight)) {
      return fail("sky[" + std::to_string(i) + "].weight must be >= 0");
    }
    sum += sky[i].weight;
  }
  if (!sky.empty() && !(sum > 0.0)) return fail("sky weights sum to 0");
  if (!(cell_size >= 0.0) || !std::isfinite(cell_size)) {
    return fail("cell_size must be >= 0 (0: automatic)");
  }
  if (cells_across_smallest_leaf < 1 || cells_across_smallest_leaf > 10000) {
    return fail("cells_across_smallest_leaf must be in 1..10000");
  }
  if (max_grid_side < 1 || max_grid_side > 65536) {
    return fail("max_grid_side must be in 1..65536");
  }
  if (build_threads < 0 || build_threads > 1024) {
    return fail("build_threads must be in 0..1024");
  }
  return true;
}

std::string LightFigures::BriefReport() const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "light figures: %zu leaves, TLA %.4g m^2, STAR %.4f "
                "(PA/TLA %.4f) over %zu directions, cell %.3g m, %ld rays "
                "(%s), %.3f s",
                leaf_area.size(), total_leaf_area, mean_star,
                mean_projected_ratio, directions.size(), cell_size, rays_cast,
                ToString(engine), seconds);
  return line;
}

Status ComputeLightFigures(const std::vector<TriangleMesh>& leaves,
                           const LightFiguresOptions& options,
                           LightFigures* figures) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) return Invalid(error);
  if (figures == nullptr) return Invalid("figures is null");
  LightFigures out;
  out.engine = options.engine;
  const std::vector<SkyDirection> sky = NormalisedSky(options);

  // One triangle soup, group = leaf; areas and normals per triangle.
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<int> groups;
  std::vector<Eigen::Vector3d> area_normals;  // normal * area per triangle
  out.leaf_area.assign(leaves.size(), 0.0);
  for (size_t i = 0; i < leaves.size(); ++i) {
    const TriangleMesh& mesh = leaves[i];
    const std::string name = "leaf " + std::to_string(i);
    if (mesh.indices.size() % 3 != 0) {
      return Invalid(name + ": indices are not a multiple of 3");
    }
    const std::uint32_t base = static_cast<std::uint32_t>(vertices.size());
    for (const Eigen::Vector3f& p : mesh.positions) {
      if (!p.allFinite()) return Invalid(name + ": a vertex is not finite");
      vertices.push_back(p);
    }
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      for (int k = 0; k < 3; ++k) {
        if (mesh.indices[t + k] >= mesh.positions.size()) {
          return Invalid(name + ": index " +
                         std::to_string(mesh.indices[t + k]) + " out of range");
        }
        indices.push_back(base + mesh.indices[t + k]);
      }
      const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
      const Eigen::Vector3d b =
          mesh.positions[mesh.indices[t + 1]].cast<double>();
      const Eigen::Vector3d c =
          mesh.positions[mesh.indices[t + 2]].cast<double>();
      const Eigen::Vector3d an = 0.5 * (b - a).cross(c - a);
      area_normals.push_back(an);
      out.leaf_area[i] += an.norm();
      groups.push_back(static_cast<int>(i));
    }
    out.total_leaf_area += out.leaf_area[i];
  }
  out.leaf_star.assign(leaves.size(), 0.0);
  if (!(out.total_leaf_area > 0.0)) {
    out.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    *figures = std::move(out);
    return Status::Ok();
  }

  // The cell: fine against the smallest leaf, bounded by the grid size the
  // plant's largest extent allows.
  Eigen::Vector3d lo = vertices.front().cast<double>(), hi = lo;
  for (const Eigen::Vector3f& v : vertices) {
    lo = lo.cwiseMin(v.cast<double>());
    hi = hi.cwiseMax(v.cast<double>());
  }
  const double diagonal = (hi - lo).norm();
  double cell = options.cell_size;
  if (cell == 0.0) {
    double smallest = std::numeric_limits<double>::infinity();
    for (double a : out.leaf_area) {
      if (a > 0.0) smallest = std::min(smallest, a);
    }
    cell = std::sqrt(smallest) / options.cells_across_smallest_leaf;
  }
  cell = std::max(cell, diagonal / options.max_grid_side);
  if (!(cell > 0.0)) cell = 1e-3;
  out.cell_size = cell;
  const double cell_area = cell * cell;

  RayQuery::Options query_options;
  query_options.engine = options.engine;
  query_options.build_threads = options.build_threads;
  // The input is checked above: a refusal here is the ray engine's (Embree
  // without a device), returned rather than thrown.
  RayQuery query;
  try {
    query = RayQuery(vertices, indices, groups, query_options);
  } catch (const std::invalid_argument& e) {
    return Status::Internal(e.what());
  }
  std::vector<double> displayed(leaves.size());
  for (const SkyDirection& s : sky) {
    const Eigen::Vector3d w = s.direction;
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ().cross(w);
    if (e1.norm() < 1e-9) e1 = Eigen::Vector3d::UnitX();
    e1.normalize();
    const Eigen::Vector3d e2 = w.cross(e1);
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0;
    double v0 = u0, v1 = -u0, w0 = u0, w1 = -u0;
    for (const Eigen::Vector3f& vf : vertices) {
      const Eigen::Vector3d p = vf.cast<double>();
      u0 = std::min(u0, p.dot(e1));
      u1 = std::max(u1, p.dot(e1));
      v0 = std::min(v0, p.dot(e2));
      v1 = std::max(v1, p.dot(e2));
      w0 = std::min(w0, p.dot(w));
      w1 = std::max(w1, p.dot(w));
    }
    DirectionLightFigures d;
    d.sky = s;
    d.grid_u = std::max(1, static_cast<int>(std::ceil((u1 - u0) / cell)));
    d.grid_v = std::max(1, static_cast<int>(std::ceil((v1 - v0) / cell)));
    const double margin = 0.01 * diagonal + cell;
    const double depth = (w1 - w0) + 2.0 * margin;
    std::fill(displayed.begin(), displayed.end(), 0.0);
    RayHit hit;
    for (int a = 0; a < d.grid_u; ++a) {
      for (int b = 0; b < d.grid_v; ++b) {
        const Eigen::Vector3d origin = (u0 + (a + 0.5) * cell) * e1 +
                                       (v0 + (b + 0.5) * cell) * e2 +
                                       (w1 + margin) * w;
        if (query.FirstHit(origin, -w, depth, &hit)) {
          displayed[hit.group] += cell_area;
        }
      }
    }
    out.rays_cast += static_cast<long>(d.grid_u) * d.grid_v;
    for (size_t i = 0; i < leaves.size(); ++i) {
      d.silhouette_area += displayed[i];
      if (out.leaf_area[i] > 0.0) {
        out.leaf_star[i] += s.weight * displayed[i] / out.leaf_area[i];
      }
    }
    for (const Eigen::Vector3d& an : area_normals) {
      d.projected_area += std::abs(an.dot(w));
    }
    d.star = d.silhouette_area / out.total_leaf_area;
    out.mean_star += s.weight * d.star;
    out.mean_projected_ratio +=
        s.weight * d.projected_area / out.total_leaf_area;
    out.directions.push_back(d);
  }
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  *figures = std::move(out);
  return Status::Ok();
}

Status ComputeLightFigures(const std::vector<VisibilityLeaf>& leaves,
                           const LightFiguresOptions& options,
                           LightFigures* figures) {
  std::vector<TriangleMesh> world(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    if (leaves[i].shape == nullptr) {
      return Invalid("leaf " + std::to_string(i) + ": shape is null");
    }
    const Eigen::Matrix3d r =
        leaves[i].orientation.normalized().toRotationMatrix();
    world[i].indices = leaves[i].shape->indices;
    for (const Eigen::Vector3f& p : leaves[i].shape->positions) {
      world[i].positions.push_back(
          (leaves[i].insertion + r * p.cast<double>()).cast<float>());
    }
  }
  return ComputeLightFigures(world, options, figures);
}

}  // namespace plantkit
