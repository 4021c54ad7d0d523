#!/usr/bin/env bash
# Installs biped's Debian dependencies where any is missing (Debian 12; needs root or sudo).
# Idempotent: does nothing when everything is already there.
#
#   scripts/setup.sh                       # what the default build needs
#   scripts/setup.sh --mpi                 # and OpenMPI, for -DBIPED_MPI=ON (also: BIPED_MPI=1)
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libsundials-dev libyaml-cpp-dev libhdf5-dev hdf5-tools
  libomp-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libfmt-dev
  python3-numpy python3-h5py python3-matplotlib
)
if [ "${1:-}" = "--mpi" ] || [ "${BIPED_MPI:-0}" = "1" ]; then
  PACKAGES+=(libopenmpi-dev openmpi-bin)  # README "Sweeps over MPI"
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all dependencies present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
