#!/usr/bin/env bash
# Sets up a Debian 12 machine to build dustwake and builds it (Release) in build/.
#
# Run as root (or with sudo) on a fresh machine; apt is used only when a package is missing,
# so a rerun on a set-up machine goes straight to the (incremental) build. Idempotent.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

# Everything the build needs. OpenMP (libgomp) comes with g++ in build-essential; gfortran
# builds the Fortran module and example (the rest builds without it); python3-matplotlib
# (with numpy) is for `dustwake plot` and `dustwake report` and their tests only. clang with
# its sanitizer and libFuzzer runtimes (libclang-rt-14-dev) and its OpenMP (libomp-14-dev)
# is for the sanitizer build only (scripts/test_sanitizers.sh). libbenchmark-dev (Google
# Benchmark) builds bench/, which the CTest bench_smoke (label bench) runs briefly.
# librandom123-dev (header-only Philox) keys the dust's random draws by cluster and step.
# nlohmann-json3-dev (header-only nlohmann::ordered_json) writes summary.json.
packages=(build-essential cmake libeigen3-dev libsundials-dev libboost-dev doctest-dev
          libtomlplusplus-dev gfortran python3-matplotlib clang libclang-rt-14-dev
          libomp-14-dev libbenchmark-dev librandom123-dev nlohmann-json3-dev)

missing=()
for p in "${packages[@]}"; do
  # Output is captured before grep reads it: under pipefail, `cmd | grep -q` fails when grep
  # exits at its first match and cmd then dies of SIGPIPE (seen with apt-cache on a fresh
  # machine: every package reported uninstallable).
  status_line=$(dpkg -s "$p" 2>/dev/null || true)
  if ! grep -q '^Status: install ok installed$' <<<"${status_line}"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} > 0)); then
  echo "setup: installing ${missing[*]}"
  if [[ ${EUID} -ne 0 ]]; then
    echo "setup: packages missing (${missing[*]}); run as root: sudo bash scripts/setup.sh" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update </dev/null
  for p in "${missing[@]}"; do
    policy=$(apt-cache policy "$p" 2>/dev/null || true)
    if ! grep -q 'Candidate: [^(]' <<<"${policy}"; then
      echo "setup: no installable package '$p' in the apt sources (Debian 12 expected)" >&2
      exit 1
    fi
  done
  apt-get install -y --no-install-recommends "${missing[@]}" </dev/null
else
  echo "setup: all build dependencies already installed"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDUSTWAKE_BUILD_BENCH=ON
cmake --build build -j"$(nproc)"
