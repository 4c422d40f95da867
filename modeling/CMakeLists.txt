# CGAL (GPL, heavy headers) stays inside src/flower/inflation.cc.
find_package(CGAL REQUIRED)
plantkit_add_library(NAME modeling
  DEPS plantkit::data_formats plantkit::geometry
  PRIVATE_DEPS nlohmann_json::nlohmann_json CGAL::CGAL)
