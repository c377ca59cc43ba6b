# Sourced by the MPI benchmarks (dem_mpi_scaling, sippola_mpi_scaling): one timed run of a deck.
#   timed_run NAME RANKS [overrides...]
# copies $deck to $work/NAME/mfix.dat, runs $exe there (RANKS = 0: plainly; else under
# $mpirun -np RANKS), appends "NAME seconds" to $work/times.txt. A failing run stops the script.
timed_run() {
  local name=$1 ranks=$2
  shift 2
  mkdir -p "$work/$name"
  cp "$deck" "$work/$name/mfix.dat"
  local start end
  start=$(date +%s.%N)
  if [ "$ranks" = 0 ]; then
    (cd "$work/$name" && "$exe" -f mfix.dat "$@" > output.txt 2>&1)
  else
    (cd "$work/$name" && "$mpirun" --allow-run-as-root --oversubscribe -np "$ranks" "$exe" -f mfix.dat "$@" \
       > output.txt 2>&1)
  fi
  end=$(date +%s.%N)
  echo "$name $(echo "$end - $start" | bc)" >> "$work/times.txt"
  echo "$name: $(echo "$end - $start" | bc) s"
}
