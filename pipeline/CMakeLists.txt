# The one path from plant + species + flags to a scene; filled by the pipeline work. Sources in
# src/ (any subfolder) and headers in include/plantkit/pipeline/ are picked up without CMake edits.
plantkit_add_library(NAME pipeline
  DEPS plantkit::modeling plantkit::fitting plantkit::reconstruct plantkit::data_formats)
