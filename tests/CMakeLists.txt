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

# One test binary per module, built from every tests/<module>/**/*_test.cc and linking only the
# module and what cmake/PlantkitLayers.cmake lets it use, so a test (or a module header) reaching
# above its layer fails to compile. Test-only third-party libraries a module may use go in
# PLANTKIT_TEST_EXTRA_<module>.
set(PLANTKIT_TEST_EXTRA_data_formats nlohmann_json::nlohmann_json PkgConfig::STB)
set(PLANTKIT_TEST_EXTRA_fitting Ceres::ceres nlohmann_json::nlohmann_json)
foreach(_module ${PLANTKIT_MODULES})
  file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/*_test.cc)
  if(_tests AND TARGET plantkit::${_module})
    set(_libs plantkit::${_module})
    foreach(_dep ${PLANTKIT_LAYER_${_module}})
      if(TARGET plantkit::${_dep})
        list(APPEND _libs plantkit::${_dep})
      endif()
    endforeach()
    plantkit_add_test(NAME ${_module}_test SOURCES ${_tests}
      LIBS ${_libs} ${PLANTKIT_TEST_EXTRA_${_module}} GTest::gmock)
  endif()
endforeach()

# Integration and end-to-end tests may use every module.
set(_all_modules "")
foreach(_module ${PLANTKIT_MODULES})
  if(TARGET plantkit::${_module})
    list(APPEND _all_modules plantkit::${_module})
  endif()
endforeach()
foreach(_suite integration apps)
  file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_suite}/*_test.cc)
  if(_tests)
    plantkit_add_test(NAME ${_suite}_test SOURCES ${_tests}
      LIBS ${_all_modules} nlohmann_json::nlohmann_json GTest::gmock)
  endif()
endforeach()
if(TARGET apps_test)
  add_dependencies(apps_test plantkit)
  target_compile_definitions(apps_test PRIVATE PLANTKIT_EXECUTABLE="$<TARGET_FILE:plantkit>")
endif()

# Every module's and every test folder's #include lines obey the layer table, and public headers
# include only the standard library, Eigen and plantkit headers.
add_test(NAME module_layers
  COMMAND ${CMAKE_COMMAND} -DPLANTKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -P ${PROJECT_SOURCE_DIR}/cmake/CheckModuleLayers.cmake)
# The same check on a small tree with one violation of each kind must fail, naming them.
add_test(NAME module_layers_detects_violations
  COMMAND ${CMAKE_COMMAND} -DPLANTKIT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/layer_violations
    -DPLANTKIT_LAYERS_FILE=${PROJECT_SOURCE_DIR}/cmake/PlantkitLayers.cmake
    -P ${PROJECT_SOURCE_DIR}/cmake/CheckModuleLayers.cmake)
set_tests_properties(module_layers_detects_violations PROPERTIES
  PASS_REGULAR_EXPRESSION "data_formats/include/plantkit/data_formats/bad.h:3: public header includes pcl/point_types.h.*tests/geometry/bad_test.cc:1: includes plantkit/modeling/.*modeling/src/bad.cc:2: includes plantkit/reconstruct/.*3 layer violation")

# Hostile inputs: needs the plantkit executable.
if(TARGET plantkit)
  add_subdirectory(hostile)
endif()

if(PLANTKIT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The installed package config works for a downstream project (find_package(plantkit)).
add_test(NAME find_package_consumer
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_find_package.sh ${PROJECT_BINARY_DIR}
          "${PLANTKIT_SANITIZER_FLAGS}")
set_tests_properties(find_package_consumer PROPERTIES
  PASS_REGULAR_EXPRESSION "[0-9]+ nodes, [0-9]+ axes, [0-9]+ triangles" TIMEOUT 600)
