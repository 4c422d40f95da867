# cmake -DPLANTKIT_SOURCE_DIR=<tree> [-DPLANTKIT_LAYERS_FILE=<table>] -P CheckModuleLayers.cmake
# Fails when a module (its sources, headers or tests/<module>/) includes a plantkit header of a
# module it may not use, or when a public header includes anything but the standard library,
# Eigen and plantkit headers. Prints file:line for each violation.
cmake_minimum_required(VERSION 3.16)
if(NOT PLANTKIT_LAYERS_FILE)
  set(PLANTKIT_LAYERS_FILE ${PLANTKIT_SOURCE_DIR}/cmake/PlantkitLayers.cmake)
endif()
include(${PLANTKIT_LAYERS_FILE})

set(_violations 0)
function(_plantkit_scan file module public)
  file(STRINGS ${file} _lines)
  set(_n 0)
  set(_count 0)
  file(RELATIVE_PATH _rel ${PLANTKIT_SOURCE_DIR} ${file})
  foreach(_line IN LISTS _lines)
    math(EXPR _n "${_n} + 1")
    if(NOT _line MATCHES "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]+)[>\"]")
      continue()
    endif()
    set(_quote ${CMAKE_MATCH_1})
    set(_header ${CMAKE_MATCH_2})
    if(_header MATCHES "^plantkit/([a-z_]+)/")
      set(_target ${CMAKE_MATCH_1})
      if(NOT _target STREQUAL module AND NOT _target IN_LIST PLANTKIT_LAYER_${module})
        message("${_rel}:${_n}: includes plantkit/${_target}/, but ${module} may use only "
          "'${PLANTKIT_LAYER_${module}}'")
        math(EXPR _count "${_count} + 1")
      endif()
    elseif(public)
      # Standard headers have no dot and no slash (<vector>, <cstdint>).
      if(NOT (_quote STREQUAL "<" AND (_header MATCHES "^[a-z_0-9]+$" OR
                                       _header MATCHES "^(unsupported/)?Eigen/")))
        message("${_rel}:${_n}: public header includes ${_header}; only the standard "
          "library, Eigen and plantkit headers are allowed")
        math(EXPR _count "${_count} + 1")
      endif()
    endif()
  endforeach()
  set(_file_violations ${_count} PARENT_SCOPE)
endfunction()

foreach(_module ${PLANTKIT_MODULES})
  file(GLOB_RECURSE _public ${PLANTKIT_SOURCE_DIR}/${_module}/include/*.h)
  file(GLOB_RECURSE _all ${PLANTKIT_SOURCE_DIR}/${_module}/*.h ${PLANTKIT_SOURCE_DIR}/${_module}/*.cc
       ${PLANTKIT_SOURCE_DIR}/tests/${_module}/*.h ${PLANTKIT_SOURCE_DIR}/tests/${_module}/*.cc)
  foreach(_f ${_all})
    if(_f IN_LIST _public)
      _plantkit_scan(${_f} ${_module} TRUE)
    else()
      _plantkit_scan(${_f} ${_module} FALSE)
    endif()
    math(EXPR _violations "${_violations} + ${_file_violations}")
  endforeach()
endforeach()

if(_violations GREATER 0)
  message(FATAL_ERROR "${_violations} layer violation(s); see cmake/PlantkitLayers.cmake")
endif()
message("module layers: no violation")
