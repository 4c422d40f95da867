#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/geometry/bspline_curve.h"
