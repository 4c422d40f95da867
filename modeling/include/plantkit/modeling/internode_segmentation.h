#ifndef PLANTKIT_MODELING_INTERNODE_SEGMENTATION_H_
#define PLANTKIT_MODELING_INTERNODE_SEGMENTATION_H_

/// \file
/// Internode segmentation: a PlantGraph whose axes are coarse polylines (a
/// sketch, or a few digitized points per axis) becomes one whose axes are
/// chains of internodes.
///
/// The polyline of an axis runs from its bearing node (the trunk: from the
/// root) through its nodes to its tip; its length is the axis length L.
///
/// Mode kEqual: every polyline segment (between two consecutive original
/// nodes) is split into internodes of equal length: n = max(1,
/// round(segment length / internode_length)), or, with internode_count > 0,
/// internode_count internodes per axis shared among its segments in
/// proportion to their lengths (largest remainder, at least one each). All
/// original nodes are kept, so every axis keeps its length, its endpoints and
/// its branch insertion nodes exactly.
///
/// Mode kAllometric: internode length y(x) [m] by rank x from the axis top
/// (x = 1 for the internode at the tip), given by `law` (the pipeline passes
/// the species file's internode_length law) or, when `law` is empty, by
///   y(x) = p1 x^2 + p2 x + p3   [cm].
/// Walking from the tip down, internodes of length y(1), y(2), ... are laid
/// while y > 0; their number N is the one whose sum S_N is nearest to L (at
/// least 1, at most max_internodes_per_axis), and they are rescaled by L / S_N
/// so they exactly fill the axis: internode x has length y(x) L / S_N, and the
/// ratio of any two internodes is the ratio of the law. The new nodes are put
/// on the polyline at those arc lengths (original interior nodes are not
/// kept, so where the polyline bends the chord of an internode is a little
/// shorter than its arc; Summary reports both). Original nodes that bear
/// branches are kept (keep_branch_nodes, default): the new node nearest along
/// the curve is moved onto each of them (or one is added if that node is
/// already taken or is the axis end). With keep_branch_nodes = false each
/// branch is re-attached to the new node nearest along the curve to its old
/// bearing node.
///
/// variation_percent v > 0: each internode length l is multiplied by
/// (1 + v/100 u), u in [-1, 1] drawn from a std::mt19937_64 seeded with
/// `seed`, with the u of one axis (kEqual: of one segment) shifted to a zero
/// length-weighted mean and scaled into [-1, 1], so the internodes still fill
/// the axis exactly and each stays within v % of its law value (before the
/// branch-node adjustment above). Same seed, same output.
///
/// New nodes get the axis's branch type, a radius interpolated linearly along
/// the arc between the original nodes, no label and the feature
/// "segmented"="1". Kept original nodes keep everything. The tip node of an
/// axis is always the original tip.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

enum class SegmentationMode { kEqual, kAllometric };
/// "equal", "allometric".
const char* ToString(SegmentationMode mode);
bool FromString(const std::string& name, SegmentationMode* mode);

struct InternodeSegmentationOptions {
  SegmentationMode mode = SegmentationMode::kAllometric;
  /// [m] kEqual: target internode length. Default 3 cm.
  double internode_length = 0.03;
  /// kEqual: if > 0, the number of internodes per axis instead of
  /// internode_length. Default 0.
  int internode_count = 0;
  /// kAllometric: internode length [m] at rank x from the top. Any law the
  /// fitting module knows fits here (pipeline/law_function.h builds it from a
  /// species file). When empty, the quadratic p1..p3 below is used.
  std::function<double(int rank_from_top)> law;
  /// kAllometric without `law`: y = p1 x^2 + p2 x + p3 [cm], x = rank from the
  /// top. Defaults: the apple law of the seed (p1 = -0.06, p2 = 0.821,
  /// p3 = 3.707).
  double p1 = -0.06;
  double p2 = 0.821;
  double p3 = 3.707;
  /// kAllometric: cap on internodes per axis. Default 1000.
  int max_internodes_per_axis = 1000;
  /// [%] random variation of internode lengths, in [0, 100). Default 0.
  double variation_percent = 0.0;
  uint64_t seed = 1;
  /// kAllometric: keep the original nodes that bear branches. Default true.
  bool keep_branch_nodes = true;
  /// Output budget: most nodes the segmented plant may have, checked before
  /// any node is made (a small plant with internode_count = 10^6 is refused
  /// in a line instead of exhausting memory). Default 10^6; raise it for
  /// really large plants (CLI: --max-nodes).
  long max_nodes = 1000000;

  /// False with the bad field and value: internode_length > 0 (kEqual without
  /// a count), internode_count >= 0, finite p's, y(1) > 0 (kAllometric: law(1)
  /// or p1 + p2 + p3), max_internodes_per_axis >= 1, 0 <= variation_percent <
  /// 100, max_nodes >= 1.
  bool IsValid(std::string* error) const;
};

struct AxisSegmentation {
  int axis = -1;                ///< index in the input's Axes()
  int original_internodes = 0;  ///< internodes of the input axis
  int internodes = 0;           ///< internodes created
  double length = 0.0;          ///< [m] polyline (arc) length of the axis
  double chord_length = 0.0;    ///< [m] sum of the new internode lengths
  /// kAllometric: L / S_N, the factor applied to the law's lengths.
  double scale = 1.0;
  int kept_branch_nodes = 0;  ///< original bearing nodes kept (kAllometric)
};

struct InternodeSegmentationSummary {
  int original_nodes = 0;
  int nodes = 0;
  std::vector<AxisSegmentation> axes;  ///< one per axis, Axes() order
  std::string BriefReport() const;     ///< "5 axes: 20 -> 87 nodes ..."
};

/// Segments `input` into *output (must not alias input). InvalidInput for bad
/// options or an invalid/empty graph; summary may be null.
Status SegmentInternodes(const PlantGraph& input,
                         const InternodeSegmentationOptions& options,
                         PlantGraph* output,
                         InternodeSegmentationSummary* summary);

/// y(x) [m] of the options' law: `law` when set, else the quadratic (its cm
/// value / 100). For tests and tools.
double AllometricInternodeLength(const InternodeSegmentationOptions& options,
                                 int rank_from_top);

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_INTERNODE_SEGMENTATION_H_
