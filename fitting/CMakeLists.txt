plantkit_add_library(NAME fitting
  DEPS plantkit::data_formats
  PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json)
