plantkit_add_library(NAME reconstruct
  DEPS plantkit::data_formats plantkit::fitting
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
