# Checks that the Fortran module binds the whole C API: every DW_API function of dustwake.h
# has a bind(c, name="...") interface in dustwake.f90, and the module binds nothing else.
#
#   cmake -DHEADER=<capi/dustwake.h> -DMODULE=<capi/dustwake.f90> -P check_fortran_coverage.cmake
cmake_minimum_required(VERSION 3.16)
foreach(var HEADER MODULE)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check_fortran_coverage.cmake: ${var} is not set")
  endif()
endforeach()

include(${CMAKE_CURRENT_LIST_DIR}/dw_api_functions.cmake)
dw_api_functions(${HEADER} declared)
list(LENGTH declared n_declared)

file(READ ${MODULE} module)
string(REGEX MATCHALL "bind\\(c, *name *= *\"dw_[a-z0-9_]+\"" bindings "${module}")
set(bound)
foreach(b IN LISTS bindings)
  string(REGEX MATCH "\"(dw_[a-z0-9_]+)\"" name "${b}")
  list(APPEND bound ${CMAKE_MATCH_1})
endforeach()

set(missing ${declared})
list(REMOVE_ITEM missing ${bound})
set(extra ${bound})
list(REMOVE_ITEM extra ${declared})
if(missing)
  list(JOIN missing ", " text)
  message(FATAL_ERROR "${MODULE} has no bind(c) interface for: ${text}")
endif()
if(extra)
  list(JOIN extra ", " text)
  message(FATAL_ERROR "${MODULE} binds names that ${HEADER} does not declare: ${text}")
endif()
message(STATUS "the Fortran module binds all ${n_declared} functions of the C API")
