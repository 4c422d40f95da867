#include "plantkit/geometry/ray_query.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace plantkit {
namespace {

constexpr const char* kEngineNames[] = {"embree", "cgal_aabb"};

[[noreturn]] void Fail(const std::string& what) {
  throw std::invalid_argument("ERROR (RayQuery): " + what);
}

// ---- Embree -----------------------------------------------------------------

// The context Embree hands to the filter: the group to skip and the group of
// every triangle (a filter on the context, not the geometry, so one scene
// serves every ignore_group).
struct FilterContext {
  RTCIntersectContext base;  // first member: Embree sees only this part
  const int* groups = nullptr;
  int ignore_group = -1;
};

void SkipIgnoredGroup(const RTCFilterFunctionNArguments* args) {
  const FilterContext* context =
      reinterpret_cast<const FilterContext*>(args->context);
  for (unsigned int i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned int prim = RTCHitN_primID(args->hit, args->N, i);
    if (context->groups[prim] == context->ignore_group) args->valid[i] = 0;
  }
}

class EmbreeBvh {
 public:
  EmbreeBvh(const std::vector<Eigen::Vector3f>& vertices,
            const std::vector<std::uint32_t>& indices,
            int build_threads) {
    const std::string config =
        build_threads > 0 ? "threads=" + std::to_string(build_threads) : "";
    device_ = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!device_) Fail("Embree could not create a device");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    // Medium (SAH binning, no spatial splits): the canopy pass builds a
    // hierarchy per configuration, and on 2,000 apple leaves the high
    // quality build cost more than its faster rays saved (STAR rays/s equal,
    // bench/leaf_visibility_bench).
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    float* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
        3 * sizeof(float), vertices.size()));
    for (size_t i = 0; i < vertices.size(); ++i) {
      v[3 * i] = vertices[i].x();
      v[3 * i + 1] = vertices[i].y();
      v[3 * i + 2] = vertices[i].z();
    }
    unsigned* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
        3 * sizeof(unsigned), indices.size() / 3));
    for (size_t i = 0; i < indices.size(); ++i) t[i] = indices[i];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) {
      Release();
      Fail("Embree could not build the hierarchy");
    }
  }
  ~EmbreeBvh() { Release(); }
  EmbreeBvh(const EmbreeBvh&) = delete;
  EmbreeBvh& operator=(const EmbreeBvh&) = delete;

  bool Occluded(const Eigen::Vector3d& from,
                const Eigen::Vector3d& to,
                const int* groups,
                int ignore_group) const {
    FilterContext context;
    InitContext(groups, ignore_group, &context);
    RTCRay ray;
    SetRay(from, to - from, 1.0, &ray);
    rtcOccluded1(scene_, &context.base, &ray);
    return ray.tfar < 0.0f;  // Embree sets tfar to -inf on occlusion
  }

  bool FirstHit(const Eigen::Vector3d& origin,
                const Eigen::Vector3d& unit,
                double max_distance,
                const int* groups,
                int ignore_group,
                RayHit* hit) const {
    FilterContext context;
    InitContext(groups, ignore_group, &context);
    RTCRayHit rh;
    SetRay(origin, unit, max_distance, &rh.ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context.base, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    if (hit) {
      hit->distance = rh.ray.tfar;
      hit->triangle = static_cast<int>(rh.hit.primID);
      hit->group = groups[rh.hit.primID];
    }
    return true;
  }

 private:
  static void InitContext(const int* groups,
                          int ignore_group,
                          FilterContext* context) {
    rtcInitIntersectContext(&context->base);
    context->groups = groups;
    context->ignore_group = ignore_group;
    // No filter call at all when nothing is ignored.
    context->base.filter = ignore_group >= 0 ? SkipIgnoredGroup : nullptr;
  }

  static void SetRay(const Eigen::Vector3d& origin,
                     const Eigen::Vector3d& direction,
                     double tfar,
                     RTCRay* ray) {
    ray->org_x = static_cast<float>(origin.x());
    ray->org_y = static_cast<float>(origin.y());
    ray->org_z = static_cast<float>(origin.z());
    ray->dir_x = static_cast<float>(direction.x());
    ray->dir_y = static_cast<float>(direction.y());
    ray->dir_z = static_cast<float>(direction.z());
    ray->tnear = 0.0f;
    ray->tfar = static_cast<float>(tfar);
    ray->time = 0.0f;
    ray->mask = 0xFFFFFFFFu;
    ray->id = 0;
    ray->flags = 0;
  }

  void Release() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
  }

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// ---- CGAL AABB tree
// -----------------------------------------------------------

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Segment = Kernel::Segment_3;
using Ray = Kernel::Ray_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

