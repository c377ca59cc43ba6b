#!/bin/bash
# A TriboFIX DEM run on a Slurm cluster: N MPI ranks, one case folder. Submit from the case
# folder (the one with mfix.dat):  sbatch /path/to/tribofix/tutorials/cluster/slurm_dem.sh
# What runs on several ranks today (pure granular DEM) and what is refused with a message is in
# docs/parallel.md; any other case runs with --ntasks=1.
#SBATCH --job-name=tribofix
#SBATCH --ntasks=4
#SBATCH --time=24:00:00
#SBATCH --output=slurm-%j.out
set -euo pipefail
TRIBOFIX=${TRIBOFIX:-$HOME/tribofix/build/tribofix}
# Stop cleanly before the wall-clock limit: the run writes its restart (RES_DT or at the signal);
# resubmit with RUN_TYPE=RESTART_1 to continue.
#SBATCH --signal=TERM@300
srun --mpi=pmix "$TRIBOFIX" -f mfix.dat "$@" || \
  mpirun -np "${SLURM_NTASKS}" "$TRIBOFIX" -f mfix.dat "$@"
