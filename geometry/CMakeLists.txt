# Geometry building blocks: B-spline curves and surfaces, frames, tube sweeps, rigid fits and the
# spatial search facades. Third-party search libraries stay in the .cc files.
# FLANN's kd-tree is header-only here; its headers reference LZ4 (serialization).
find_path(PLANTKIT_FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
plantkit_add_library(NAME geometry
  DEPS plantkit::data_formats Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::LZ4)
target_include_directories(plantkit_geometry SYSTEM PRIVATE ${PLANTKIT_FLANN_INCLUDE_DIR})
# Ray queries: Embree and CGAL's AABB tree, both private to ray_query.cc.
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
target_link_libraries(plantkit_geometry PRIVATE embree CGAL::CGAL)
