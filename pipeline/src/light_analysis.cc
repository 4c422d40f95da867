#include "plantkit/pipeline/light_analysis.h"

#include <cmath>
#include <limits>
#include <utility>

namespace plantkit {
namespace {

int IntExtra(const SceneNode& node, const char* key) {
  const auto found = node.number_metadata.find(key);
  if (found == node.number_metadata.end() || !std::isfinite(found->second)) {
    return -1;
  }
  return static_cast<int>(std::lround(found->second));
}

// The inclination of the axis bearing leaf node `k` [deg]: the leaf's own
// "branch_inclination_deg", else its axis node's "inclination_deg" (where
// BuildCanopy stores it once per axis); NaN when neither says.
double BearingAxisInclinationDeg(const Scene& scene, int k) {
  const SceneNode& node = scene.nodes[k];
  auto found = node.number_metadata.find("branch_inclination_deg");
  if (found != node.number_metadata.end()) return found->second;
  if (node.parent >= 0) {
    const SceneNode& axis = scene.nodes[node.parent];
    found = axis.number_metadata.find("inclination_deg");
    if (axis.organ == OrganType::kBranch && found != axis.number_metadata.end())
      return found->second;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void AppendTransformed(const TriangleMesh& mesh,
                       const Eigen::Affine3d& to_leaf,
                       TriangleMesh* out) {
  const std::uint32_t base = static_cast<std::uint32_t>(out->positions.size());
  for (const Eigen::Vector3f& p : mesh.positions) {
    out->positions.push_back((to_leaf * p.cast<double>()).cast<float>());
  }
  for (std::uint32_t i : mesh.indices) out->indices.push_back(base + i);
}

}  // namespace

Eigen::Vector3d LeafAreaCentroid(const TriangleMesh& mesh) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b =
        mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c =
        mesh.positions[mesh.indices[t + 2]].cast<double>();
    const double w = 0.5 * (b - a).cross(c - a).norm();
    sum += w * (a + b + c) / 3.0;
    area += w;
  }
  if (area > 0.0) return sum / area;
  if (mesh.positions.empty()) return Eigen::Vector3d::Zero();
  return mesh.positions.front().cast<double>();
}

Status LeavesFromScene(const Scene& scene,
                       const std::string& source,
                       std::vector<SceneLeaf>* leaves,
                       std::vector<Eigen::Vector3d>* branch_points) {
  const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
  const int n = static_cast<int>(scene.nodes.size());
  // The leaf each node's geometry belongs to: a leaf node itself, or an
  // untagged node below one (parents come first, so one pass).
  std::vector<int> owner(n, -1);
  std::vector<int> leaf_of_node(n, -1);
  std::vector<SceneLeaf> found;
  std::vector<Eigen::Affine3d> leaf_inverse;  // world -> leaf frame
  bool any_inclination = false;
  for (int k = 0; k < n; ++k) {
    const SceneNode& node = scene.nodes[k];
    if (node.organ == OrganType::kLeaf) {
      owner[k] = k;
      SceneLeaf leaf;
      leaf.node = k;
      leaf.name = node.name;
      leaf.axis = IntExtra(node, "axis");
      leaf.rank = IntExtra(node, "rank");
      Eigen::Matrix3d rotation, scaling;
      world[k].computeRotationScaling(&rotation, &scaling);
      leaf.insertion = world[k].translation();
      leaf.orientation = Eigen::Quaterniond(rotation).normalized();
      const double inclination = BearingAxisInclinationDeg(scene, k);
      if (std::isfinite(inclination)) {
        any_inclination = true;
        leaf.optimize = inclination <= 45.0;
      }
      leaf_of_node[k] = static_cast<int>(found.size());
      Eigen::Affine3d frame = Eigen::Affine3d::Identity();
      frame.linear() = rotation;
      frame.translation() = leaf.insertion;
      leaf_inverse.push_back(frame.inverse());
      found.push_back(std::move(leaf));
    } else if (node.organ == OrganType::kNone && node.parent >= 0) {
      owner[k] = owner[node.parent];
    }
    if (node.mesh < 0) continue;
    const TriangleMesh& mesh = scene.MeshOf(k);
    if (owner[k] >= 0) {
      const int leaf = leaf_of_node[owner[k]];
      AppendTransformed(mesh, leaf_inverse[leaf] * world[k],
                        &found[leaf].shape);
    } else if (node.organ == OrganType::kBranch && branch_points) {
      for (const Eigen::Vector3f& p : mesh.positions) {
        branch_points->push_back(world[k] * p.cast<double>());
      }
    }
  }
  leaves->clear();
  for (SceneLeaf& leaf : found) {
    if (!any_inclination) leaf.optimize = true;
    if (leaf.shape.indices.empty()) continue;
    leaf.centre_local = LeafAreaCentroid(leaf.shape);
    leaves->push_back(std::move(leaf));
  }
  if (leaves->empty()) {
    return Status::InvalidInput(
        source +
        ": no leaf with triangles (no node tagged organ = leaf in its "
        "extras)");
  }
  return Status::Ok();
}

bool LightAnalysisOptions::IsValid(std::string* error) const {
  std::string why;
  if (!visibility.IsValid(&why)) {
    if (error) *error = "visibility." + why;
    return false;
  }
  if (!figures.IsValid(&why)) {
    if (error) *error = "figures." + why;
    return false;
  }
  return true;
}

Status AnalyzeLight(std::vector<SceneLeaf> leaves,
                    const std::vector<Eigen::Vector3d>& skeleton_points,
                    const LightAnalysisOptions& options,
                    LightAnalysis* analysis) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  std::vector<VisibilityLeaf> vis(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    vis[i].shape = &leaves[i].shape;
    vis[i].insertion = leaves[i].insertion;
    vis[i].orientation = leaves[i].orientation;
    vis[i].centre_local = leaves[i].centre_local;
    vis[i].optimize = options.optimize && leaves[i].optimize;
  }
  LightAnalysis out;
  Status status = ComputeLightFigures(vis, options.figures, &out.before);
  if (!status.ok()) return status;
  LeafVisibilityOptions visibility = options.visibility;
  if (!options.optimize) visibility.max_passes = 0;
  status = OptimizeLeafVisibility(skeleton_points, visibility, &vis,
                                  &out.visibility);
  if (!status.ok()) return status;
  if (options.optimize && out.visibility.leaves_moved > 0) {
    status = ComputeLightFigures(vis, options.figures, &out.after);
    if (!status.ok()) return status;
  } else {
    out.after = out.before;
  }
  for (size_t i = 0; i < leaves.size(); ++i) {
    leaves[i].orientation = vis[i].orientation;
  }
  out.leaves = std::move(leaves);
  *analysis = std::move(out);
  return Status::Ok();
}

void ApplyLeafOrientations(const std::vector<SceneLeaf>& leaves, Scene* scene) {
  const std::vector<Eigen::Affine3d> world = scene->WorldTransforms();
  for (const SceneLeaf& leaf : leaves) {
    SceneNode& node = scene->nodes[leaf.node];
    Eigen::Quaterniond parent = Eigen::Quaterniond::Identity();
    if (node.parent >= 0) {
      Eigen::Matrix3d rotation, scaling;
      world[node.parent].computeRotationScaling(&rotation, &scaling);
      parent = Eigen::Quaterniond(rotation);
    }
    node.transform.rotation =
        (parent.conjugate() * leaf.orientation).normalized();
  }
}

}  // namespace plantkit
