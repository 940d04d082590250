find_package(doctest REQUIRED)
include(doctest)

# A sanitizer build (DUSTWAKE_SANITIZE) tests only the C API, with the label sanitize: its
# doctest suite (every entry point with NULL, NaN and out-of-range arguments among the rest),
# the symbol check and the coupling examples below, and the fuzz targets (DUSTWAKE_BUILD_FUZZERS,
# tests/fuzz/). The sanitizers' options are compiled into the test programs
# (sanitizer_options.cpp), so a report stops the run from ctest or by hand.
set(DUSTWAKE_CAPI_LABELS capi)
if(DUSTWAKE_SANITIZE)
  set(DUSTWAKE_CAPI_LABELS capi sanitize)
  add_executable(dustwake_capi_tests test_main.cpp test_capi.cpp test_capi_state.cpp
                 test_capi_hub_loads.cpp test_capi_events.cpp test_capi_frame.cpp
                 sanitizer_options.cpp)
  target_include_directories(dustwake_capi_tests PRIVATE ${PROJECT_SOURCE_DIR}/src
                             ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(dustwake_capi_tests PRIVATE ${DUSTWAKE_WARNINGS})
  target_compile_definitions(dustwake_capi_tests PRIVATE DUSTWAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(dustwake_capi_tests PRIVATE dustwake dustwake_c doctest::doctest
                        OpenMP::OpenMP_CXX)
  # One label only: doctest_discover_tests flattens a list value into its property list.
  doctest_discover_tests(dustwake_capi_tests TEST_PREFIX "sanitize/"
                         PROPERTIES LABELS sanitize TIMEOUT 300)
  if(DUSTWAKE_BUILD_FUZZERS)
    add_subdirectory(fuzz)
  endif()
else()

file(GLOB DUSTWAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
if(NOT DUSTWAKE_BUILD_CLI)  # the command's own layer is built only with the command
  list(FILTER DUSTWAKE_TEST_SOURCES EXCLUDE REGEX "/test_cli_tables\\.cpp$")
endif()
add_executable(dustwake_tests ${DUSTWAKE_TEST_SOURCES})
target_include_directories(dustwake_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dustwake_tests PRIVATE ${DUSTWAKE_WARNINGS})
target_compile_definitions(dustwake_tests PRIVATE DUSTWAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# dustwake_c too: tests/test_capi.cpp checks the C API against the C++ engine.
target_link_libraries(dustwake_tests PRIVATE dustwake dustwake_c doctest::doctest OpenMP::OpenMP_CXX
                      nlohmann_json::nlohmann_json)
if(TARGET dustwake_cli_support)
  target_link_libraries(dustwake_tests PRIVATE dustwake_cli_support)
endif()
doctest_discover_tests(dustwake_tests)

# Installs this build into a temporary prefix and builds and runs a consumer project against
# it (find_package(dustwake CONFIG REQUIRED), dustwake::dustwake): tests/install/.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
          -DDUSTWAKE_BUILD_DIR=${PROJECT_BINARY_DIR}
          -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
          -DEXPECTED_VERSION=${PROJECT_VERSION}
          -DEXPECT_CLI=${DUSTWAKE_BUILD_CLI}
          -DINSTALL_BINDIR=${CMAKE_INSTALL_BINDIR}
          -DCONFIG=$<CONFIG>
          -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600 LABELS install
                     FIXTURES_SETUP dustwake_installed)

# The example projects as a user builds them: each installed copy configured on its own
# against that prefix, built and run (a shortened flight: the hover and the first 1.5 s of
# the descent, which give the T_OGE reference and a row of gain; the whole flight takes about
# two minutes on one core).
set(_example_args -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_test/prefix
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_examples -DCONFIG=$<CONFIG>
    -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER})
set(_approach ${CMAKE_CURRENT_BINARY_DIR}/install_test/prefix/${CMAKE_INSTALL_DATADIR}/dustwake/examples/landing_approach.toml)
set(_example_names c_coupling cpp_embed)
set(c_coupling_run "${_approach}|2.5")
set(c_coupling_expect "T_OGE = [0-9.]+ N")
set(cpp_embed_run "${CMAKE_CURRENT_BINARY_DIR}/install_test/prefix/${CMAKE_INSTALL_DATADIR}/dustwake/examples/frame_loop.toml|2")
set(cpp_embed_expect " 2 +0.2830 +[0-9]+")
if(DUSTWAKE_HAVE_FORTRAN)
  list(APPEND _example_names fortran_coupling)
  list(APPEND _example_args -DFortran_COMPILER=${CMAKE_Fortran_COMPILER})
  set(fortran_coupling_run "${c_coupling_run}")
  set(fortran_coupling_expect "${c_coupling_expect}")
endif()
foreach(_example IN LISTS _example_names)
  add_test(NAME "example: ${_example}"
    COMMAND ${CMAKE_COMMAND} ${_example_args} -DEXAMPLE=${_example}
            "-DARGS=${${_example}_run}" "-DEXPECT=${${_example}_expect}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_example_test.cmake)
  set_tests_properties("example: ${_example}" PROPERTIES TIMEOUT 300 LABELS "install;examples"
                       FIXTURES_REQUIRED dustwake_installed)
endforeach()

endif()  # the whole suite, not in a sanitizer build

# The C API's library exports only dw_* symbols, and all that dustwake.h declares.
add_test(NAME capi_symbols
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBRARY=$<TARGET_FILE:dustwake_c>
          -DHEADER=${PROJECT_SOURCE_DIR}/capi/dustwake.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_symbols.cmake)
set_tests_properties(capi_symbols PROPERTIES LABELS "${DUSTWAKE_CAPI_LABELS}" TIMEOUT 60)

# The Fortran module binds every function of dustwake.h (and nothing else).
add_test(NAME capi_fortran_coverage
  COMMAND ${CMAKE_COMMAND} -DHEADER=${PROJECT_SOURCE_DIR}/capi/dustwake.h
          -DMODULE=${PROJECT_SOURCE_DIR}/capi/dustwake.f90
          -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_fortran_coverage.cmake)
set_tests_properties(capi_fortran_coverage PROPERTIES LABELS capi TIMEOUT 60)

# The Fortran module's optional outputs (absent: NULL in C) and its event record type, on a
# tiny rotor case and dust case (tests/capi/fortran_optional.f90).
if(DUSTWAKE_HAVE_FORTRAN)
  add_executable(fortran_optional capi/fortran_optional.f90)
  target_link_libraries(fortran_optional PRIVATE dustwake_fortran)
  target_compile_options(fortran_optional PRIVATE ${DUSTWAKE_FORTRAN_FLAGS})
  add_test(NAME capi_fortran_optional COMMAND fortran_optional)
  set_tests_properties(capi_fortran_optional PROPERTIES LABELS "${DUSTWAKE_CAPI_LABELS}"
                       TIMEOUT 120 PASS_REGULAR_EXPRESSION "all checks passed")
endif()

# The examples, built in-tree (the install tests below build them against the installed
# package too): the first 1.5 s of the landing approach (the hover and the start of the
# descent) in C and Fortran, two rotor turns of the short case in C++. Any failed call (or a
# non-finite number in the table) fails the test. Under the sanitizers the C example takes
# about 3 min of CPU (the trim at creation most of it), hence its 600 s limit.
if(DUSTWAKE_BUILD_EXAMPLES)
  add_test(NAME capi_c_coupling
    COMMAND c_coupling ${PROJECT_SOURCE_DIR}/examples/landing_approach.toml 1.5)
  set_tests_properties(capi_c_coupling PROPERTIES LABELS "${DUSTWAKE_CAPI_LABELS}" TIMEOUT 600
                       FAIL_REGULAR_EXPRESSION "nan|NaN")
  if(DUSTWAKE_HAVE_FORTRAN)
    add_test(NAME capi_fortran_coupling
      COMMAND fortran_coupling ${PROJECT_SOURCE_DIR}/examples/landing_approach.toml 1.5)
    set_tests_properties(capi_fortran_coupling PROPERTIES LABELS "${DUSTWAKE_CAPI_LABELS}" TIMEOUT 300
                         FAIL_REGULAR_EXPRESSION "nan|NaN")
  endif()
  add_test(NAME cpp_embed COMMAND cpp_embed ${PROJECT_SOURCE_DIR}/examples/frame_loop.toml 2)
  set_tests_properties(cpp_embed PROPERTIES LABELS examples TIMEOUT 120
                       FAIL_REGULAR_EXPRESSION "nan|NaN")
endif()

# The plots and the report (tools/dustwake_plot.py through `dustwake plot`, `report` and
# `run --plot`), registered only where a Python 3 with matplotlib is found now: elsewhere
# they are not run, and configure says so.
if(DUSTWAKE_BUILD_CLI)
  set(DUSTWAKE_PLOT_PYTHON "")
  set(_dustwake_python_candidates)
  if(DEFINED ENV{DUSTWAKE_PYTHON})
    list(APPEND _dustwake_python_candidates "$ENV{DUSTWAKE_PYTHON}")
  endif()
  find_program(DUSTWAKE_PYTHON3_ON_PATH python3)
  if(DUSTWAKE_PYTHON3_ON_PATH)
    list(APPEND _dustwake_python_candidates "${DUSTWAKE_PYTHON3_ON_PATH}")
  endif()
  list(APPEND _dustwake_python_candidates /usr/bin/python3)
  foreach(_py IN LISTS _dustwake_python_candidates)
    execute_process(COMMAND "${_py}" -c "import matplotlib, numpy"
                    RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(DUSTWAKE_PLOT_PYTHON "${_py}")
      break()
    endif()
  endforeach()
  if(DUSTWAKE_PLOT_PYTHON)
    message(STATUS "dustwake: plot tests use ${DUSTWAKE_PLOT_PYTHON} (matplotlib found)")
    set(_plot_work ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
    foreach(_t run_plot figures skipped report no_rotor errors)
      add_test(NAME "plot: ${_t}"
        COMMAND ${DUSTWAKE_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_plots.py
                $<TARGET_FILE:dustwake_cli> ${_plot_work} ${_t})
      set_tests_properties("plot: ${_t}" PROPERTIES LABELS plot TIMEOUT 120)
      if(_t STREQUAL "run_plot")
        set_tests_properties("plot: ${_t}" PROPERTIES FIXTURES_SETUP dustwake_plot_run)
      else()
        set_tests_properties("plot: ${_t}" PROPERTIES FIXTURES_REQUIRED dustwake_plot_run)
      endif()
    endforeach()
  else()
    message(WARNING "dustwake: no python3 with matplotlib found (tried "
            "${_dustwake_python_candidates}): the plot and report tests are NOT registered. "
            "Install it with: apt-get install python3-matplotlib, then reconfigure.")
  endif()
endif()

# The include graph between the folders of src/ has no cycle (layers point one way,
# docs/architecture.md); the script checks itself on a synthetic cycle first.
find_program(DUSTWAKE_PYTHON3 python3 REQUIRED)
add_test(NAME "layers: no include cycle between the folders of src/"
  COMMAND ${DUSTWAKE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/check_include_layers.py
          ${PROJECT_SOURCE_DIR}/src --self-test)
set_tests_properties("layers: no include cycle between the folders of src/" PROPERTIES
                     LABELS tools TIMEOUT 60)

# tools/validate_wall_jet.py (the wall-jet comparison of docs/validation.md) on synthetic run
# directories: the fitted decay exponent, --check-exponent and the stall's location. No
# simulation: a coarse case cheap enough for CTest gives too noisy an outwash to fit
# (docs/validation.md, "Wall jet"). Registered where a python3 with numpy is found.
set(DUSTWAKE_NUMPY_PYTHON "")
find_program(DUSTWAKE_PYTHON3_ON_PATH python3)
foreach(_py IN ITEMS "$ENV{DUSTWAKE_PYTHON}" "${DUSTWAKE_PYTHON3_ON_PATH}" /usr/bin/python3)
  if(_py)
    execute_process(COMMAND "${_py}" -c "import numpy" RESULT_VARIABLE _rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(DUSTWAKE_NUMPY_PYTHON "${_py}")
      break()
    endif()
  endif()
endforeach()
if(DUSTWAKE_NUMPY_PYTHON)
  add_test(NAME "wall jet: validate_wall_jet.py self-test"
    COMMAND ${DUSTWAKE_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/wall_jet/test_validate_wall_jet.py
            ${PROJECT_SOURCE_DIR}/tools/validate_wall_jet.py)
  set_tests_properties("wall jet: validate_wall_jet.py self-test" PROPERTIES LABELS tools
                       TIMEOUT 60)
else()
  message(STATUS "dustwake: no python3 with numpy found: the wall-jet tool test is not registered")
endif()
