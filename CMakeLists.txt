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

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED COMPONENTS arkode nvecserial)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

set(DUSTWAKE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The default case is compiled into the binary from the example file, so the two cannot drift.
set(DUSTWAKE_DEFAULT_CASE_FILE ${CMAKE_CURRENT_SOURCE_DIR}/examples/bo105_hige.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DUSTWAKE_DEFAULT_CASE_FILE})
file(READ ${DUSTWAKE_DEFAULT_CASE_FILE} DUSTWAKE_DEFAULT_CASE_TEXT)
configure_file(cmake/default_case.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_case.cpp @ONLY)
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/dustwake/version.hpp @ONLY)

file(GLOB_RECURSE DUSTWAKE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER DUSTWAKE_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(dustwake SHARED ${DUSTWAKE_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/default_case.cpp)
# The Biot-Savart loops vectorise only where sqrt need not set errno and both arms of the
# kernel's selects may be computed (no floating-point traps are enabled): GCC otherwise keeps
# them scalar (3.3 times slower with AVX2). Neither option changes a value (no reassociation);
# only the vector reduction's order of summation differs from the scalar loop's.
set_source_files_properties(src/field/tree_field.cpp src/field/direct_sum.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
add_library(dustwake::dustwake ALIAS dustwake)
set_target_properties(dustwake PROPERTIES POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(dustwake
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(dustwake PRIVATE ${DUSTWAKE_WARNINGS})
target_link_libraries(dustwake
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared tomlplusplus::tomlplusplus
          Boost::headers OpenMP::OpenMP_CXX)

if(DUSTWAKE_BUILD_CLI)
  file(GLOB DUSTWAKE_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
  add_executable(dustwake_cli ${DUSTWAKE_CLI_SOURCES})
  set_target_properties(dustwake_cli PROPERTIES OUTPUT_NAME dustwake)
  target_include_directories(dustwake_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(dustwake_cli PRIVATE ${DUSTWAKE_WARNINGS})
  target_link_libraries(dustwake_cli PRIVATE dustwake)
  install(TARGETS dustwake_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Installed package: find_package(dustwake CONFIG) gives dustwake::dustwake.
install(TARGETS dustwake EXPORT dustwakeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dustwake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/dustwake/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dustwake)
install(EXPORT dustwakeTargets NAMESPACE dustwake::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustwake)
configure_package_config_file(cmake/dustwakeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustwake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dustwakeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustwake)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dustwake/examples
        FILES_MATCHING PATTERN "*.toml" PATTERN "*.md")

if(DUSTWAKE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(DUSTWAKE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
