#!/usr/bin/env bash
# Installs biped's Debian dependencies where any is missing (Debian 12; needs root or sudo).
# Idempotent: does nothing when everything is already there.
#
#   scripts/setup.sh                       # what the default build needs
#   scripts/setup.sh --mpi                 # and OpenMPI, for -DBIPED_MPI=ON (also: BIPED_MPI=1)
#   scripts/setup.sh --fuzz                # and clang 14 with its runtimes (libFuzzer, ASan), for
#                                          # scripts/fuzz.sh, which runs this itself
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libsundials-dev libyaml-cpp-dev libhdf5-dev hdf5-tools
  libomp-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libfmt-dev
  python3-numpy python3-h5py python3-matplotlib
)
mpi=0 fuzz=0
[ "${BIPED_MPI:-0}" = "1" ] && mpi=1
for arg in "$@"; do
  case "$arg" in
    --mpi) mpi=1 ;;
    --fuzz) fuzz=1 ;;
    *) echo "setup: unknown option $arg (--mpi, --fuzz)" >&2; exit 2 ;;
  esac
done
if [ "$mpi" = 1 ]; then
  PACKAGES+=(libopenmpi-dev openmpi-bin)  # README "Sweeps over MPI"
fi
if [ "$fuzz" = 1 ]; then
  PACKAGES+=(clang-14 libclang-rt-14-dev)  # clang++-14, libclang_rt.fuzzer and .asan (scripts/fuzz.sh)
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
