# Sourced by the MPI benchmarks (dem_mpi_scaling, sippola_mpi_scaling): timed runs of a deck.
#   timed_run NAME RANKS [overrides...]
# copies $deck to $work/NAME/mfix.dat, runs $exe there (RANKS = 0: plainly; else under
# $mpirun -np RANKS) REPEATS times (default 3; each in a fresh copy of the folder, the last one
# kept), and appends "NAME seconds" to $work/times.txt with the fastest wall time: on two shared
# cores a single run varies by 20 % and more (a descheduled MPI peer stalls the other), and the
# minimum is the run least disturbed. A failing run stops the script.
timed_run() {
  local name=$1 ranks=$2
  shift 2
  local best="" repeat
  for ((repeat = 0; repeat < ${REPEATS:-3}; ++repeat)); do
    rm -rf "$work/$name"
    mkdir -p "$work/$name"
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
