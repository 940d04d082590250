#!/usr/bin/env bash
# Sets up and builds dustwake, then runs the whole test suite (unit tests and the
# install-and-consume test of the CMake package), then the C API's tests under ASan and UBSan
# (scripts/test_sanitizers.sh). Extra arguments go to the first ctest. Both parts run; the
# script fails if either does.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
status=0
ctest --test-dir build --output-on-failure "$@" || status=$?
bash scripts/test_sanitizers.sh || status=$?
exit "${status}"
