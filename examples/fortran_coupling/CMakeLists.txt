# examples/fortran_coupling: the frame loop of examples/c_coupling in Fortran 2003, over the
# module dustwake (capi/dustwake.f90) on the C API.
#
# A standalone project against an installed dustwake:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<dustwake prefix> && cmake --build build
#   build/fortran_coupling <prefix>/share/dustwake/examples/landing_approach.toml
# The module is installed as source (module files do not travel between compilers), so this
# project compiles it with its own compiler. dustwake's own build also adds this directory;
# there the module is already its target dustwake_fortran.
cmake_minimum_required(VERSION 3.16...3.28)
project(dustwake_fortran_coupling LANGUAGES Fortran)

add_executable(fortran_coupling fortran_coupling.f90)
if(TARGET dustwake_fortran)
  target_link_libraries(fortran_coupling PRIVATE dustwake_fortran)
else()
  find_package(dustwake CONFIG REQUIRED)
  target_sources(fortran_coupling PRIVATE ${dustwake_FORTRAN_MODULE_SOURCE})
  target_link_libraries(fortran_coupling PRIVATE dustwake::dustwake_c)
endif()
if(CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
  # Standard Fortran 2018 (the module's optional arguments; the program itself is Fortran
  # 2003), the module included, with warnings as errors.
  target_compile_options(fortran_coupling PRIVATE -std=f2018 -Wall -Wextra -pedantic -Werror)
endif()
