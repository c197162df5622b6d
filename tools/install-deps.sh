#!/usr/bin/env bash
# Installs every Debian package fetire needs (DESIGN.md §1) that is not yet installed.
# Idempotent: a second run installs nothing and says so. Needs root (or sudo) only when
# something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev            # dense/sparse linear algebra
  libsundials-dev          # IDA, CVODE, ARKODE, KINSOL, KLU
  libsuitesparse-dev       # KLU and CHOLMOD headers (METIS ordering of the Newton matrices)
  coinor-libipopt-dev      # equilibrium, identification, fits
  libspectra-dev           # Lanczos / shift-invert eigenvalues
  catch2                   # tests
  nlohmann-json3-dev       # tire, road and result files
  libcli11-dev             # command-line tools
  python3-matplotlib       # plots
)

missing=()
for p in "${packages[@]}"; do
  if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    :
  else
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed, nothing to do"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} package(s): ${missing[*]}"
