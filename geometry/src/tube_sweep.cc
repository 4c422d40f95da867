#include "plantkit/geometry/tube_sweep.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "plantkit/data_formats/check.h"

namespace plantkit {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Output cursors into a mesh whose buffers are already sized.
struct MeshWriter {
  float* pos;
  float* nrm;
  float* uv;  // nullptr when no texture coordinates
  std::uint32_t* idx;
  std::uint32_t next_vertex;  // index of the next vertex written
};

inline void PutVertex(MeshWriter* w,
                      float px,
                      float py,
                      float pz,
                      float nx,
                      float ny,
                      float nz,
                      float u,
                      float v) {
  w->pos[0] = px;
  w->pos[1] = py;
  w->pos[2] = pz;
  w->pos += 3;
  w->nrm[0] = nx;
  w->nrm[1] = ny;
  w->nrm[2] = nz;
  w->nrm += 3;
  if (w->uv) {
    w->uv[0] = u;
    w->uv[1] = v;
    w->uv += 2;
  }
  ++w->next_vertex;
}

inline void PutTriangle(MeshWriter* w,
                        std::uint32_t a,
                        std::uint32_t b,
                        std::uint32_t c) {
  w->idx[0] = a;
  w->idx[1] = b;
  w->idx[2] = c;
  w->idx += 3;
}

}  // namespace

long long TubeVertexCount(const TubeSweepOptions& options, int num_sections) {
  PLANTKIT_CHECK(num_sections >= 2)
      << "num_sections = " << num_sections << " (must be >= 2)";
  const long long h = options.horizon_division;
  const long long n = num_sections;
  long long v = options.tip == TubeTip::kObliqueCap ? n * (h + 1) + 1 + h
                                                    : (n - 1) * (h + 1) + h;
  if (options.base_cap) v += 1 + h;
  return v;
}

long long TubeTriangleCount(const TubeSweepOptions& options, int num_sections) {
  PLANTKIT_CHECK(num_sections >= 2)
      << "num_sections = " << num_sections << " (must be >= 2)";
  const long long h = options.horizon_division;
  const long long n = num_sections;
  long long t = options.tip == TubeTip::kObliqueCap ? 2 * h * (n - 1) + h
                                                    : 2 * h * (n - 2) + h;
  if (options.base_cap) t += h;
  return t;
}

TubeSweeper::TubeSweeper(int horizon_division) : h_(horizon_division) {
  PLANTKIT_CHECK(horizon_division >= 3)
      << "horizon_division = " << horizon_division << " (must be >= 3)";
  cos_.resize(h_ + 1);
  sin_.resize(h_ + 1);
  for (int j = 0; j <= h_; ++j) {
    const double a = 2.0 * kPi * j / h_;
    cos_[j] = static_cast<float>(std::cos(a));
    sin_[j] = static_cast<float>(std::sin(a));
  }
  cos_[h_] = cos_[0];  // exact seam
  sin_[h_] = sin_[0];
}

void TubeSweeper::Append(const std::vector<TubeSection>& sections,
                         const TubeSweepOptions& options,
                         TriangleMesh* mesh) const {
  PLANTKIT_CHECK(mesh != nullptr) << "mesh is null";
  PLANTKIT_CHECK(mesh->positions.empty() ||
                 mesh->uvs.size() ==
                     (options.texture_coordinates ? mesh->positions.size() : 0))
      << "the mesh has " << mesh->uvs.size() << " uvs for "
      << mesh->positions.size()
      << " vertices, texture_coordinates = " << options.texture_coordinates;
  const int n = static_cast<int>(sections.size());
  const std::size_t first_vertex = mesh->positions.size();
  const std::size_t first_index = mesh->indices.size();
  const std::size_t nv = first_vertex + TubeVertexCount(options, n);
  mesh->positions.resize(nv);
  mesh->normals.resize(nv);
  if (options.texture_coordinates) mesh->uvs.resize(nv);
  mesh->indices.resize(first_index + 3 * TubeTriangleCount(options, n));
  Write(sections, options, mesh, first_vertex, first_index);
}

