# libFuzzer targets, one per reader: tests/fuzz/<reader>_fuzz.cc defining LLVMFuzzerTestOneInput.
# Built with clang (make fuzz); run e.g. build-fuzz/tests/fuzz/mtg_reader_fuzz -max_total_time=60.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "PLANTKIT_BUILD_FUZZERS needs clang; fuzz targets skipped")
  return()
endif()
add_custom_target(fuzzers)
file(GLOB _fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(_f ${_fuzzers})
  get_filename_component(_name ${_f} NAME_WE)
  add_executable(${_name} ${_f})
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${_name} PRIVATE plantkit::data_formats plantkit::reconstruct
    plantkit::fitting plantkit::acquisition plantkit::modeling)
  add_dependencies(fuzzers ${_name})
endforeach()
