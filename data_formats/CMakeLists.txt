# stb (Debian's libstb-dev) reads PNG/JPEG and writes PNG textures, inside texture_image.cc only.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET GLOBAL stb)
# tinyxml2 parses SVG, inside svg_polylines.cc only.
find_package(tinyxml2 REQUIRED)
plantkit_add_library(NAME data_formats
  DEPS Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF PkgConfig::STB tinyxml2::tinyxml2)
