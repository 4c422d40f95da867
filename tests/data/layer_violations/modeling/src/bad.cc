#include "plantkit/modeling/branch_mesh.h"
#include "plantkit/reconstruct/read_plant.h"
