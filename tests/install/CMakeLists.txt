# A tiny consumer of the installed dustwake package: what a user's own project does.
# Configured and built by run_install_test.cmake against a fresh install prefix. The example
# projects (examples/c_coupling, fortran_coupling, cpp_embed) are built against the same
# prefix from their installed copies by run_example_test.cmake.
cmake_minimum_required(VERSION 3.16...3.25)
project(dustwake_install_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dustwake CONFIG REQUIRED)

add_executable(dustwake_consumer main.cpp)
target_link_libraries(dustwake_consumer PRIVATE dustwake::dustwake)
