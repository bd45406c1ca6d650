#!/usr/bin/env bash
# Installs exactly the Debian 12 packages mlsls needs, and only those missing. Quiet when all
# are there. Run as root (or with sudo).
#   scripts/install-deps.sh           build and run
#   scripts/install-deps.sh --tests   also what the test suite needs (ParaView's pvpython)
set -euo pipefail

packages=(
  build-essential cmake pkg-config   # toolchain
  petsc-dev                          # PETSc 3.18 with hypre (BoomerAMG) and HDF5
  libhdf5-openmpi-dev                # parallel HDF5 for particle output
  openmpi-bin libopenmpi-dev         # mpirun
  libeigen3-dev                      # small dense algebra
  libgtest-dev                       # GoogleTest
)
if [ "${1:-}" = "--tests" ]; then
  packages+=(paraview python3-paraview)  # the ParaView test opens our XDMF with pvpython
elif [ -n "${1:-}" ]; then
  echo "usage: $0 [--tests]" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
