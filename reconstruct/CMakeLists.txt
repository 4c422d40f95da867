plantkit_add_library(NAME reconstruct
  DEPS plantkit::data_formats)