// Traversal that stops at the first triangle of another group than the
// ignored one (CGAL's any_intersected_primitive has no filter).
class FilteredOcclusion {
 public:
  FilteredOcclusion(const Traits& traits,
                    TriangleIterator first,
                    const std::vector<int>& groups,
                    int ignore_group)
      : traits_(traits),
        first_(first),
        groups_(groups),
        ignore_group_(ignore_group) {}
  bool go_further() const { return !hit_; }
  void intersection(const Segment& query, const Primitive& primitive) {
    if (groups_[primitive.id() - first_] == ignore_group_) return;
    if (traits_.do_intersect_object()(query, primitive)) hit_ = true;
  }
  template <class Node>
  bool do_intersect(const Segment& query, const Node& node) const {
    return traits_.do_intersect_object()(query, node.bbox());
  }
  bool hit() const { return hit_; }

 private:
  const Traits& traits_;
  TriangleIterator first_;
  const std::vector<int>& groups_;
  int ignore_group_;
  bool hit_ = false;
};

class CgalBvh {
 public:
  CgalBvh(const std::vector<Eigen::Vector3f>& vertices,
          const std::vector<std::uint32_t>& indices) {
    triangles_.reserve(indices.size() / 3);
    const auto p = [&](std::uint32_t i) {
      const Eigen::Vector3f& v = vertices[i];
      return Point(v.x(), v.y(), v.z());
    };
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
      triangles_.emplace_back(p(indices[t]), p(indices[t + 1]),
                              p(indices[t + 2]));
    }
    tree_.insert(triangles_.cbegin(), triangles_.cend());
    tree_.build();
    tree_.accelerate_distance_queries();
  }

  bool Occluded(const Eigen::Vector3d& from,
                const Eigen::Vector3d& to,
                const std::vector<int>& groups,
                int ignore_group) const {
    if (triangles_.empty()) return false;
    const Segment s(Point(from.x(), from.y(), from.z()),
                    Point(to.x(), to.y(), to.z()));
    if (s.is_degenerate()) return false;
    if (ignore_group < 0) return tree_.do_intersect(s);
    FilteredOcclusion traversal(tree_.traits(), triangles_.cbegin(), groups,
                                ignore_group);
    tree_.traversal(s, traversal);
    return traversal.hit();
  }

  bool FirstHit(const Eigen::Vector3d& origin,
                const Eigen::Vector3d& unit,
                double max_distance,
                const std::vector<int>& groups,
                int ignore_group,
                RayHit* hit) const {
    if (triangles_.empty()) return false;
    const Point o(origin.x(), origin.y(), origin.z());
    const Ray ray(o, Kernel::Vector_3(unit.x(), unit.y(), unit.z()));
    const TriangleIterator first = triangles_.cbegin();
    const auto skip = [&](TriangleIterator id) {
      return ignore_group >= 0 && groups[id - first] == ignore_group;
    };
    const auto found = tree_.first_intersection(ray, skip);
    if (!found) return false;
    const Point* point = boost::get<Point>(&found->first);
    double distance = 0.0;
    if (point) {
      distance = std::sqrt(CGAL::squared_distance(o, *point));
    } else if (const Segment* seg = boost::get<Segment>(&found->first)) {
      // The ray runs in the triangle's plane: its entry point.
      distance = std::sqrt(std::min(CGAL::squared_distance(o, seg->source()),
                                    CGAL::squared_distance(o, seg->target())));
    }
    if (distance > max_distance) return false;
    if (hit) {
      hit->distance = distance;
      hit->triangle = static_cast<int>(found->second - first);
      hit->group = groups[hit->triangle];
    }
    return true;
  }

 private:
  std::vector<Triangle> triangles_;
  Tree tree_;
};

}  // namespace

const char* ToString(RayEngine engine) {
  return kEngineNames[static_cast<int>(engine)];
}

