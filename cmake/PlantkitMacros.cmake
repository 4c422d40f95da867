include(PlantkitLayers)

# plantkit_add_library(NAME <module> DEPS <public deps> PRIVATE_DEPS <private deps>)
# Builds every src/**/*.cc of the module (subfolders included, so a new file needs no CMake edit)
# into plantkit_<module> with alias plantkit::<module>. DEPS are for what the public headers
# include; everything else goes to PRIVATE_DEPS. A plantkit::<m> entry must be allowed by
# PlantkitLayers.cmake.
function(plantkit_add_library)
  cmake_parse_arguments(ARG "" "NAME" "DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT DEFINED PLANTKIT_LAYER_${ARG_NAME})
    message(FATAL_ERROR "plantkit module '${ARG_NAME}' is not in cmake/PlantkitLayers.cmake")
  endif()
  foreach(_dep ${ARG_DEPS} ${ARG_PRIVATE_DEPS})
    if(_dep MATCHES "^plantkit::(.+)$")
      if(NOT CMAKE_MATCH_1 IN_LIST PLANTKIT_LAYER_${ARG_NAME})
        message(FATAL_ERROR "module ${ARG_NAME} may not link ${_dep}: ${ARG_NAME} may depend on "
          "'${PLANTKIT_LAYER_${ARG_NAME}}' only (cmake/PlantkitLayers.cmake, ARCHITECTURE.md)")
      endif()
    endif()
  endforeach()
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
  set(_target plantkit_${ARG_NAME})
  if(NOT _srcs)
    # A module with no sources yet is a header-only interface target.
    add_library(${_target} INTERFACE)
    add_library(plantkit::${ARG_NAME} ALIAS ${_target})
    target_include_directories(${_target} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${_target} INTERFACE ${ARG_DEPS})
    set_target_properties(${_target} PROPERTIES EXPORT_NAME ${ARG_NAME})
    install(TARGETS ${_target} EXPORT plantkitTargets)
    return()
  endif()
  add_library(${_target} ${_srcs})
  add_library(plantkit::${ARG_NAME} ALIAS ${_target})
  set_target_properties(${_target} PROPERTIES EXPORT_NAME ${ARG_NAME})
  target_include_directories(${_target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${_target} PUBLIC cxx_std_17)
  target_compile_options(${_target} PRIVATE -Wall -Wextra)
  target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${_target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  install(TARGETS ${_target} EXPORT plantkitTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# plantkit_add_test(NAME <name> SOURCES <files> LIBS <libs>)
# One GoogleTest executable; each TEST becomes its own CTest entry.
function(plantkit_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} plantkit_test_common GTest::gtest GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "PLANTKIT_TEST_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data")
endfunction()

# plantkit_add_benchmark(NAME <name> SOURCES <files> LIBS <libs>)
function(plantkit_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} benchmark::benchmark)
endfunction()
