#include "plantkit/data_formats/coordinate_bounds.h"

#include <cmath>
#include <sstream>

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
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    const TriangleMesh& mesh = scene.nodes[n].mesh;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const Eigen::Vector3d p = mesh.positions[v].cast<double>();
      if (!IsAcceptedCoordinate(p)) {
        return Status::InvalidInput(source + ": mesh '" + scene.nodes[n].name +
                                    "' vertex " + std::to_string(v) +
                                    ": position " + Why(p));
      }
    }
    for (size_t v = 0; v < mesh.normals.size(); ++v) {
      if (!mesh.normals[v].allFinite()) {
        return Status::InvalidInput(source + ": mesh '" + scene.nodes[n].name +
                                    "' vertex " + std::to_string(v) +
                                    ": normal is not finite");
      }
    }
  }
  return Status::Ok();
}

}  // namespace plantkit
