cmake_minimum_required(VERSION 3.16...3.25)
# C is required by PCL's CMake configuration (its VTK/MPI checks).
project(plantkit VERSION 0.1.0 LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(PLANTKIT_TOPLEVEL_PROJECT ON)
else()
  set(PLANTKIT_TOPLEVEL_PROJECT OFF)
endif()

option(PLANTKIT_BUILD_TESTS "Build the GoogleTest suites" ${PLANTKIT_TOPLEVEL_PROJECT})
option(PLANTKIT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PLANTKIT_TOPLEVEL_PROJECT})
option(PLANTKIT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(PLANTKIT_ENABLE_ASAN "Build with AddressSanitizer" OFF)
option(PLANTKIT_ENABLE_UBSAN "Build with UndefinedBehaviorSanitizer" OFF)
# Shared libraries keep each module's private dependencies (Ceres, PCL, libusb, tinygltf) out of
# what a consumer must find: the installed config then needs only what public headers include.
option(BUILD_SHARED_LIBS "Build the plantkit modules as shared libraries" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(PLANTKIT_BUILD_FUZZERS)
  # Instrument the libraries too, so libFuzzer sees coverage inside the readers it drives.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# The sanitizers a downstream build must link too (tests/find_package_consumer
# builds one against the installed, instrumented libraries).
set(PLANTKIT_SANITIZER_FLAGS "")
if(PLANTKIT_ENABLE_ASAN)
  add_compile_options(-fsanitize=address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
  string(APPEND PLANTKIT_SANITIZER_FLAGS " -fsanitize=address")
endif()
if(PLANTKIT_ENABLE_UBSAN)
  add_compile_options(-fsanitize=undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=undefined)
  string(APPEND PLANTKIT_SANITIZER_FLAGS " -fsanitize=undefined")
endif()
string(STRIP "${PLANTKIT_SANITIZER_FLAGS}" PLANTKIT_SANITIZER_FLAGS)

# A compiler cache, when the machine has one, makes rebuilds across work trees cheap.
find_program(PLANTKIT_CCACHE ccache)
if(PLANTKIT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${PLANTKIT_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PLANTKIT_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(PlantkitMacros)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search filters)
find_package(Threads REQUIRED)

# Installed programs find the installed modules next to them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Modules in layer order (cmake/PlantkitLayers.cmake); a module folder with a CMakeLists.txt is
# picked up by being there.
foreach(_module ${PLANTKIT_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
add_subdirectory(apps)

if(PLANTKIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PLANTKIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Installed package config so another project can find_package(plantkit).
include(CMakePackageConfigHelpers)
if(BUILD_SHARED_LIBS)
  set(PLANTKIT_CONFIG_LINK_DEPENDENCIES "")
else()
  # Static libraries carry their private dependencies as link-only requirements.
  set(PLANTKIT_CONFIG_LINK_DEPENDENCIES [=[
find_dependency(nlohmann_json 3)
find_dependency(TinyGLTF)
find_dependency(Ceres)
find_dependency(Threads)
find_dependency(tinyxml2)
find_dependency(PkgConfig)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_dependency(PCL 1.10 COMPONENTS common kdtree search filters)
find_dependency(CGAL)
find_dependency(embree 3)]=])
endif()
install(EXPORT plantkitTargets NAMESPACE plantkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plantkit)
configure_package_config_file(cmake/plantkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/plantkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plantkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/plantkitConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/plantkitConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/plantkitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plantkit)
