cmake_minimum_required(VERSION 3.25)
project(dustwake VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Helicopter brownout: free-vortex wake in ground effect driving Lagrangian dust")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DUSTWAKE_BUILD_TESTS "Build the doctest suite" ON)
option(DUSTWAKE_BUILD_CLI "Build the dustwake command-line program" ON)
option(DUSTWAKE_BUILD_BENCH "Build the benchmarks in bench/ (needs Google Benchmark)" OFF)
option(DUSTWAKE_BUILD_EXAMPLES "Build the C, C++ (and Fortran) examples" ON)
option(DUSTWAKE_BUILD_FORTRAN "Build the Fortran module and example if a Fortran compiler is found" ON)
set(DUSTWAKE_SANITIZE "" CACHE STRING
    "Sanitizers for every C and C++ target, as for -fsanitize= (e.g. address,undefined); the tests are then only the C API's and the fuzz targets, label sanitize")
option(DUSTWAKE_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz/ (clang, with DUSTWAKE_SANITIZE)" OFF)

# Sanitizer builds (scripts/test_sanitizers.sh, run by scripts/test.sh, makes one with
# clang): any report ends the process (-fno-sanitize-recover), so a test sees it as a
# failure, not as a line in a log.
if(DUSTWAKE_SANITIZE)
  set(_dw_san -fsanitize=${DUSTWAKE_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  if(DUSTWAKE_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      message(FATAL_ERROR "DUSTWAKE_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                          "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
    endif()
    # Coverage feedback for libFuzzer from everything the fuzz target reaches.
    list(APPEND _dw_san -fsanitize=fuzzer-no-link)
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # At -O1 clang does not vectorise the `omp simd` loops and says so for each; no matter here.
    list(APPEND _dw_san -Wno-pass-failed)
  endif()
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:${_dw_san}>")
  add_link_options("$<$<LINK_LANGUAGE:C,CXX>:-fsanitize=${DUSTWAKE_SANITIZE}>")
elseif(DUSTWAKE_BUILD_FUZZERS)
  message(FATAL_ERROR "DUSTWAKE_BUILD_FUZZERS needs DUSTWAKE_SANITIZE (e.g. address,undefined)")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED COMPONENTS arkode nvecserial)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Random123 (Debian librandom123-dev) is header-only and has no CMake package.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED
          DOC "Random123's headers (apt-get install librandom123-dev)")

set(DUSTWAKE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The default case is compiled into the binary from the example file, so the two cannot drift.
set(DUSTWAKE_DEFAULT_CASE_FILE ${CMAKE_CURRENT_SOURCE_DIR}/examples/bo105_hige.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DUSTWAKE_DEFAULT_CASE_FILE})
file(READ ${DUSTWAKE_DEFAULT_CASE_FILE} DUSTWAKE_DEFAULT_CASE_TEXT)
configure_file(cmake/default_case.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_case.cpp @ONLY)
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/dustwake/version.hpp @ONLY)

file(GLOB_RECURSE DUSTWAKE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER DUSTWAKE_SOURCES EXCLUDE REGEX "/src/cli/")
# The Biot-Savart loops vectorise only where sqrt need not set errno and both arms of the
# kernel's selects may be computed (no floating-point traps are enabled): GCC otherwise keeps
# them scalar (2.8 times slower with AVX2, bench/README.md). Neither option changes a value (no
# reassociation); only the vector reduction's order of summation differs from the scalar
# loop's. They are set on the two files whose loops need them: the direct sum
# (direct_kernel.cpp) and the tree (tree_field.cpp). src/field/direct_sum.cpp, compiled
# without them, keeps the plain scalar loop as the reference for tests and benchmarks.
set_source_files_properties(src/field/tree_field.cpp src/field/direct_kernel.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# The vectorised loops are multi-versioned (target_clones: AVX2 and the baseline), so the
# default flags run on any x86-64 machine. -march=native tunes the whole build for the
# machine it is built on, which then may not run elsewhere: an option, off by default.
option(DUSTWAKE_NATIVE "Compile for the build machine's processor (-march=native)" OFF)
if(DUSTWAKE_NATIVE)
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:-march=native>")
endif()
# The engine is compiled once, into an object library that both shared libraries take: the
# C++ library dustwake (which exports its C++ symbols) and the C API's dustwake_c (which
# exports only dw_*).
add_library(dustwake_objects OBJECT ${DUSTWAKE_SOURCES}
            ${CMAKE_CURRENT_BINARY_DIR}/generated/default_case.cpp)
set_target_properties(dustwake_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(dustwake_objects
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/generated/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(dustwake_objects SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})
target_compile_options(dustwake_objects PRIVATE ${DUSTWAKE_WARNINGS})
target_link_libraries(dustwake_objects
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared tomlplusplus::tomlplusplus
          nlohmann_json::nlohmann_json Boost::headers OpenMP::OpenMP_CXX)

add_library(dustwake SHARED $<TARGET_OBJECTS:dustwake_objects>)
add_library(dustwake::dustwake ALIAS dustwake)
set_target_properties(dustwake PROPERTIES POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(dustwake
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dustwake
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared tomlplusplus::tomlplusplus
          OpenMP::OpenMP_CXX)

# The C API (capi/): its own shared library, so that only dw_* symbols are exported. The
# wrapper is compiled with hidden visibility and DW_API on each dw_* function; the engine's
# objects keep default visibility (libdustwake.so needs it), so a linker version script makes
# everything but dw_* local in this library.
include(GenerateExportHeader)
configure_file(capi/dustwake_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/capi/dustwake_version.h @ONLY)
add_library(dustwake_c SHARED capi/dustwake.cpp capi/dustwake_hub_loads.cpp
            capi/dustwake_event_records.cpp capi/dustwake_frame.cpp
            $<TARGET_OBJECTS:dustwake_objects>)
add_library(dustwake::dustwake_c ALIAS dustwake_c)
generate_export_header(dustwake_c BASE_NAME DW EXPORT_MACRO_NAME DW_API
                       EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/generated/capi/dustwake_export.h)
set_target_properties(dustwake_c PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(dustwake_c
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/capi>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/capi>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/generated/include
          ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(dustwake_c PRIVATE ${DUSTWAKE_WARNINGS})
target_link_libraries(dustwake_c
  PRIVATE Eigen3::Eigen SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared tomlplusplus::tomlplusplus
          OpenMP::OpenMP_CXX)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  set(DUSTWAKE_C_MAP ${CMAKE_CURRENT_SOURCE_DIR}/capi/dustwake_c.map)
  target_link_options(dustwake_c PRIVATE "LINKER:--version-script=${DUSTWAKE_C_MAP}")
  # --no-undefined: a C host links this library alone, so it must carry all it needs. Not
  # with sanitizers: their runtime is linked into the executable, not into shared libraries.
  if(NOT DUSTWAKE_SANITIZE)
    target_link_options(dustwake_c PRIVATE "LINKER:--no-undefined")
  endif()
  set_target_properties(dustwake_c PROPERTIES LINK_DEPENDS ${DUSTWAKE_C_MAP})
endif()

# The examples (examples/c_coupling, cpp_embed and, below, fortran_coupling) are standalone
# projects that find_package(dustwake) when built on their own; added here they take this
# build's targets instead, so the tests (and the sanitizer build) run them in-tree too.
if(DUSTWAKE_BUILD_EXAMPLES)
  set(dustwake_EXAMPLES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/examples)
  add_subdirectory(examples/c_coupling)
  add_subdirectory(examples/cpp_embed)
  if(DUSTWAKE_SANITIZE)
    # Linked by the C++ driver: the C API's library needs UBSan's C++ runtime (vptr checks),
    # which the C driver leaves out.
    set_target_properties(c_coupling PROPERTIES LINKER_LANGUAGE CXX)
  endif()
endif()

# Fortran: the module over the C API (capi/dustwake.f90) and its example, only where CMake
# finds a Fortran compiler. The module is installed as source, to be compiled by the user's
# own compiler (module files are not portable between compilers or their versions).
set(DUSTWAKE_HAVE_FORTRAN OFF)
if(DUSTWAKE_BUILD_FORTRAN)
  include(CheckLanguage)
  check_language(Fortran)
  if(CMAKE_Fortran_COMPILER)
    enable_language(Fortran)
    set(DUSTWAKE_HAVE_FORTRAN ON)
    add_library(dustwake_fortran STATIC capi/dustwake.f90)
    set_target_properties(dustwake_fortran PROPERTIES
                          Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fortran)
    target_include_directories(dustwake_fortran PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/fortran)
    target_link_libraries(dustwake_fortran PUBLIC dustwake_c)
    if(CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
      # Standard Fortran 2018 at most: the module is Fortran 2003 but for the optional
      # arguments of its bind(c) interfaces (Fortran 2018, TS 29113).
      set(DUSTWAKE_FORTRAN_FLAGS -std=f2018 -Wall -Wextra -pedantic -Werror)
      target_compile_options(dustwake_fortran PRIVATE ${DUSTWAKE_FORTRAN_FLAGS})
    endif()
    if(DUSTWAKE_BUILD_EXAMPLES)
      add_subdirectory(examples/fortran_coupling)
    endif()
  else()
    message(STATUS "dustwake: no Fortran compiler; the Fortran module and example are not built")
  endif()
endif()

if(DUSTWAKE_BUILD_CLI)
  # The command's own layer (arguments, progress, the SPEC 8.2 table, plotting, the report):
  # not part of libdustwake; a static library so that the tests reach it too.
  file(GLOB DUSTWAKE_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
  list(FILTER DUSTWAKE_CLI_SOURCES EXCLUDE REGEX "/src/cli/main\\.cpp$")
  add_library(dustwake_cli_support STATIC ${DUSTWAKE_CLI_SOURCES})
  target_include_directories(dustwake_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(dustwake_cli_support PRIVATE ${DUSTWAKE_WARNINGS})
  target_link_libraries(dustwake_cli_support PUBLIC dustwake)
  # `dustwake plot` and `report` run tools/dustwake_plot.py (Python 3 with matplotlib): found
  # at ../share/dustwake/tools from the installed program, else in this source tree.
  target_compile_definitions(dustwake_cli_support PRIVATE
    DUSTWAKE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    DUSTWAKE_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
  add_executable(dustwake_cli src/cli/main.cpp)
  set_target_properties(dustwake_cli PROPERTIES OUTPUT_NAME dustwake)
  target_include_directories(dustwake_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(dustwake_cli PRIVATE ${DUSTWAKE_WARNINGS})
  target_link_libraries(dustwake_cli PRIVATE dustwake_cli_support dustwake nlohmann_json::nlohmann_json)
  # The installed command finds the installed libdustwake next to it (bin/../lib), so it
  # runs without LD_LIBRARY_PATH; the build tree's program keeps CMake's absolute RPATH.
  file(RELATIVE_PATH _dustwake_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  if(APPLE)
    set_target_properties(dustwake_cli PROPERTIES INSTALL_RPATH "@loader_path/${_dustwake_bin_to_lib}")
  else()
    set_target_properties(dustwake_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${_dustwake_bin_to_lib}")
  endif()
  install(TARGETS dustwake_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(PROGRAMS tools/dustwake_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/dustwake/tools)
endif()

# Installed package: find_package(dustwake CONFIG) gives dustwake::dustwake.
install(TARGETS dustwake dustwake_c EXPORT dustwakeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dustwake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/dustwake/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dustwake)
install(FILES capi/dustwake.h ${CMAKE_CURRENT_BINARY_DIR}/generated/capi/dustwake_export.h
              ${CMAKE_CURRENT_BINARY_DIR}/generated/capi/dustwake_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(DUSTWAKE_INSTALL_EXAMPLESDIR ${CMAKE_INSTALL_DATADIR}/dustwake/examples)
set(DUSTWAKE_INSTALL_FORTRAN_MODULE ${CMAKE_INSTALL_DATADIR}/dustwake/fortran/dustwake.f90)
install(FILES capi/dustwake.f90 DESTINATION ${CMAKE_INSTALL_DATADIR}/dustwake/fortran)
install(EXPORT dustwakeTargets NAMESPACE dustwake::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustwake)
configure_package_config_file(cmake/dustwakeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustwake
  PATH_VARS DUSTWAKE_INSTALL_EXAMPLESDIR DUSTWAKE_INSTALL_FORTRAN_MODULE)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustwake)
# The example projects install whole (CMakeLists.txt and sources), ready to copy and build.
install(DIRECTORY examples/ DESTINATION ${DUSTWAKE_INSTALL_EXAMPLESDIR}
        FILES_MATCHING PATTERN "*.toml" PATTERN "*.md" PATTERN "*.c" PATTERN "*.f90"
                       PATTERN "*.cpp" PATTERN "CMakeLists.txt")

if(DUSTWAKE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(DUSTWAKE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
