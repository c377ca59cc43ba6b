# Sourced by bench/dem_mpi_scaling/run.sh and bench/cross_rank_pairs/run.sh: the settled bed the
# timed runs continue from (RUN_TYPE = 'RESTART_1').
#   settled_bed DIR   leaves BED_RES.h5 (and the run's log and monitor) in DIR and exports
#                     START_FROM=DIR, so that timed_run's runs start from copies of it
# The deck seeds its lattice from the floor with 5 % gaps; the bed falls together, compresses and
# comes to rest: by SETTLE_TIME (default 0.06 s) it holds about 2.2 contacts per particle and its
# kinetic energy has fallen from 2.4E-3 J (at 0.035 s) to 4E-5 J. Timed before it settled, the
# substeps would time a lattice in free fall (no contact at all for the first 20 ms when it was
# seeded 2 mm above the floor, as this bench did before). Settling takes about 2 minutes at
# 2 ranks; SETTLED_BED=DIR reuses the folder of an earlier settle (it must hold BED_RES.h5 of
# this deck at SETTLE_TIME).
settle_time="${SETTLE_TIME:-0.06}"
settled_bed() {
  local dir=$1
  if [ -n "${SETTLED_BED:-}" ]; then
    [ -f "$SETTLED_BED/BED_RES.h5" ] || { echo "SETTLED_BED=$SETTLED_BED holds no BED_RES.h5" >&2; return 1; }
    cp -r "$SETTLED_BED"/. "$dir/"
    export START_FROM="$dir"
    return 0
  fi
  mkdir -p "$dir"
  cp "$deck" "$dir/mfix.dat"
  echo "settling the bed to t = $settle_time s (2 ranks, METIS) in $dir"
  (cd "$dir" && "$mpirun" --allow-run-as-root --oversubscribe -np 2 "$exe" -f mfix.dat DOMAIN_DECOMPOSITION=METIS \
     "TSTOP=$settle_time" "RES_DT=$settle_time" > settle_output.txt 2>&1)
  export START_FROM="$dir"
}
# The end time of a run continuing from the settled bed for SECONDS more.
after_settling() { /usr/bin/python3 -c "import sys; print(f'{float(sys.argv[1]) + float(sys.argv[2]):.6E}')" "$settle_time" "$1"; }
