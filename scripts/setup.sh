#!/usr/bin/env bash
# Installs the Debian packages pumpsim needs, only those that are missing.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake
  libeigen3-dev libgsl-dev libboost-program-options-dev libfmt-dev catch2
  nlohmann-json3-dev gnuplot-nox
)
# The static checks that scripts/test.sh runs (scripts/check_static.sh).
packages+=(cppcheck clang-tidy-14)
# Optional extras: LIGGGHTS for the side-by-side benchmark and exported decks.
if [[ "${PUMPSIM_WITH_LIGGGHTS:-0}" == 1 ]]; then packages+=(liggghts); fi
# Only for scripts/fuzz.sh: clang and its libFuzzer runtime.
if [[ "${PUMPSIM_FUZZ:-0}" == 1 ]]; then packages+=(clang-14 libclang-rt-14-dev); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
