plantkit_add_library(NAME modeling
  DEPS plantkit::data_formats plantkit::fitting plantkit::reconstruct
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
