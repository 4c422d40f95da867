#ifndef PLANTKIT_PIPELINE_LAW_FUNCTION_H_
#define PLANTKIT_PIPELINE_LAW_FUNCTION_H_

/// \file
/// A species law as a function of x, evaluated by the fitting module's model
/// of the same name, so the law `plantkit fit` writes is the law segmentation
/// and the canopy use, with no second copy of its formula.

#include <functional>
#include <string>

#include "plantkit/data_formats/species.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// y(x) of `law` in SI (law.y_unit). InvalidInput naming `where` (e.g.
/// "apple.json: /laws/internode_length") when the model is unknown or its
/// parameter count differs from the law's.
Status LawFunction(const Law& law,
                   const std::string& where,
                   std::function<double(double x)>* f);

/// The internode-length law of segmentation: y [m] by rank from the axis top.
/// Also InvalidInput when y is not a length (y_unit != "m") or x is not a
/// rank.
Status InternodeLengthFunction(const Law& law,
                               const std::string& where,
                               std::function<double(int rank)>* f);

}  // namespace plantkit

#endif  // PLANTKIT_PIPELINE_LAW_FUNCTION_H_
