#include "plantkit/data_formats/coordinate_bounds.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace plantkit {
namespace {

std::string Format(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

std::string Why(const Eigen::Vector3d& p) {
  return Format(p) + " m is " +
         (p.allFinite() ? "beyond the accepted range |x| <= 1e8 m"
                        : "not finite");
}

// The bound is exact in float, so a float test equals the double one.
static_assert(static_cast<double>(static_cast<float>(kMaxAbsCoordinate)) ==
                  kMaxAbsCoordinate,
              "kMaxAbsCoordinate must be a float");

// True when every position is accepted; then *box holds them all. One pass in
// float without an early exit (it vectorizes: a scene's vertices are checked on
// every read); NaN fails the comparison.
bool AllPositionsAccepted(const std::vector<Eigen::Vector3f>& positions,
                          Eigen::AlignedBox3d* box) {
  constexpr float kBound = static_cast<float>(kMaxAbsCoordinate);
  int accepted = 1;
  Eigen::Array3f lo = Eigen::Array3f::Constant(kBound);
  Eigen::Array3f hi = Eigen::Array3f::Constant(-kBound);
  for (const Eigen::Vector3f& p : positions) {
    accepted &= (std::fabs(p.x()) <= kBound) & (std::fabs(p.y()) <= kBound) &
                (std::fabs(p.z()) <= kBound);
    lo = lo.min(p.array());
    hi = hi.max(p.array());
  }
  if (!accepted) return false;
  if (!positions.empty()) {
    box->extend(lo.cast<double>().matrix());
    box->extend(hi.cast<double>().matrix());
  }
  return true;
}

bool AllFinite(const std::vector<Eigen::Vector3f>& normals) {
  constexpr float kMax = std::numeric_limits<float>::max();
  int finite = 1;
  for (const Eigen::Vector3f& n : normals) {
    finite &= (std::fabs(n.x()) <= kMax) & (std::fabs(n.y()) <= kMax) &
              (std::fabs(n.z()) <= kMax);
  }
  return finite != 0;
}

}  // namespace

bool IsAcceptedCoordinate(const Eigen::Vector3d& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxAbsCoordinate;
}

Status CheckPlantCoordinates(const PlantGraph& graph,
                             const std::string& source) {
  for (int i = 0; i < graph.size(); ++i) {
    const Eigen::Vector3d& p = graph.node(i).position;
    if (!IsAcceptedCoordinate(p)) {
      return Status::InvalidInput(source + ": node " + std::to_string(i) +
                                  ": position " + Why(p));
    }
  }
  return Status::Ok();
}

Status CheckSceneCoordinates(const Scene& scene, const std::string& source) {
  // Each pool mesh once (instancing files store a mesh once), then each
  // node's world placement of it through the mesh's bounding box corners: a
  // bound on every drawn vertex without expanding the instances.
  std::vector<Eigen::AlignedBox3d> boxes(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const TriangleMesh& mesh = scene.meshes[m].geometry;
    if (AllPositionsAccepted(mesh.positions, &boxes[m]) &&
        AllFinite(mesh.normals)) {
      continue;
    }
    // A bad vertex: find the first, for the message.
    boxes[m].setEmpty();
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const Eigen::Vector3d p = mesh.positions[v].cast<double>();
      if (!IsAcceptedCoordinate(p)) {
        return Status::InvalidInput(source + ": mesh '" + scene.meshes[m].name +
                                    "' vertex " + std::to_string(v) +
                                    ": position " + Why(p));
      }
      boxes[m].extend(p);
    }
    for (size_t v = 0; v < mesh.normals.size(); ++v) {
      if (!mesh.normals[v].allFinite()) {
        return Status::InvalidInput(source + ": mesh '" + scene.meshes[m].name +
                                    "' vertex " + std::to_string(v) +
                                    ": normal is not finite");
      }
    }
  }
  const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    const int m = scene.nodes[n].mesh;
    const Eigen::Vector3d origin = world[n].translation();
    if (!IsAcceptedCoordinate(origin)) {
      return Status::InvalidInput(source + ": node '" + scene.nodes[n].name +
                                  "': position " + Why(origin));
    }
    if (m < 0 || m >= static_cast<int>(boxes.size()) || boxes[m].isEmpty()) {
      continue;
    }
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p =
          world[n] *
          boxes[m].corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
      if (!IsAcceptedCoordinate(p)) {
        return Status::InvalidInput(source + ": node '" + scene.nodes[n].name +
                                    "': mesh '" + scene.meshes[m].name +
                                    "' placed at " + Why(p));
      }
    }
  }
  return Status::Ok();
}

}  // namespace plantkit
