file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(_b ${_benches})
  get_filename_component(_name ${_b} NAME_WE)
  plantkit_add_benchmark(NAME ${_name} SOURCES ${_b}
    LIBS plantkit::data_formats plantkit::geometry plantkit::fitting plantkit::reconstruct
         plantkit::modeling
         plantkit::acquisition)
endforeach()
if(TARGET cloud_skeleton_bench)
  # Reads the fixtures from tests/data/clouds.
  target_compile_definitions(cloud_skeleton_bench PRIVATE PLANTKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
