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
//
// Strokes from SVG. Every stroke field (`left`, `right`, `vein`,
// `strokes[i].points`, `filament`, `anther`, `outline`) takes either the
// point array above or a string "FILE.svg#ID": the element with that id in an
// SVG drawing (Inkscape or any writer; read by data_formats/svg_polylines.h:
// paths with Béziers and arcs flattened to 0.1 user units, polylines, lines,
// nested transforms). FILE is relative to the description file's directory
// (the directory of `source` for ParseFlowerDescription). The element must be
// one line (a path of one subpath, a polyline, polygon or line). Its points
// are in the drawing's user units times the root's `data-scale` attribute
// (metres per user unit; a drawing without one is refused: its paper size
// says nothing about the flower's size), y up, first point as drawn first,
// then placed by the field's convention (organ_shapes.h):
//  - left, right, vein: as drawn. The organ measures them from the vein's
//    base (or the midpoint of the edges' bases), so draw the three in one
//    drawing, base at the bottom, tip at the top.
//  - filament, anther: translated so the stroke starts at (0, 0) (from the
//    base; the anther from the filament's top), x outward, y up.
//  - outline (pistil): the closed outline, its closing point dropped,
//    translated so the bottom centre of its bounding box is at (0, 0).
//  - strokes[i].points (cross-sections, drawn left to right): the first
//    coordinate is the stroke's x span mapped to u in [-1, 1] ("across") or
//    v in [0, 1] ("along"); the second is the displacement [m] relative to the
//    stroke's first point (so it starts at displacement 0).
// Errors name the field and the reference:
// "lily.json: field 'petal.left': 'petal.svg#left': no element with id
// 'left'". `--describe` writes the resolved points as arrays.

#include <string>

#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/flower/flower_model.h"

namespace plantkit {
namespace flower {

/// Parses a description from memory; `source` names it in errors and its
/// directory is where "FILE.svg#ID" strokes are looked for:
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
