add_library(plantkit_test_common STATIC common/test_util.cc)
target_include_directories(plantkit_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plantkit_test_common PUBLIC plantkit::data_formats GTest::gtest)
target_compile_definitions(plantkit_test_common PUBLIC
  PLANTKIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PLANTKIT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PLANTKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The glTF validator (npm, installed into tools/ by scripts/install_deps.sh); tests that write GLB
# files call ValidateGltf() from common/test_util.h, which runs it through node.
find_program(PLANTKIT_NODE node)
if(PLANTKIT_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/tools/node_modules/gltf-validator/package.json)
  target_compile_definitions(plantkit_test_common PUBLIC
    PLANTKIT_NODE="${PLANTKIT_NODE}"
    PLANTKIT_GLTF_VALIDATOR="${PROJECT_SOURCE_DIR}/tools/validate.js")
else()
  message(WARNING "node or tools/node_modules/gltf-validator missing: GLB validation tests will fail")
endif()

# One test binary per module, built from every tests/<module>/*_test.cc.
foreach(_module data_formats fitting reconstruct modeling acquisition apps)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/*_test.cc)
  if(_tests)
    plantkit_add_test(NAME ${_module}_test SOURCES ${_tests}
      LIBS plantkit::data_formats plantkit::fitting plantkit::reconstruct
           plantkit::modeling plantkit::acquisition nlohmann_json::nlohmann_json GTest::gmock)
  endif()
endforeach()
if(TARGET apps_test)
  add_dependencies(apps_test plantkit)
  target_compile_definitions(apps_test PRIVATE PLANTKIT_EXECUTABLE="$<TARGET_FILE:plantkit>")
endif()

if(PLANTKIT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The installed package config works for a downstream project (find_package(plantkit)).
add_test(NAME find_package_consumer
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_find_package.sh ${PROJECT_BINARY_DIR})
set_tests_properties(find_package_consumer PROPERTIES
  PASS_REGULAR_EXPRESSION "[0-9]+ nodes, [0-9]+ axes, [0-9]+ triangles" TIMEOUT 600)
