#ifndef PLANTKIT_RECONSTRUCT_SKETCH_STROKES_H_
#define PLANTKIT_RECONSTRUCT_SKETCH_STROKES_H_

/// \file
/// 2D sketch strokes (the seed's section 3.1): a plant's outline drawn as one
/// stroke per axis, read from SVG (Inkscape or any SVG writer) or from a JSON
/// list of polylines. Strokes are returned in the sketch plane in metres,
/// x to the right and y up (SVG's y axis points down; it is flipped here).
/// The SVG geometry is read by data_formats/svg_polylines.h; this reader adds
/// the sketch meaning (branch type, scale rule) on top.
///
/// SVG: `path` (every command of SVG 1.1: M L H V C S Q T A Z, absolute and
/// relative; Béziers and arcs flattened so no point of the curve is farther
/// than `flatten_tolerance` user units from the polyline), `polyline` and
/// `line`, with nested `transform` attributes (matrix, translate, scale,
/// rotate, skewX, skewY). Each subpath of a `path` is its own stroke. Hidden
/// elements (`display:none`, `visibility:hidden`) and the contents of `defs`,
/// `clipPath`, `mask`, `marker`, `pattern`, `symbol` and `metadata` are
/// skipped; `use` references are not expanded.
///
/// Branch type of a stroke: its `class` (`trunk`, `main-branch`,
/// `lateral-branch`, `leaf-cluster-branch`, `shoot`; underscores accepted),
/// else its stroke colour through `colour_types`, else unset (the skeleton
/// builder derives it from the branch order). Stroke width (attribute or
/// style, scaled by the transform) is kept as a radius hint.
///
/// Scale (metres per SVG user unit): `SketchReadOptions::scale` when set, else
/// a `data-scale` attribute on the root `svg` element. A sketch's paper size
/// says nothing about the plant's size, so with neither the reader refuses the
/// file rather than guess.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// One drawn stroke, base first as drawn.
struct SketchStroke {
  std::string id;         ///< the element's id (with "#k" for subpath k > 0)
  int index = 0;          ///< 0-based order of the stroke in the document
  int line = 0;           ///< source line of the element (0 when unknown)
  bool has_type = false;  ///< false: derive from the branch order
  BranchType branch_type = BranchType::kTrunk;
  std::vector<Eigen::Vector2d> points;  ///< [m] sketch plane, y up
  double width = 0.0;                   ///< [m] drawn stroke width, 0 when none
  /// Human-readable name for messages: "stroke 3 (id 'path12', line 40)".
  std::string Describe() const;
};

struct SketchReadOptions {
  /// [m per user unit] scale of the drawing; 0 = from the file's data-scale.
  double scale = 0.0;
  /// [user units] maximum distance between a curve and its polyline.
  double flatten_tolerance = 0.1;
  /// Stroke colour ("#rrggbb", lower case) -> branch type.
  std::map<std::string, BranchType> colour_types;
  /// Upper bound on the points of all strokes together; a curve flattened
  /// past it is refused (bounds memory for hostile files).
  int max_points = 10000000;

  bool IsValid(std::string* error) const;
};

struct SketchReadSummary {
  int strokes = 0;
  int skipped_elements = 0;  ///< shapes that are not strokes (rect, circle...)
  double scale = 0.0;        ///< [m per user unit] the scale used
  std::string scale_source;  ///< "option" or "data-scale"
};

/// Normalizes an SVG/CSS colour ("#abc", "#AABBCC", "rgb(1,2,3)", a few CSS
/// names) to "#rrggbb"; false when it is not a colour (e.g. "none").
bool NormalizeSketchColour(const std::string& text, std::string* rrggbb);

Status ReadSvgSketch(const std::string& path,
                     const SketchReadOptions& options,
                     std::vector<SketchStroke>* strokes,
                     SketchReadSummary* summary = nullptr);
Status ParseSvgSketch(const std::string& text,
                      const std::string& source_name,
                      const SketchReadOptions& options,
                      std::vector<SketchStroke>* strokes,
                      SketchReadSummary* summary = nullptr);

/// JSON polylines: {"scale": 0.01, "strokes": [{"id": "t", "type": "trunk",
/// "points": [[0, 0], [0, 120]], "width": 4}, ...]}; points in the sketch
/// plane with y up, in units of `scale` metres (`SketchReadOptions::scale`
/// wins when set); "type" and "width" are optional.
Status ReadJsonSketch(const std::string& path,
                      const SketchReadOptions& options,
                      std::vector<SketchStroke>* strokes,
                      SketchReadSummary* summary = nullptr);
Status ParseJsonSketch(const std::string& text,
                       const std::string& source_name,
                       const SketchReadOptions& options,
                       std::vector<SketchStroke>* strokes,
                       SketchReadSummary* summary = nullptr);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_SKETCH_STROKES_H_
