#!/usr/bin/env bash
# Installs the Debian packages mdnpg needs, non-interactively and idempotently: packages that
# are already installed are not touched, and apt-get runs only when something is missing.
#   bash .ci/setup.sh           what the program and its main job need (the Quick start's first
#                               command: compiler, CMake, the header libraries, gnuplot)
#   bash .ci/setup.sh --tests   also what the test suite and CI need (GoogleTest, RapidCheck, OpenMPI,
#                               Google Benchmark, pybind11 and the Python test tools, clang-14 and
#                               libFuzzer for the sanitizer build and the fuzzers, Chromium)
set -euo pipefail
pkgs=(cmake ninja-build make g++ python3 libeigen3-dev libboost-dev libspectra-dev nlohmann-json3-dev
      libcli11-dev gnuplot-nox)
case "${1:-}" in
  "") ;;
  --tests)
    pkgs+=(libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
           pybind11-dev python3-dev python3-numpy python3-pytest python3-hypothesis
           clang-14 libfuzzer-14-dev libclang-rt-14-dev chromium libopenmpi-dev openmpi-bin) ;;
  *) echo "setup.sh: unknown option '$1' (none, or --tests)" >&2; exit 2 ;;
esac
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
