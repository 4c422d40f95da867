#ifndef PLANTKIT_DATA_FORMATS_SVG_POLYLINES_H_
#define PLANTKIT_DATA_FORMATS_SVG_POLYLINES_H_

/// \file
/// The drawn lines of an SVG file (Inkscape or any SVG writer) as polylines:
/// the format-level reader under the sketch strokes (reconstruct) and the
/// flower organ strokes (modeling). It gives geometry and the attributes a
/// caller may read a meaning from (id, classes, stroke colour, width); what a
/// line means is the caller's business.
///
/// Elements read: `path` (every command of SVG 1.1: M L H V C S Q T A Z,
/// absolute and relative; Béziers and arcs flattened so no point of the curve
/// is farther than `flatten_tolerance` user units from the polyline),
/// `polyline`, `polygon` (closed onto its first point) and `line`, with
/// nested `transform` attributes (matrix, translate, scale, rotate, skewX,
/// skewY) applied. Each subpath of a `path` is its own polyline. Containers
/// `g`, `svg`, `a` and `switch` are walked. Hidden elements (`display:none`,
/// `visibility:hidden`, as attribute or style) and the contents of `defs`,
/// `clipPath`, `mask`, `marker`, `pattern`, `symbol`, `metadata`, `title`,
/// `desc`, `style`, `namedview` and `text` are skipped; `use` references are
/// not expanded. Other shapes (`rect`, `circle`, ...) are counted and listed
/// as skipped. Polylines with fewer than two distinct points (a dot) are
/// dropped and listed as skipped.
///
/// Coordinates: the document's user units after the transforms, with y
/// flipped (SVG's y points down; returned y points up). With
/// `SvgReadOptions::units == kMetres` points and widths are multiplied by the
/// scale (metres per user unit): `SvgReadOptions::scale` when set, else the
/// root element's `data-scale` attribute; with neither the file is refused,
/// since a drawing's paper size says nothing about the size of what it shows.
///
/// Bounds (hostile files): element nesting deeper than 256 is refused before
/// the XML parse, one curve is cut into at most 4096 segments, and all
/// polylines together hold at most `max_points` points. Every error names the
/// source and, where known, the line and the element ("f.svg:12: <path> id
/// 'p': path data at character 7: curveto needs 6 numbers").

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// One drawn polyline (one subpath of a path), in document order.
struct SvgPolyline {
  std::string element;  ///< "path", "polyline", "polygon" or "line"
  std::string id;       ///< the element's id attribute, empty when none
  int subpath = 0;      ///< 0-based subpath of a path (0 for other elements)
  int index = 0;        ///< 0-based order among the returned polylines
  int line = 0;         ///< source line of the element (0 when unknown)
  /// The element's own class list (split on blanks, as written).
  std::vector<std::string> classes;
  /// The class attributes of the enclosing elements, innermost first (one
  /// entry per enclosing element that has a class attribute, as written).
  std::vector<std::string> ancestor_classes;
  /// The stroke colour in effect (own or inherited, style over attribute) as
  /// "#rrggbb" lower case; empty when none or not a colour ("none").
  std::string stroke_colour;
  /// [user units, or m with kMetres] stroke width in effect, scaled by the
  /// transform (square root of its determinant); 0 when none.
  double width = 0.0;
  /// [user units, or m with kMetres] points, y up, as drawn (first first).
  std::vector<Eigen::Vector2d> points;
};

/// An element the reader passed over (not a stroke, or a dot).
struct SvgSkippedElement {
  std::string element;  ///< element name, e.g. "rect"
  std::string id;       ///< empty when none
  int line = 0;
  std::string reason;  ///< "not a line (rect)", "fewer than two points"
};

struct SvgReadOptions {
  enum class Units { kUserUnits, kMetres };
  /// kUserUnits: points as drawn (data-scale not read); kMetres: times the
  /// scale below.
  Units units = Units::kUserUnits;
  /// kMetres: [m per user unit] scale; 0 = the root's data-scale attribute.
  double scale = 0.0;
  /// kMetres with scale 0 and no data-scale: the error says
  /// "<source>: no scale: <missing_scale_hint>".
  std::string missing_scale_hint =
      "give a data-scale attribute (metres per SVG user unit) on the <svg> "
      "element (a drawing's paper size is not the drawn object's size)";
  /// [user units] maximum distance between a curve and its polyline.
  double flatten_tolerance = 0.1;
  /// Upper bound on the points of all polylines together; a curve flattened
  /// past it is refused (bounds memory for hostile files).
  int max_points = 10000000;
  /// false: a document without a single polyline is an error ("no strokes").
  bool allow_empty = false;

  bool IsValid(std::string* error) const;
};

/// What a file holds.
struct SvgDrawing {
  std::vector<SvgPolyline> polylines;
  std::vector<SvgSkippedElement> skipped;
  /// Shapes that are not lines (rect, circle, ...), as counted by the sketch
  /// reader's summary; dots are listed in `skipped` but not counted here.
  int skipped_shapes = 0;
  double scale = 1.0;  ///< [m per user unit] the scale applied (1: kUserUnits)
  std::string scale_source;  ///< "", "option" or "data-scale"
};

/// Normalizes an SVG/CSS colour ("#abc", "#AABBCC", "rgb(1,2,3)", a few CSS
/// names) to "#rrggbb"; false when it is not a colour (e.g. "none").
bool NormalizeSvgColour(const std::string& text, std::string* rrggbb);

/// Reads the polylines of an SVG document; `source_name` names it in errors.
/// *drawing is unchanged on error.
Status ParseSvgPolylines(const std::string& text,
                         const std::string& source_name,
                         const SvgReadOptions& options,
                         SvgDrawing* drawing);
Status ReadSvgPolylines(const std::string& path,
                        const SvgReadOptions& options,
                        SvgDrawing* drawing);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SVG_POLYLINES_H_
