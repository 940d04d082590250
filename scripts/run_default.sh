#!/usr/bin/env bash
# Sets up and builds dustwake, then runs the embedded default case (Bo105 hover at z/R = 1,
# SPEC 8.1), writing summary.json and the other outputs to out/default and its figures to
# out/default/figures (dustwake run --plot).
# Extra arguments go to `dustwake run`, e.g. --set run.duration_s=1.0
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
./build/dustwake run --out out/default --plot "$@"
