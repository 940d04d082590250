find_package(doctest REQUIRED)
include(doctest)

file(GLOB DUSTWAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
add_executable(dustwake_tests ${DUSTWAKE_TEST_SOURCES})
target_include_directories(dustwake_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dustwake_tests PRIVATE ${DUSTWAKE_WARNINGS})
target_compile_definitions(dustwake_tests PRIVATE DUSTWAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# dustwake_c too: tests/test_capi.cpp checks the C API against the C++ engine.
target_link_libraries(dustwake_tests PRIVATE dustwake dustwake_c doctest::doctest OpenMP::OpenMP_CXX)
doctest_discover_tests(dustwake_tests)

# Installs this build into a temporary prefix and builds and runs a consumer project against
# it (find_package(dustwake CONFIG REQUIRED), dustwake::dustwake): tests/install/.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
          -DDUSTWAKE_BUILD_DIR=${PROJECT_BINARY_DIR}
          -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
          -DEXPECTED_VERSION=${PROJECT_VERSION}
          -DCONFIG=$<CONFIG>
          -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600 LABELS install)

# The C API's library exports only dw_* symbols, and all that dustwake.h declares.
add_test(NAME capi_symbols
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBRARY=$<TARGET_FILE:dustwake_c>
          -DHEADER=${PROJECT_SOURCE_DIR}/capi/dustwake.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/capi/check_symbols.cmake)
set_tests_properties(capi_symbols PROPERTIES LABELS capi TIMEOUT 60)

# The frame-loop examples on the short case: 0.5 s of 60 Hz frames; any failed call (or a
# non-finite number in the table) fails the test.
if(DUSTWAKE_BUILD_EXAMPLES)
  add_test(NAME capi_c_frame_loop
    COMMAND c_frame_loop ${PROJECT_SOURCE_DIR}/examples/frame_loop.toml 0.5)
  set_tests_properties(capi_c_frame_loop PROPERTIES LABELS capi TIMEOUT 120
                       FAIL_REGULAR_EXPRESSION "nan|NaN")
  if(DUSTWAKE_HAVE_FORTRAN)
    add_test(NAME capi_fortran_frame_loop
      COMMAND fortran_frame_loop ${PROJECT_SOURCE_DIR}/examples/frame_loop.toml 0.5)
    set_tests_properties(capi_fortran_frame_loop PROPERTIES LABELS capi TIMEOUT 120
                         FAIL_REGULAR_EXPRESSION "nan|NaN")
  endif()
endif()
