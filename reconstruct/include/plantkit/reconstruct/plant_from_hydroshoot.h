#ifndef PLANTKIT_RECONSTRUCT_PLANT_FROM_HYDROSHOOT_H_
#define PLANTKIT_RECONSTRUCT_PLANT_FROM_HYDROSHOOT_H_

/// \file
/// PlantGraph with measured leaves from a HydroShoot digitizing CSV (openalea
/// hydroshoot, example/potted_grapevine/grapevine_pot.csv; Albasha et al.
/// 2019). Layout, as HydroShoot's architecture.vine_mtg reads it:
///
///   Plant;TRONC;ELMNT;SAR;RAM;RANG;Xabs;Yabs;Zabs;DIAM
///   101;base;0;0;0;0;0;0;30.98;0        the base of the trunk (the root)
///   101;0;1;0;0;0;-1.87;-8.72;35.63;1.709   trunk / arm elements (SAR = 0)
///   101;0;2.a;1;0;0;...                 cane SAR (RAM = 0) on its element
///   101;0;2.a;1;1;0;...                 shoot RAM of the cane, RANG = rank
///   101;0;2.a;1;p;0;...                 petiole tip of a leaf
///   101;0;2.a;1;F1;0;... (F1 .. F5)     the leaf's five lobe tips
///
/// * separator ';' (',' also accepted), first line the header (column names
///   matched case-insensitively; other columns ignored); cm, Z up;
/// * every point is the upper end (top) of an internode; node rows of one
///   shoot follow each other base to tip (RANG 0, 1, ...); a shoot's first
///   node is borne by its cane's row (a branch), a cane's row by the last
///   element row of its ELMNT, element rows follow each other on the trunk;
/// * DIAM [cm] is the diameter at the top of the internode (0 = unknown);
/// * a `p` row starts a leaf borne by the node row before it; the following
///   F1..F5 rows are its lobe tips. Leaf (Organ): position = the petiole tip
///   (blade base), tip = F3 (the central lobe), midrib = p -> F3, length =
///   |F3 - p|, width = the largest distance between two lobe tips measured
///   perpendicular to the midrib, inclination = midrib angle to the
///   horizontal (positive upward), azimuth = atan2 of its horizontal part,
///   normal = the blade normal (midrib x (F5 - F1), upward side when
///   ambiguous), width_point = the lobe tip farthest from the midrib line;
///   features petiole_base (the node) and F1..F5, in metres;
/// * errors name the file and line: bad numbers, a leaf row before any node,
///   an F row without its p row, lobe tips missing (fewer than five),
///   a shoot rank out of sequence, a midrib of zero length.
///
/// A file with several plants (Plant column) is refused unless
/// PlantFromHydroShootOptions::plant selects one.

#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

struct PlantFromHydroShootOptions {
  /// Value of the Plant column to read; empty: the file must hold one plant.
  std::string plant;
};

/// Parses the CSV text; source_name prefixes messages ("pot.csv:12: ...").
Status ParseHydroShootCsv(const std::string& text,
                          const std::string& source_name,
                          const PlantFromHydroShootOptions& options,
                          PlantGraph* graph);
Status ReadHydroShootCsv(const std::string& path,
                         const PlantFromHydroShootOptions& options,
                         PlantGraph* graph);

/// True when the first line of `text` is a HydroShoot header (starts with
/// Plant;TRONC;ELMNT;SAR;RAM;RANG).
bool LooksLikeHydroShootCsv(const std::string& text);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_PLANT_FROM_HYDROSHOOT_H_
