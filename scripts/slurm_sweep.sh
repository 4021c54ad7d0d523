#!/usr/bin/env bash
# An example Slurm job for a sweep over MPI (README "Sweeps over MPI"): one rank per node, its
# OpenMP threads on the node's cores; rank 0 also writes OUT.h5 and its journal. Adapt the
# #SBATCH lines to your cluster; biped must be an MPI build (scripts/setup.sh --mpi, then
# cmake -DBIPED_MPI=ON) reachable at the same path on every node, and the output folder on a
# filesystem every node sees when the sweep stores trajectories.
#
#   sbatch scripts/slurm_sweep.sh sweeps/paper_grid.yaml output/paper_grid.h5
#   sbatch scripts/slurm_sweep.sh sweeps/paper_grid.yaml output/paper_grid.h5 --resume   # after a kill
#
# A job cut short (time limit, scancel, a node lost) keeps every finished point in
# OUT.h5.journal; the same command with --resume computes only the rest.
#SBATCH --job-name=biped-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=biped-sweep-%j.log
set -euo pipefail

SWEEP=${1:?usage: sbatch scripts/slurm_sweep.sh SWEEP.yaml OUT.h5 [--resume]}
OUT=${2:?usage: sbatch scripts/slurm_sweep.sh SWEEP.yaml OUT.h5 [--resume]}
shift 2
BIPED=${BIPED:-build/biped}

# one compute thread per allocated core on each node (biped sweep --threads overrides)
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PROC_BIND=${OMP_PROC_BIND:-false}

# srun starts the ranks (Slurm's PMI/PMIx; `mpirun -n N` works the same outside Slurm).
# --cpus-per-task again for srun: since Slurm 22.05 srun does not inherit it from sbatch.
# Debian's OpenMPI talks PMIx: if the site's default plugin differs, add --mpi=pmix (srun --mpi=list).
srun --cpus-per-task="${SLURM_CPUS_PER_TASK:-1}" --kill-on-bad-exit=1 \
  "$BIPED" sweep "$SWEEP" -o "$OUT" "$@"
