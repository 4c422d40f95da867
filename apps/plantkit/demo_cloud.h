#ifndef PLANTKIT_APPS_PLANTKIT_DEMO_CLOUD_H_
#define PLANTKIT_APPS_PLANTKIT_DEMO_CLOUD_H_

// The point-cloud step of `plantkit demo`: the bundled adtree_tree1 laser scan
// -> skeleton (PlantGraph JSON + TreeQSM cylinder table) -> branch mesh.

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace cli {

/// Writes cloud_skeleton.json, cloud_cylinders.txt and cloud_branches.glb into
/// out_dir, appends them to *written (path, what) and prints a summary to
/// `log`. The cloud is looked up in $PLANTKIT_DATA_DIR, the source tree's
/// examples/data, then the install prefix; when it is absent the step is
/// skipped with a note (Ok).
/// `staged` gives where to write an output now, `out` where it will be once
/// the demo commits its outputs (all or none).
Status DemoCloudStep(
    const std::function<std::string(const std::string&)>& staged,
    const std::function<std::string(const std::string&)>& out,
    std::ostream& log,
    std::vector<std::pair<std::string, std::string>>* written);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_DEMO_CLOUD_H_
