plantkit_add_library(NAME acquisition
  DEPS plantkit::data_formats
  PRIVATE_DEPS PkgConfig::LIBUSB ${PCL_LIBRARIES} Threads::Threads nlohmann_json::nlohmann_json)
get_target_property(_type plantkit_acquisition TYPE)
if(NOT _type STREQUAL "INTERFACE_LIBRARY")
  target_include_directories(plantkit_acquisition SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(plantkit_acquisition PRIVATE ${PCL_DEFINITIONS})
endif()
