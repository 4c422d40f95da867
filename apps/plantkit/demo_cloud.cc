#include "demo_cloud.h"

#include <iomanip>

#include "cli_util.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/point_cloud_io.h"
#include "plantkit/data_formats/qsm_cylinders.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/pipeline/plant_model.h"
#include "plantkit/reconstruct/cloud_skeleton.h"
#include "plantkit/reconstruct/skeleton_metrics.h"

namespace plantkit {
namespace cli {

Status DemoCloudStep(
    const std::function<std::string(const std::string&)>& staged,
    const std::function<std::string(const std::string&)>& out,
    std::ostream& log,
    std::vector<std::pair<std::string, std::string>>* written) {
  const std::string cloud_path = FindBundledData("adtree_tree1.xyz");
  if (cloud_path.empty()) {
    log << "  point cloud: adtree_tree1.xyz not found, step skipped\n";
    return Status::Ok();
  }
  PointCloud cloud;
  Status s = ReadPointCloud(cloud_path, PointCloudReadOptions(), &cloud);
  if (!s.ok()) return s;
  PlantGraph tree;
  CloudSkeletonSummary summary;
  s = SkeletonFromCloud(cloud, CloudSkeletonOptions(), &tree, &summary);
  if (!s.ok()) return Status(s.code(), cloud_path + ": " + s.message());
  const SkeletonMetrics m = ComputeSkeletonMetrics(tree);
  log << "  point cloud " << cloud_path << ": " << summary.input_points
      << " points -> " << tree.size() << " nodes, " << m.tips << " tips, "
      << std::fixed << std::setprecision(2) << m.total_length
      << " m of skeleton, DBH "
      << (m.has_dbh ? std::to_string(m.dbh * 100).substr(0, 4) + " cm"
                    : std::string("n/a"))
      << ", volume " << std::setprecision(3) << m.volume << " m3 in "
      << std::setprecision(2) << summary.seconds << " s\n"
      << std::defaultfloat;
  if (!(s = WritePlantGraphJson(staged("cloud_skeleton.json"), tree)).ok())
    return s;
  written->push_back({out("cloud_skeleton.json"),
                      "skeleton of the scanned tree (PlantGraph JSON)"});
  if (!(s = WriteTreeQsmCylinders(
            staged("cloud_cylinders.txt"),
            CylindersFromPlantGraph(tree, summary.origin)))
           .ok()) {
    return s;
  }
  written->push_back(
      {out("cloud_cylinders.txt"), "its cylinders (TreeQSM text)"});
  // The same pipeline as a digitized plant, radii as fitted (kept).
  const Species species = DefaultAppleSpecies();
  PlantModelOptions model_options;
  if (!(s = PlantModelOptionsFromSpecies(species, "default species",
                                         &model_options))
           .ok()) {
    return s;
  }
  model_options.segment = false;
  model_options.radii = RadiiMode::kKeep;
  PlantModel model;
  PlantModelSummary model_summary;
  if (!(s = BuildPlantModel(tree, species, model_options, &model,
                            &model_summary))
           .ok()) {
    return s;
  }
  Scene& scene = model.scene;
  scene.metadata["source"] =
      "adtree_tree1.xyz";  // a file name, not the user's directories
  if (!(s = WriteScene(staged("cloud_branches.glb"), scene,
                       SceneWriteOptions()))
           .ok())
    return s;
  written->push_back(
      {out("cloud_branches.glb"), "branch mesh of the scanned tree"});
  return Status::Ok();
}

}  // namespace cli
}  // namespace plantkit
