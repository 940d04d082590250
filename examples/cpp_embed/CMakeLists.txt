# examples/cpp_embed: dustwake's C++ API in a few lines (cpp_embed.cpp).
#
# A standalone project against an installed dustwake:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<dustwake prefix> && cmake --build build
#   build/cpp_embed [CASE.toml [REVOLUTIONS]]
# dustwake's own build also adds this directory; there dustwake::dustwake is already a target.
cmake_minimum_required(VERSION 3.16...3.28)
project(dustwake_cpp_embed LANGUAGES CXX)

if(NOT TARGET dustwake::dustwake)
  find_package(dustwake CONFIG REQUIRED)
endif()

add_executable(cpp_embed cpp_embed.cpp)
target_compile_features(cpp_embed PRIVATE cxx_std_17)
target_link_libraries(cpp_embed PRIVATE dustwake::dustwake)
