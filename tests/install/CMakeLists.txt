# A tiny consumer of the installed dustwake package: what a user's own project does.
# Configured and built by run_install_test.cmake against a fresh install prefix. Besides the
# C++ program it builds the installed C example against dustwake::dustwake_c and, where a
# Fortran compiler is found, the installed Fortran module and example.
cmake_minimum_required(VERSION 3.16...3.25)
project(dustwake_install_consumer LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dustwake CONFIG REQUIRED)

add_executable(dustwake_consumer main.cpp)
target_link_libraries(dustwake_consumer PRIVATE dustwake::dustwake)

# The examples as installed (share/dustwake/examples), against the installed C API.
set(examples ${DUSTWAKE_SHARE_DIR}/examples)
add_executable(c_frame_loop ${examples}/c_frame_loop.c)
set_target_properties(c_frame_loop PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_frame_loop PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(c_frame_loop PRIVATE dustwake::dustwake_c)

include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  # The module is shipped as source, compiled here with this project's compiler.
  add_executable(fortran_frame_loop ${DUSTWAKE_SHARE_DIR}/fortran/dustwake.f90
                 ${examples}/fortran_frame_loop.f90)
  target_link_libraries(fortran_frame_loop PRIVATE dustwake::dustwake_c)
endif()
