# examples/c_coupling: a flight simulator's 60 Hz frame loop over dustwake's C API, flying the
# Bo105 from hover at 3R down to 0.5R in 10 s (c_coupling.c says what it prints).
#
# A standalone project against an installed dustwake:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<dustwake prefix> && cmake --build build
#   build/c_coupling            (flies <prefix>/share/dustwake/examples/landing_approach.toml)
# dustwake's own build also adds this directory (its tests run it, also under the sanitizers);
# there dustwake::dustwake_c is already a target and find_package() is skipped.
cmake_minimum_required(VERSION 3.16...3.28)
project(dustwake_c_coupling LANGUAGES C)

if(NOT TARGET dustwake::dustwake_c)
  find_package(dustwake CONFIG REQUIRED)
endif()

add_executable(c_coupling c_coupling.c)
# C99 that includes only dustwake.h, warnings as errors: the header must stay plain C.
set_target_properties(c_coupling PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(c_coupling PRIVATE -Wall -Wextra -pedantic -Werror)
endif()
# The case the program flies when none is named: the installed one (dustwake_EXAMPLES_DIR, set
# by dustwakeConfig.cmake; dustwake's own build sets it to its source examples/).
target_compile_definitions(c_coupling PRIVATE
  DEFAULT_CASE="${dustwake_EXAMPLES_DIR}/landing_approach.toml")
target_link_libraries(c_coupling PRIVATE dustwake::dustwake_c)
