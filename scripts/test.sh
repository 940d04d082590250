#!/usr/bin/env bash
# Sets up and builds dustwake, then runs the whole test suite (unit tests and the
# install-and-consume test of the CMake package). Extra arguments go to ctest.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure "$@"
