# Sourced by the MPI benchmarks (dem_mpi_scaling, sippola_mpi_scaling): timed runs of a deck.
#   timed_run NAME RANKS [overrides...]
# copies $deck to $work/NAME/mfix.dat, runs $exe there (RANKS = 0: plainly; else under
# $mpirun -np RANKS) REPEATS times (default 3; each in a fresh copy of the folder, the last one
# kept), and appends "NAME seconds" to $work/times.txt with the fastest wall time: on two shared
# cores a single run varies by 20 % and more (a descheduled MPI peer stalls the other), and the
# minimum is the run least disturbed. A failing run stops the script.
# START_FROM=DIR: the run folder first gets a copy of DIR's files (a restart to continue with
# RUN_TYPE=RESTART_1; each run continues from its own copy, so none sees another's writes).
timed_run() {
  local name=$1 ranks=$2
  shift 2
  local best="" repeat
  for ((repeat = 0; repeat < ${REPEATS:-3}; ++repeat)); do
    rm -rf "$work/$name"
    mkdir -p "$work/$name"
    [ -n "${START_FROM:-}" ] && cp -r "$START_FROM"/. "$work/$name/"
    cp "$deck" "$work/$name/mfix.dat"
    local start end seconds
    start=$(date +%s.%N)
    if [ "$ranks" = 0 ]; then
      (cd "$work/$name" && "$exe" -f mfix.dat "$@" > output.txt 2>&1)
    else
      (cd "$work/$name" && "$mpirun" --allow-run-as-root --oversubscribe -np "$ranks" "$exe" -f mfix.dat "$@" \
         > output.txt 2>&1)
    fi
    end=$(date +%s.%N)
    seconds=$(echo "$end - $start" | bc)
    if [ -z "$best" ] || [ "$(echo "$seconds < $best" | bc)" = 1 ]; then best=$seconds; fi
  done
  echo "$name $best" >> "$work/times.txt"
  echo "$name: $best s (fastest of ${REPEATS:-3})"
}
