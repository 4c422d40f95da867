# Geometry building blocks: B-spline curves and surfaces, frames, tube sweeps, rigid fits and the
# spatial search facades. Third-party search libraries stay in the .cc files.
plantkit_add_library(NAME geometry
  DEPS plantkit::data_formats Eigen3::Eigen)