void TubeSweeper::Write(const std::vector<TubeSection>& sections,
                        const TubeSweepOptions& options,
                        TriangleMesh* mesh,
                        std::size_t first_vertex,
                        std::size_t first_index) const {
  PLANTKIT_CHECK(mesh != nullptr) << "mesh is null";
  PLANTKIT_CHECK(options.horizon_division == h_)
      << "options.horizon_division = " << options.horizon_division
      << " but the sweeper was built for " << h_;
  const int num_sections = static_cast<int>(sections.size());
  PLANTKIT_CHECK(num_sections >= 2)
      << "sections.size() = " << num_sections << " (must be >= 2)";
  const std::size_t nv = TubeVertexCount(options, num_sections);
  const std::size_t ni = 3 * TubeTriangleCount(options, num_sections);
  PLANTKIT_CHECK(
      mesh->positions.size() >= first_vertex + nv &&
      mesh->normals.size() >= first_vertex + nv &&
      (!options.texture_coordinates || mesh->uvs.size() >= first_vertex + nv) &&
      mesh->indices.size() >= first_index + ni)
      << "the mesh is too small for " << nv << " vertices from " << first_vertex
      << " and " << ni << " indices from " << first_index;
  PLANTKIT_CHECK(first_vertex + nv <= (std::size_t{1} << 32))
      << "vertex indices would exceed 32 bits";

  MeshWriter writer{
      mesh->positions[first_vertex].data(), mesh->normals[first_vertex].data(),
      options.texture_coordinates ? mesh->uvs[first_vertex].data() : nullptr,
      mesh->indices.data() + first_index,
      static_cast<std::uint32_t>(first_vertex)};
  MeshWriter* w = &writer;
  const int h = h_;
  const float* cs = cos_.data();
  const float* sn = sin_.data();
  const bool apex = options.tip == TubeTip::kApex;
  const int side_rings = apex ? num_sections - 1 : num_sections;
  const float inv_h = 1.0f / static_cast<float>(h);

  // Base cap: centre then h rim vertices, normal -T, seen from below.
  if (options.base_cap) {
    const TubeSection& g = sections[0];
    const Eigen::Vector3f c = g.center.cast<float>();
    const Eigen::Vector3f t = g.tangent.cast<float>();
    const Eigen::Vector3f n = g.normal.cast<float>();
    const Eigen::Vector3f b = g.tangent.cross(g.normal).cast<float>();
    const float r = static_cast<float>(g.radius);
    const std::uint32_t center = w->next_vertex;
    PutVertex(w, c.x(), c.y(), c.z(), -t.x(), -t.y(), -t.z(), 0.5f, 0.0f);
    for (int j = 0; j < h; ++j) {
      const Eigen::Vector3f d = cs[j] * n + sn[j] * b;
      PutVertex(w, c.x() + r * d.x(), c.y() + r * d.y(), c.z() + r * d.z(),
                -t.x(), -t.y(), -t.z(), j * inv_h, 0.0f);
    }
    for (int j = 0; j < h; ++j) {
      const std::uint32_t a = center + 1 + j;
      const std::uint32_t next = center + 1 + (j + 1) % h;
      PutTriangle(w, center, next, a);
    }
  }

  // Side rings: h + 1 vertices each (the seam is duplicated for u = 1).
  const std::uint32_t first_ring = w->next_vertex;
  const int last = num_sections - 1;
  for (int i = 0; i < side_rings; ++i) {
    const TubeSection& g = sections[i];
    const float cx = static_cast<float>(g.center.x());
    const float cy = static_cast<float>(g.center.y());
    const float cz = static_cast<float>(g.center.z());
    const Eigen::Vector3d bd = g.tangent.cross(g.normal);
    const float nx = static_cast<float>(g.normal.x());
    const float ny = static_cast<float>(g.normal.y());
    const float nz = static_cast<float>(g.normal.z());
    const float bx = static_cast<float>(bd.x());
    const float by = static_cast<float>(bd.y());
    const float bz = static_cast<float>(bd.z());
    const float r = static_cast<float>(g.radius);
    const float rp = static_cast<float>(g.radius_slope);
    // Normal of the swept tube: (dir - r' T) / sqrt(1 + r'^2).
    const float inv = 1.0f / std::sqrt(1.0f + rp * rp);
    const float tx = static_cast<float>(g.tangent.x());
    const float ty = static_cast<float>(g.tangent.y());
    const float tz = static_cast<float>(g.tangent.z());
    const float ntx = -rp * tx;
    const float nty = -rp * ty;
    const float ntz = -rp * tz;
    // The oblique cut moves the tip ring's points along T by r tan cos(a).
    const float cut = (i == last && !apex)
                          ? static_cast<float>(options.tip_cut_tan) * r
                          : 0.0f;
    const float v = static_cast<float>(g.v);
    float* pos = w->pos;
    float* nrm = w->nrm;
    for (int j = 0; j <= h; ++j) {
      const float dx = cs[j] * nx + sn[j] * bx;
      const float dy = cs[j] * ny + sn[j] * by;
      const float dz = cs[j] * nz + sn[j] * bz;
      const float ct = cut * cs[j];
      pos[0] = cx + r * dx + ct * tx;
      pos[1] = cy + r * dy + ct * ty;
      pos[2] = cz + r * dz + ct * tz;
      nrm[0] = (dx + ntx) * inv;
      nrm[1] = (dy + nty) * inv;
      nrm[2] = (dz + ntz) * inv;
      pos += 3;
      nrm += 3;
    }
    w->pos = pos;
    w->nrm = nrm;
    if (w->uv) {
      float* uv = w->uv;
      for (int j = 0; j <= h; ++j) {
        uv[0] = j * inv_h;
        uv[1] = v;
        uv += 2;
      }
      w->uv = uv;
    }
    w->next_vertex += h + 1;
  }
  {
    const std::uint32_t stride = h + 1;
    std::uint32_t* idx = w->idx;
    for (int i = 0; i + 1 < side_rings; ++i) {
      const std::uint32_t row = first_ring + i * stride;
      for (int j = 0; j < h; ++j) {
        const std::uint32_t v00 = row + j;
        const std::uint32_t v01 = v00 + 1;
        const std::uint32_t v10 = v00 + stride;
        const std::uint32_t v11 = v10 + 1;
        idx[0] = v00;
        idx[1] = v01;
        idx[2] = v11;
        idx[3] = v00;
        idx[4] = v11;
        idx[5] = v10;
        idx += 6;
      }
    }
    w->idx = idx;
  }

  const TubeSection& tip = sections[last];
  const float v_tip = static_cast<float>(tip.v);
  if (apex) {
    // Apex: one vertex per side face so each carries its face's cone normal.
    const TubeSection& g = sections[last - 1];
    const Eigen::Vector3d bd = g.tangent.cross(g.normal);
    const double rp = g.radius_slope;
    const double inv = 1.0 / std::sqrt(1.0 + rp * rp);
    const std::uint32_t ring = first_ring + (side_rings - 1) * (h + 1);
    const std::uint32_t apex_vertex = w->next_vertex;
    for (int j = 0; j < h; ++j) {
      const double a = 2.0 * kPi * (j + 0.5) / h;
      const Eigen::Vector3d n =
          (std::cos(a) * g.normal + std::sin(a) * bd - rp * g.tangent) * inv;
      PutVertex(w, static_cast<float>(tip.center.x()),
                static_cast<float>(tip.center.y()),
                static_cast<float>(tip.center.z()), static_cast<float>(n.x()),
                static_cast<float>(n.y()), static_cast<float>(n.z()),
                (j + 0.5f) * inv_h, v_tip);
    }
    for (int j = 0; j < h; ++j) {
      PutTriangle(w, ring + j, ring + j + 1, apex_vertex + j);
    }
  } else {
    // Oblique cap: plane through the tip centre with normal T - tan N.
    const Eigen::Vector3d nd =
        (tip.tangent - options.tip_cut_tan * tip.normal).normalized();
    const Eigen::Vector3f n = nd.cast<float>();
    const std::uint32_t center = w->next_vertex;
    PutVertex(w, static_cast<float>(tip.center.x()),
              static_cast<float>(tip.center.y()),
              static_cast<float>(tip.center.z()), n.x(), n.y(), n.z(), 0.5f,
              v_tip);
    // Rim: copies of the tip ring's positions with the flat cap normal.
    const float* rim = w->pos - 3 * (1 + (h + 1));  // start of the tip ring
    for (int j = 0; j < h; ++j) {
      PutVertex(w, rim[3 * j], rim[3 * j + 1], rim[3 * j + 2], n.x(), n.y(),
                n.z(), j * inv_h, v_tip);
    }
    for (int j = 0; j < h; ++j) {
      PutTriangle(w, center, center + 1 + j, center + 1 + (j + 1) % h);
    }
  }
}

}  // namespace plantkit
