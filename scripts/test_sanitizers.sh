#!/usr/bin/env bash
# Builds the C API with clang under AddressSanitizer and UBSan in build/sanitizers/ (only the
# library, the C API, its test suite, the C coupling example and the fuzz target: no CLI, no
# Fortran, not the rest of the suite) and runs the tests labelled sanitize: the C API's
# doctest cases (every entry point with NULL, NaN and out-of-range arguments among them), the
# symbol check, the C coupling example, the fuzz target's regression corpus and 60 s of fuzzing
# (tests/fuzz/README.md). Any sanitizer report fails its test (the options are compiled into
# the test programs, tests/sanitizer_options.cpp). scripts/test.sh runs this after the main
# suite. Needs what scripts/setup.sh installs (clang, libclang-rt-14-dev, libomp-14-dev).
# Extra arguments go to ctest.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
# clang, not GCC: the same build serves libFuzzer. The Fortran example is left out: gfortran
# would link GCC's sanitizer runtime beside clang's. -O1 -g: the sanitizers' usual level
# (readable reports, a few times slower than Release); Debug keeps the assertions.
cmake -S . -B build/sanitizers -DCMAKE_BUILD_TYPE=Debug \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_C_FLAGS_DEBUG="-O1 -g" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
      -DDUSTWAKE_SANITIZE=address,undefined -DDUSTWAKE_BUILD_FUZZERS=ON \
      -DDUSTWAKE_BUILD_CLI=OFF -DDUSTWAKE_BUILD_FORTRAN=OFF
cmake --build build/sanitizers -j"$(nproc)"
ctest --test-dir build/sanitizers -L sanitize --output-on-failure "$@"
