#include "plantkit/acquisition/point_cloud_cleaning.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <sstream>

namespace plantkit {
namespace {

Eigen::Vector3d Centre(const PointCloud& c) {
  Eigen::Vector3d lo, hi;
  c.Bounds(&lo, &hi);
  return 0.5 * (lo + hi);
}

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const PointCloud& c,
                                          const Eigen::Vector3d& centre) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr p(new pcl::PointCloud<pcl::PointXYZ>);
  p->reserve(c.positions.size());
  for (const Eigen::Vector3d& q : c.positions) {
    const Eigen::Vector3d d = q - centre;
    p->push_back(pcl::PointXYZ(static_cast<float>(d.x()),
                               static_cast<float>(d.y()),
                               static_cast<float>(d.z())));
  }
  p->width = static_cast<uint32_t>(p->size());
  p->height = 1;
  return p;
}

}  // namespace

bool OutlierRemovalOptions::IsValid(std::string* error) const {
  if (mean_k < 1) {
    *error = "mean_k: " + std::to_string(mean_k) + " must be >= 1";
    return false;
  }
  if (!(stddev_multiplier > 0) || !std::isfinite(stddev_multiplier)) {
    std::ostringstream s;
    s << "stddev_multiplier: " << stddev_multiplier << " must be > 0";
    *error = s.str();
    return false;
  }
  return true;
}

bool VoxelDownsampleOptions::IsValid(std::string* error) const {
  if (!(leaf_size_m > 0) || !std::isfinite(leaf_size_m)) {
    std::ostringstream s;
    s << "leaf_size_m: " << leaf_size_m << " must be > 0";
    *error = s.str();
    return false;
  }
  return true;
}

Status RemoveStatisticalOutliers(const PointCloud& in,
                                 const OutlierRemovalOptions& options,
                                 PointCloud* out,
                                 CleaningSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  if (!in.IsValid(&error)) return Status::InvalidInput("cloud: " + error);
  if (in.size() <= options.mean_k) {
    *out = in;
  } else {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(ToPcl(in, Centre(in)));
    sor.setMeanK(options.mean_k);
    sor.setStddevMulThresh(options.stddev_multiplier);
    pcl::Indices kept;
    sor.filter(kept);
    std::vector<int> indices(kept.begin(), kept.end());
    *out = in.Select(indices);
  }
  if (summary) {
    summary->input_points = in.size();
    summary->output_points = out->size();
  }
  return Status::Ok();
}

Status VoxelDownsample(const PointCloud& in,
                       const VoxelDownsampleOptions& options,
                       PointCloud* out,
                       CleaningSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  if (!in.IsValid(&error)) return Status::InvalidInput("cloud: " + error);
  Eigen::Vector3d lo, hi;
  in.Bounds(&lo, &hi);
  // VoxelGrid indexes voxels with 32-bit integers per axis product.
  const Eigen::Vector3d extent = (hi - lo) / options.leaf_size_m;
  if (extent.x() * extent.y() * extent.z() > 2.0e9) {
    return Status::InvalidInput(
        "leaf_size_m: too small for the cloud extent (integer overflow in the "
        "voxel grid)");
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(ToPcl(in, centre));
  const float leaf = static_cast<float>(options.leaf_size_m);
  grid.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> result;
  grid.filter(result);
  *out = PointCloud();
  out->positions.reserve(result.size());
  for (const auto& p : result)
    out->positions.push_back(Eigen::Vector3d(p.x, p.y, p.z) + centre);
  if (summary) {
    summary->input_points = in.size();
    summary->output_points = out->size();
  }
  return Status::Ok();
}

}  // namespace plantkit
