#ifndef PLANTKIT_MODELING_FLOWER_FLOWER_DESCRIPTION_H_
#define PLANTKIT_MODELING_FLOWER_FLOWER_DESCRIPTION_H_

// The flower description file (JSON), what `plantkit flower` reads and
// `plantkit flower --describe` writes. Lengths in metres, angles in degrees
// (keys ending _deg), colours linear RGBA in [0, 1]. Every key is optional;
// unknown keys are errors (a typo must not pass silently).
//
//   {
//     "name": "Lilium candidum",
//     "formula": "* P3+3 A3+3 G(3)",     // or "whorls" below, not both
//     "symmetry": "radial" | "bilateral",  // overrides the formula's
//     "ovary": "superior" | "half-inferior" | "inferior",
//     "regions": [0.2, 0.5, 0.72, 0.88],   // outer radius of pistil, stamen,
//                                          // petal, sepal regions (bracts
//                                          beyond)
//     "median_deg": 90, "bilateral_strength": 0.35,
//     "indefinite_organ_radius": {"stamen": 0.08, "pistil": 0.06},
//                                          // area-rule radius (diagram units) of
//                                          // the indefinite whorls, per organ
//     "whorls": [ { "organ": "sepal"|"petal"|"stamen"|"pistil"|"bract",
//                   "layout": "uniform"|"free"|"indefinite",
//                   "count": 5, "min_count": 0, "organ_radius": 0.04,
//                   "positions": [[band_fraction, angle_deg], ...],
//                   "phase_deg": 36, "connate": false, "adnate_to": 1,
//                   "tepal": false, "size": 1.0 } ],
//     "receptacle": { "profile": [[x, y], ...], "radius": 0.003,
//                     "height": 0.002, "color": [r, g, b, a] },
//     "sepal" | "petal" | "tepal" | "bract": {
//        "length", "width", "widest_at", "base_width", "tip_width",
//        "left": [[x, y], ...], "right": [...], "vein": [...],
//        "strokes": [ { "direction": "across"|"along", "points": [[a, b], ...],
//                       "at": 0.5, "local": false, "local_width": 0.25 } ],
//        "tilt_deg", "noise", "tube_fraction", "color" },
//     "stamen": { "length", "filament_radius", "filament": [[x, y], ...],
//                 "anther_length", "anther_width", "anther": [[x, y], ...],
//                 "tilt_deg", "adnation_height", "color", "anther_color" },
//     "pistil": { "ovary_length", "ovary_width", "style_length", "style_width",
//                 "stigma_width", "outline": [[x, y], ...], "tilt_deg", "color"
//                 },
//     "seed": 1
//   }
// Shapes not given keep the defaults of DefaultFlowerDescription().

#include <string>

#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/flower/flower_model.h"

namespace plantkit {
namespace flower {

/// Parses a description from memory; `source` names it in errors:
/// "lily.json: field 'petal.width': must be in [1e-5, 10] m" or
/// "lily.json:3:14: JSON syntax error ...". *description is unchanged on error.
Status ParseFlowerDescription(const std::string& text,
                              const std::string& source,
                              FlowerDescription* description);

/// Reads a description file (at most 16 MB).
Status ReadFlowerDescription(const std::string& path,
                             FlowerDescription* description);

/// A description from a floral formula with default shapes; errors name the
/// formula's column.
Status FlowerDescriptionFromFormula(const std::string& formula,
                                    FlowerDescription* description);

/// The full description as JSON (every key, whorls listed explicitly), which
/// ParseFlowerDescription reads back to the same flower.
std::string FlowerDescriptionToJson(const FlowerDescription& description);

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_FLOWER_DESCRIPTION_H_
