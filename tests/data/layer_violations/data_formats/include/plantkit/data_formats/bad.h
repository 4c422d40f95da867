#include <vector>
#include <Eigen/Core>
#include <pcl/point_types.h>
#include "plantkit/data_formats/status.h"
