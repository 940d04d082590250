#!/usr/bin/env bash
# Builds the C API, its tests and the C and Fortran examples with AddressSanitizer and
# UndefinedBehaviorSanitizer in build/sanitizers/ and runs the C API's tests there (ctest -R
# capi: the doctest cases, the symbol check and the C and Fortran coupling examples). Any
# sanitizer report fails.
# Run scripts/setup.sh first. Extra arguments go to ctest.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
cmake -S . -B build/sanitizers -DCMAKE_BUILD_TYPE=Debug -DDUSTWAKE_BUILD_CLI=OFF \
  -DCMAKE_C_FLAGS="${flags}" -DCMAKE_CXX_FLAGS="${flags}" \
  -DCMAKE_Fortran_FLAGS="-O1 -g -fsanitize=address,undefined" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build build/sanitizers -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build/sanitizers --output-on-failure -R capi "$@"
