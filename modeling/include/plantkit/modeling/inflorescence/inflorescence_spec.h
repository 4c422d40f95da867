#ifndef PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_SPEC_H_
#define PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_SPEC_H_

// The inflorescence spec file (JSON) that `plantkit inflorescence` reads.
// Lengths in metres, angles in degrees; unknown keys are errors.
//
//   {
//     "preset": "raceme",            // start from a preset (optional)
//     "name": "Lilium raceme",
//     "levels": [                    // merged into the preset's levels by
//     index
//       { "branching": "monopodial" | "sympodial",
//         "arrangement": "axis" | "umbel" | "head" | "spadix",
//         "laterals": 12, "per_node": 1, "terminal_flower": false,
//         "axis_length": 0.1, "branch_angle_deg": [bottom, top] | x,
//         "branch_length": [bottom, top] | x, "flower_size": [bottom, top] | x,
//         "divergence_deg": 137.5 | "fibonacci": n, "level_tops": false,
//         "start": 0.15, "head_radius", "head_height", "floret_radius",
//         "k": 2, "depth": 3, "side": "same" | "alternate", "planar": true,
//         "unit_length", "child_ratio", "lateral_angle_deg", "size_ratio",
//         "pedicel_length" } ],
//     "axis": [[x, y], ...],         // 2D stroke of the main axis (lifted to
//     3D) "stem_radius": 0.0015, "pedicel_radius": 0.0004, "softness": 0,
//     "phototropism": 0, "light": [0, 0, 1], "time": 0.5, "flowers":
//     ["bud.json", "open.json", {"formula": "* K5 C5 A5 G1"}]
//   }
// `flowers` lists flower models in ascending age; paths are relative to the
// spec file. Without it two built-in models (bud, open) are used.

#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/inflorescence/inflorescence_model.h"
#include "plantkit/modeling/inflorescence/inflorescence_pattern.h"

namespace plantkit {
namespace inflorescence {

/// A flower model by file (a flower description) or by formula.
struct FlowerSource {
  std::string path;     ///< resolved against the spec's folder
  std::string formula;  ///< when no path
};

struct InflorescenceSpec {
  InflorescencePattern pattern;
  std::vector<FlowerSource> flowers;
};

/// Parses a spec; errors "spec.json: field 'levels[0].laterals': must be ...".
/// `base_dir` resolves relative flower paths.
Status ParseInflorescenceSpec(const std::string& text,
                              const std::string& source,
                              const std::string& base_dir,
                              InflorescenceSpec* spec);
Status ReadInflorescenceSpec(const std::string& path, InflorescenceSpec* spec);

/// Builds the flower models of a spec (or the defaults when it names none).
Status LoadFlowerModels(const std::vector<FlowerSource>& sources,
                        std::vector<FlowerModel>* models);

}  // namespace inflorescence
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_SPEC_H_
