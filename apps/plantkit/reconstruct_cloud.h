#ifndef PLANTKIT_APPS_PLANTKIT_RECONSTRUCT_CLOUD_H_
#define PLANTKIT_APPS_PLANTKIT_RECONSTRUCT_CLOUD_H_

// The point-cloud path of `plantkit reconstruct`: flags, input detection and
// the run (read cloud -> SkeletonFromCloud -> PlantGraph [+ cylinder table]).

#include <CLI/CLI.hpp>
#include <string>

#include "plantkit/reconstruct/cloud_skeleton.h"

namespace plantkit {
namespace cli {

struct CloudCliOptions {
  bool force_cloud = false;
  std::string units = "m";  ///< --units of reconstruct (shared with plants)
  std::string base;       // "x,y,z" [m] or empty
  std::string cylinders;  // TreeQSM cylinder table output, or empty
  CloudSkeletonOptions skeleton;
};

void AddCloudOptions(CLI::App& app, CloudCliOptions* options);

/// True for a point-cloud input: --cloud, a cloud extension (.xyz .pts .asc
/// .pcd .las .laz), or a .ply without an edge element.
bool IsCloudInput(const std::string& path, const CloudCliOptions& options);

/// Runs the cloud path; returns the exit code.
int ReconstructCloud(const std::string& command,
                     const std::string& input,
                     const std::string& output,
                     const CloudCliOptions& options,
                     bool ply_binary,
                     bool json);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_RECONSTRUCT_CLOUD_H_
