#ifndef PLANTKIT_DATA_FORMATS_QSM_CYLINDERS_H_
#define PLANTKIT_DATA_FORMATS_QSM_CYLINDERS_H_

/// \file
/// Cylinder tables of quantitative structure models (QSM), the forestry
/// exchange form of a tree skeleton with radii.
///
/// TreeQSM text (save_model_text.m of TreeQSM 2.4, `cylinder_<name>.txt`):
/// one cylinder per line, tab- or blank-separated numbers, an optional header
/// line of names ("radius (m)  length (m)  start_point  axis_direction  parent
/// extension  branch  branch_order  position_in_branch  mad  SurfCov  added
/// UnmodRadius (m)"):
///   radius [m], length [m], start x y z [m], axis x y z (unit),
///   parent, extension (1-based cylinder numbers, 0 = none), branch (1-based),
///   branch_order (0 = stem), position_in_branch (1-based),
///   then optionally mad [m], SurfCov, added, UnmodRadius [m] (ignored).
/// Older files without the header and with 14 columns read the same.
/// TreeQSM 2.3 text (15 columns, e.g. aRchi's Tree_1_TreeQSM.txt): radius,
/// length, start, axis, parent, extension, added, UnmodRadius [m], branch,
/// BranchOrder, PositionInBranch; recognised when the first row's 11th number
/// is 0 or 1 and its 12th is not an integer.
///
/// SimpleForest CSV (rTwig's QSM.csv): a header naming at least ID, parentID,
/// startX..Z, endX..Z, radius; optional branchOrder, branchID. IDs are 0-based
/// and any order.
///
/// Units: metres. Readers are linear in the file size; every error names
/// file:line.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

struct QsmCylinder {
  double radius = 0.0;                              ///< [m]
  double length = 0.0;                              ///< [m]
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit direction
  int parent = -1;     ///< 0-based index, -1 for none
  int extension = -1;  ///< 0-based index of the next cylinder on the branch
  int branch = 0;      ///< 0-based branch index (0 = stem)
  int order = 0;       ///< branch order, 0 = stem
  int position_in_branch = 0;  ///< 0-based
};

/// Cylinders of a skeleton: one per internode, radius sqrt((r1^2 + r1 r2 +
/// r2^2) / 3) so that the cylinder keeps the frustum's volume; `origin` [m] is
/// added to every start (writes georeferenced coordinates back).
std::vector<QsmCylinder> CylindersFromPlantGraph(
    const PlantGraph& graph,
    const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// A skeleton from cylinders: the root at the start of the first parentless
/// cylinder, one node at the end of every cylinder with the cylinder's radius
/// (the root takes its first cylinder's). InvalidInput when the parents do
/// not form one tree.
Status PlantGraphFromCylinders(const std::vector<QsmCylinder>& cylinders,
                               PlantGraph* graph);

/// Figures a QSM reports directly from its cylinders.
struct QsmFigures {
  double volume = 0.0;  ///< [m^3] sum of pi r^2 l
  double length = 0.0;  ///< [m] sum of l
  bool has_dbh = false;
  double dbh = 0.0;  ///< [m] 2 r of the stem cylinder crossing 1.3 m above the
                     ///< lowest start
};
QsmFigures ComputeQsmFigures(const std::vector<QsmCylinder>& cylinders);

/// TreeQSM text with the save_model_text header (tab-separated, 9
/// significant digits; mad, SurfCov and added written as 0, UnmodRadius as
/// the radius).
Status WriteTreeQsmCylinders(const std::string& path,
                             const std::vector<QsmCylinder>& cylinders);
/// Either format (detected from the first line). Errors name file:line.
Status ParseQsmCylinders(const std::string& text,
                         const std::string& source_name,
                         std::vector<QsmCylinder>* cylinders);
Status ReadQsmCylinders(const std::string& path,
                        std::vector<QsmCylinder>* cylinders);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_QSM_CYLINDERS_H_
