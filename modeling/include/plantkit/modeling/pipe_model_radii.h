#ifndef PLANTKIT_MODELING_PIPE_MODEL_RADII_H_
#define PLANTKIT_MODELING_PIPE_MODEL_RADII_H_

#include <map>
#include <string>

#include "plantkit/data_formats/branch_type.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Options of the pipe model (Shinozaki et al. 1964, as used in section 4 of
/// "Methods and tools for modeling 3D plants with detailed features"): every
/// axis tip gets the tip radius of its branch type and, going down to the
/// root, the radius r of a node satisfies r^2 = sum of r_i^2 over its
/// children i.
struct PipeModelOptions {
  /// [m] tip radius per branch type; types absent here use
  /// `default_tip_radius`. FromSpecies() fills it from the species file.
  std::map<BranchType, double> tip_radius;
  /// [m] tip radius of branch types not in `tip_radius`. Must be > 0.
  double default_tip_radius = 0.002;
  /// Keep the radius of nodes that already have one (> 0, e.g. measured with
  /// calipers or estimated from a scan) and propagate from it; the pipe
  /// identity then holds at every branching whose node had no radius.
  bool keep_measured_radii = true;
  /// [m per m] optional slight taper along an axis between branchings: a node
  /// with a single child gets r = r_child + taper * internode length, so the
  /// radius grows toward the base even where nothing branches. 0 (the seed's
  /// model) keeps the radius constant along an unbranched stretch. Must be
  /// >= 0. Branching nodes always use the exact identity (the taper of the
  /// internodes above them is already in their children's radii).
  double taper = 0.0;

  /// Tip radii from the species' branch types (BranchTypeProperties::
  /// tip_radius); the other fields keep their defaults.
  static PipeModelOptions FromSpecies(const Species& species);

  /// Radius for the tip of an axis of `type`.
  double TipRadius(BranchType type) const;

  /// False (with the field and value in *error) when a field is out of range.
  bool IsValid(std::string* error) const;
};

/// What AssignPipeModelRadii did.
struct PipeModelSummary {
  int num_nodes = 0;
  int num_tips = 0;           ///< axis tips (nodes without children)
  int num_measured_kept = 0;  ///< nodes whose input radius was kept
  int num_assigned = 0;       ///< nodes whose radius was computed
  double root_radius = 0.0;   ///< [m] radius at the root after the pass
  std::string BriefReport() const;
};

/// Assigns pipe-model radii to every node of `input` into *output: tips from
/// their branch type, then r = sqrt(sum of children's r^2) at every node with
/// two or more children, and r = r_child (+ taper * internode length) along
/// unbranched stretches. Nodes are processed from the last to the first (they
/// are topologically ordered), so it is one linear pass. *output may be
/// &input (in place, the common use); otherwise it becomes a copy of input
/// with the radii. summary may be null. InvalidInput (`ERROR
/// (AssignPipeModelRadii): ...`, naming the bad field) on invalid options, a
/// null output or an invalid graph, and then *output is left as it was.
Status AssignPipeModelRadii(const PlantGraph& input,
                            const PipeModelOptions& options,
                            PlantGraph* output,
                            PipeModelSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_PIPE_MODEL_RADII_H_
