file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plantkit/*.cc)
add_executable(plantkit ${_srcs})
target_include_directories(plantkit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/plantkit)
target_link_libraries(plantkit PRIVATE plantkit::data_formats plantkit::geometry plantkit::fitting
  plantkit::pipeline
  plantkit::reconstruct plantkit::modeling plantkit::acquisition CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_definitions(plantkit PRIVATE
  PLANTKIT_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data"
  PLANTKIT_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/plantkit")
install(TARGETS plantkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/plantkit)
