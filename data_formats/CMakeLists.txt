plantkit_add_library(NAME data_formats
  DEPS Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
