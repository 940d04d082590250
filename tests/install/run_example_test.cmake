# Builds one example project as a user would: the copy installed in
# <prefix>/share/dustwake/examples/<EXAMPLE>, configured on its own against the prefix that
# run_install_test.cmake installed (find_package(dustwake CONFIG REQUIRED)), then runs it with
# ARGS (separated by |). Fails when a step fails, the program exits non-zero, its output has
# a "nan", or it does not match EXPECT (a regular expression).
#
#   cmake -DPREFIX=<prefix> -DEXAMPLE=c_coupling -DWORK_DIR=<dir> -DEXPECT=<regex>
#         [-DARGS=a|b] [-DCONFIG=Release] [-DGENERATOR=...] [-DC_COMPILER=...]
#         [-DCXX_COMPILER=...] [-DFortran_COMPILER=...] -P run_example_test.cmake
cmake_minimum_required(VERSION 3.16)

foreach(var PREFIX EXAMPLE WORK_DIR EXPECT)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_example_test.cmake: ${var} is not set")
  endif()
endforeach()

include(GNUInstallDirs)
set(source ${PREFIX}/${CMAKE_INSTALL_DATADIR}/dustwake/examples/${EXAMPLE})
if(NOT EXISTS ${source}/CMakeLists.txt)
  message(FATAL_ERROR "example test: ${source}/CMakeLists.txt is not installed")
endif()
set(build ${WORK_DIR}/${EXAMPLE})
file(REMOVE_RECURSE ${build})

set(config_args)
if(DEFINED CONFIG AND NOT "${CONFIG}" STREQUAL "")
  set(config_args --config ${CONFIG})
endif()

function(run_step name)
  list(JOIN ARGN " " command_line)
  message(STATUS "example ${EXAMPLE}: ${name}: ${command_line}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "example ${EXAMPLE}: ${name} failed (${rc})\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(configure_args -S ${source} -B ${build} -DCMAKE_PREFIX_PATH=${PREFIX})
if(DEFINED GENERATOR AND NOT "${GENERATOR}" STREQUAL "")
  list(APPEND configure_args -G ${GENERATOR})
endif()
foreach(lang C CXX Fortran)
  if(DEFINED ${lang}_COMPILER AND NOT "${${lang}_COMPILER}" STREQUAL "")
    list(APPEND configure_args -DCMAKE_${lang}_COMPILER=${${lang}_COMPILER})
  endif()
endforeach()
if(DEFINED CONFIG AND NOT "${CONFIG}" STREQUAL "")
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${CONFIG})
endif()
run_step(configure ${CMAKE_COMMAND} ${configure_args})
run_step(build ${CMAKE_COMMAND} --build ${build} ${config_args})

find_program(program ${EXAMPLE} PATHS ${build} ${build}/${CONFIG} NO_DEFAULT_PATH)
if(NOT program)
  message(FATAL_ERROR "example ${EXAMPLE}: no program ${EXAMPLE} in ${build}")
endif()
string(REPLACE "|" ";" args "${ARGS}")
run_step(run ${program} ${args})
message(STATUS "example ${EXAMPLE}: output\n${step_output}")
if(step_output MATCHES "nan|NaN")
  message(FATAL_ERROR "example ${EXAMPLE}: a number in the output is not finite")
endif()
if(NOT step_output MATCHES "${EXPECT}")
  message(FATAL_ERROR "example ${EXAMPLE}: the output does not match \"${EXPECT}\"")
endif()
