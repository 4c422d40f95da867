# A downstream project using an installed plantkit: find_package(plantkit) and link its targets.
cmake_minimum_required(VERSION 3.16...3.25)
project(plantkit_consumer LANGUAGES C CXX)
find_package(plantkit REQUIRED)
add_executable(count_axes main.cc)
target_link_libraries(count_axes PRIVATE plantkit::reconstruct plantkit::modeling)
