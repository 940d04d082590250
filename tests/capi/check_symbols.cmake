# Checks the dynamic symbol table of libdustwake_c: every defined symbol is a dw_* function
# of the C API, and every DW_API function of dustwake.h is there.
#
#   cmake -DNM=<nm> -DLIBRARY=<libdustwake_c.so> -DHEADER=<capi/dustwake.h> -P check_symbols.cmake
#
# Allowed besides dw_*: the symbols some linkers define in every shared object (_init, _fini,
# _edata, _end, __bss_start); this toolchain (Debian 12, GNU ld with the version script) emits
# none of them, but another may.
cmake_minimum_required(VERSION 3.16)
foreach(var NM LIBRARY HEADER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check_symbols.cmake: ${var} is not set")
  endif()
endforeach()

execute_process(COMMAND ${NM} -D --defined-only ${LIBRARY}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} -D --defined-only ${LIBRARY} failed (${rc}): ${err}")
endif()

set(allowed _init _fini _edata _end __bss_start)
set(exported)
set(stray)
string(REPLACE "\n" ";" lines "${out}")
foreach(line IN LISTS lines)
  if(line STREQUAL "")
    continue()
  endif()
  # "<address> <type> <name>[@version]"
  if(NOT line MATCHES "^[0-9a-fA-F]* *([A-Za-z]) ([^ @]+)")
    message(FATAL_ERROR "cannot read the nm line '${line}'")
  endif()
  set(type ${CMAKE_MATCH_1})
  set(name ${CMAKE_MATCH_2})
  if(name MATCHES "^dw_" AND type STREQUAL "T")
    list(APPEND exported ${name})
  elseif(NOT name IN_LIST allowed)
    list(APPEND stray "${line}")
  endif()
endforeach()
if(stray)
  list(JOIN stray "\n  " text)
  message(FATAL_ERROR "${LIBRARY} exports symbols that are not dw_* functions:\n  ${text}")
endif()

include(${CMAKE_CURRENT_LIST_DIR}/dw_api_functions.cmake)
dw_api_functions(${HEADER} declared)
set(missing)
foreach(f IN LISTS declared)
  if(NOT f IN_LIST exported)
    list(APPEND missing ${f})
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "declared in dustwake.h but not exported: ${missing}")
endif()
foreach(f IN LISTS exported)
  if(NOT f IN_LIST declared)
    message(FATAL_ERROR "exported but not declared with DW_API in dustwake.h: ${f}")
  endif()
endforeach()
list(LENGTH exported n_exported)
message(STATUS "libdustwake_c exports exactly the ${n_exported} dw_* functions of dustwake.h")
