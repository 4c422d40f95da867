plantkit_add_library(NAME modeling
  DEPS plantkit::data_formats plantkit::geometry)
