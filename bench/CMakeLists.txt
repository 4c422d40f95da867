file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(_b ${_benches})
  get_filename_component(_name ${_b} NAME_WE)
  plantkit_add_benchmark(NAME ${_name} SOURCES ${_b}
    LIBS plantkit::data_formats plantkit::geometry plantkit::fitting plantkit::reconstruct
         plantkit::modeling
         plantkit::acquisition)
  # Fixtures (tests/data) and helper scripts (bench/*.py) are found from the
  # source tree, whatever the working directory.
  if(TARGET ${_name})
    target_compile_definitions(${_name} PRIVATE PLANTKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
