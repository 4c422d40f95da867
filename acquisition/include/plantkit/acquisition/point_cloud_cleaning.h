#ifndef PLANTKIT_ACQUISITION_POINT_CLOUD_CLEANING_H_
#define PLANTKIT_ACQUISITION_POINT_CLOUD_CLEANING_H_

// Cleaning a scanned plant before the point-cloud reconstruction: statistical
// outlier removal and voxel down-sampling (PCL inside, plain types outside).

#include "plantkit/data_formats/point_cloud.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

struct OutlierRemovalOptions {
  /// Neighbours used for each point's mean distance.
  int mean_k = 16;
  /// A point is an outlier when its mean neighbour distance exceeds the global
  /// mean by this many standard deviations.
  double stddev_multiplier = 2.0;

  bool IsValid(std::string* error) const;
};

struct VoxelDownsampleOptions {
  /// [m] edge of the cubic voxels; each occupied voxel becomes its centroid.
  double leaf_size_m = 0.01;

  bool IsValid(std::string* error) const;
};

struct CleaningSummary {
  int input_points = 0;
  int output_points = 0;
};

/// Removes sparse outliers (PCL StatisticalOutlierRemoval). Attributes of the
/// kept points are kept; point order is preserved.
Status RemoveStatisticalOutliers(const PointCloud& in,
                                 const OutlierRemovalOptions& options,
                                 PointCloud* out,
                                 CleaningSummary* summary);

/// Voxel-grid down-sampling (PCL VoxelGrid): positions only (centroids),
/// computed relative to the cloud's centre to keep float precision on
/// georeferenced coordinates.
Status VoxelDownsample(const PointCloud& in,
                       const VoxelDownsampleOptions& options,
                       PointCloud* out,
                       CleaningSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_POINT_CLOUD_CLEANING_H_
