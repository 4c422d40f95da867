# FLANN's kd-tree is header-only; its headers reference LZ4. Ceres (TinySolver) fits the cloud radii.
find_path(PLANTKIT_FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
plantkit_add_library(NAME reconstruct
  DEPS plantkit::data_formats
  PRIVATE_DEPS nlohmann_json::nlohmann_json Ceres::ceres PkgConfig::LZ4)
target_include_directories(plantkit_reconstruct SYSTEM PRIVATE ${PLANTKIT_FLANN_INCLUDE_DIR})
