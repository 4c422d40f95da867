#ifndef PLANTKIT_DATA_FORMATS_COORDINATE_BOUNDS_H_
#define PLANTKIT_DATA_FORMATS_COORDINATE_BOUNDS_H_

#include <Eigen/Core>
#include <string>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// [m] The largest |coordinate| any plant or mesh reader accepts: 10^8 m,
/// ten times beyond every georeferenced frame on Earth (UTM northings stay
/// below 10^7 m, geocentric coordinates below 6.4 x 10^6 m). A larger value is
/// a unit or file error, and sums of such values overflow to inf (a plant
/// "1e300 m long"); NaN and inf are refused everywhere.
constexpr double kMaxAbsCoordinate = 1e8;

/// True when every component is finite and |component| <= kMaxAbsCoordinate.
bool IsAcceptedCoordinate(const Eigen::Vector3d& p);

/// InvalidInput naming `source` and the first node whose position is not
/// accepted ("tree.txt: node 12: position (1e+300, 0, 0) m is not finite or
/// beyond |x| <= 1e8 m").
Status CheckPlantCoordinates(const PlantGraph& graph,
                             const std::string& source);

/// Same for every vertex position (and normal: finite) of a scene.
Status CheckSceneCoordinates(const Scene& scene, const std::string& source);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_COORDINATE_BOUNDS_H_