bool FromString(const std::string& name, RayEngine* engine) {
  for (int k = 0; k < 2; ++k) {
    if (name == kEngineNames[k]) {
      *engine = static_cast<RayEngine>(k);
      return true;
    }
  }
  return false;
}

struct RayQuery::Impl {
  RayEngine engine = RayEngine::kEmbree;
  std::vector<int> groups;
  std::optional<EmbreeBvh> embree;
  std::optional<CgalBvh> cgal;
};

RayQuery::RayQuery() : impl_(std::make_unique<Impl>()) {}

RayQuery::RayQuery(const std::vector<Eigen::Vector3f>& vertices,
                   const std::vector<std::uint32_t>& indices,
                   const std::vector<int>& groups,
                   const Options& options)
    : impl_(std::make_unique<Impl>()) {
  if (indices.size() % 3 != 0) {
    Fail(std::to_string(indices.size()) + " indices is not a multiple of 3");
  }
  const size_t num_triangles = indices.size() / 3;
  if (!groups.empty() && groups.size() != num_triangles) {
    Fail(std::to_string(groups.size()) + " groups for " +
         std::to_string(num_triangles) + " triangles");
  }
  if (num_triangles >= static_cast<size_t>(std::numeric_limits<int>::max())) {
    Fail("too many triangles");
  }
  for (size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= vertices.size()) {
      Fail("index " + std::to_string(i) + " = " + std::to_string(indices[i]) +
           " out of range (" + std::to_string(vertices.size()) + " vertices)");
    }
  }
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      Fail("vertex " + std::to_string(i) + " is not finite");
    }
  }
  if (options.build_threads < 0) {
    Fail("build_threads must be >= 0, got " +
         std::to_string(options.build_threads));
  }
  impl_->engine = options.engine;
  impl_->groups = groups.empty() ? std::vector<int>(num_triangles, 0) : groups;
  if (num_triangles == 0) return;
  if (options.engine == RayEngine::kEmbree) {
    impl_->embree.emplace(vertices, indices, options.build_threads);
  } else {
    impl_->cgal.emplace(vertices, indices);
  }
}

RayQuery::~RayQuery() = default;
RayQuery::RayQuery(RayQuery&&) noexcept = default;
RayQuery& RayQuery::operator=(RayQuery&&) noexcept = default;

int RayQuery::num_triangles() const {
  return static_cast<int>(impl_->groups.size());
}

RayEngine RayQuery::engine() const { return impl_->engine; }

bool RayQuery::SegmentOccluded(const Eigen::Vector3d& from,
                               const Eigen::Vector3d& to,
                               int ignore_group) const {
  if (impl_->embree) {
    return impl_->embree->Occluded(from, to, impl_->groups.data(),
                                   ignore_group);
  }
  if (impl_->cgal) {
    return impl_->cgal->Occluded(from, to, impl_->groups, ignore_group);
  }
  return false;
}

void RayQuery::SegmentsOccluded(const std::vector<Eigen::Vector3d>& from,
                                const std::vector<Eigen::Vector3d>& to,
                                const std::vector<int>& ignore_groups,
                                std::vector<std::uint8_t>* occluded) const {
  if (from.size() != to.size() ||
      (!ignore_groups.empty() && ignore_groups.size() != from.size())) {
    Fail("SegmentsOccluded: from, to and ignore_groups differ in size");
  }
  occluded->resize(from.size());
  for (size_t i = 0; i < from.size(); ++i) {
    (*occluded)[i] = SegmentOccluded(
        from[i], to[i], ignore_groups.empty() ? -1 : ignore_groups[i]);
  }
}

bool RayQuery::FirstHit(const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& direction,
                        double max_distance,
                        RayHit* hit,
                        int ignore_group) const {
  const double norm = direction.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;
  const Eigen::Vector3d unit = direction / norm;
  if (impl_->embree) {
    return impl_->embree->FirstHit(origin, unit, max_distance,
                                   impl_->groups.data(), ignore_group, hit);
  }
  if (impl_->cgal) {
    return impl_->cgal->FirstHit(origin, unit, max_distance, impl_->groups,
                                 ignore_group, hit);
  }
  return false;
}

}  // namespace plantkit
