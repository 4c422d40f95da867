find_package(tinyxml2 REQUIRED)
plantkit_add_library(NAME reconstruct
  DEPS plantkit::data_formats
  PRIVATE_DEPS nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
