#!/usr/bin/env bash
# Builds and runs the libFuzzer target of the mfix.dat input path (tests/fuzz/fuzz_input.cpp:
# parser, overrides, keyword checks, cross-keyword validators -- what `tribofix --check` does).
#   scripts/fuzz.sh                 # 100000 executions (the default)
#   scripts/fuzz.sh --runs 1000000  # N executions
#   scripts/fuzz.sh --time 600      # S seconds
#   scripts/fuzz.sh --jobs 2 ...    # J fuzzing processes in parallel (libFuzzer -fork)
#   scripts/fuzz.sh --replay FILE.. # run the target once on each FILE (a crash to reproduce)
#   scripts/fuzz.sh ... -- -max_len=4096   # anything after -- goes to libFuzzer
# Builds in build-fuzz/ with clang (-DTRIBOFIX_FUZZ=ON, ASan + UBSan + libFuzzer), nothing else.
# Seed corpus: tutorials/*/mfix.dat, tests/usr/*/mfix.dat and tests/input/bad/* (a bad file's
# "! args:" line becomes its overrides). New inputs the fuzzer finds go to build-fuzz/corpus/ and
# are reused by the next run; a crash is written to build-fuzz/artifacts/ and the script exits 1.
# Exit 0: the runs finished without a crash, a sanitizer report, a leak or a timeout.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build-fuzz}

runs=100000 seconds= jobs=1 replay=()
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --runs) runs=$2; seconds=; shift 2 ;;
    --time) seconds=$2; runs=; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --replay) shift; while [ $# -gt 0 ] && [ "$1" != "--" ]; do replay+=("$1"); shift; done ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (--runs N | --time S, --jobs J, --replay FILE..., -- ARGS)" >&2; exit 2 ;;
  esac
done

for tool in clang clang++; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (apt-get install clang)" >&2; exit 1; }
done
# The packages of the normal build (MPI, HDF5, SUNDIALS, ...), without building build/.
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DTRIBOFIX_FUZZ=ON -DTRIBOFIX_TESTS=OFF -DTRIBOFIX_BENCH=OFF -DTRIBOFIX_FORTRAN=OFF
fi
cmake --build "$build_dir" -j"${JOBS:-2}" --target tribofix_fuzz_input
fuzzer=$build_dir/tests/fuzz/tribofix_fuzz_input

# Leaks are real here (no MPI_Init, no HDF5 in this path): LeakSanitizer stays on.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

if [ ${#replay[@]} -gt 0 ]; then
  exec "$fuzzer" "${extra[@]}" "${replay[@]}"
fi

# Seeds, made fresh every run from the files they come from.
seeds=$build_dir/seeds
rm -rf "$seeds"
mkdir -p "$seeds" "$build_dir/corpus" "$build_dir/artifacts"
n=0
for f in "$root"/tutorials/*/mfix.dat "$root"/tests/usr/*/mfix.dat "$root"/tests/input/bad/*.dat "$root"/tests/input/bad/*.mfx; do
  [ -f "$f" ] || continue
  n=$((n + 1))
  out=$seeds/$(basename "$(dirname "$f")")__$(basename "$f")
  cp "$f" "$out"
  # "! args: K=V K2=V2" -> the overrides after 0x01 bytes (the target's input format).
  args=$(sed -n 's/^! args: *//p' "$f")
  for a in $args; do printf '\001%s' "$a" >> "$out"; done
done

# The dictionary: syntax tokens + every implemented keyword and TriboFIX extension.
dict=$build_dir/mfix.dict
cp "$root/tests/fuzz/mfix.dict" "$dict"
sed -n 's/^| `\([A-Z0-9_]*\)` |.*| \(implemented\|TriboFIX extension\) |.*/"\1"/p' "$root/docs/keywords.md" >> "$dict"

limit=(-runs="$runs")
[ -n "$seconds" ] && limit=(-max_total_time="$seconds")
parallel=()
[ "$jobs" -gt 1 ] && parallel=(-fork="$jobs" -ignore_crashes=0)
echo "fuzz.sh: $n seed files, $(grep -c '^"' "$dict") dictionary entries, ${runs:+$runs runs}${seconds:+$seconds s}"
# Every run starts in an empty folder: the target must write nothing (checked after the run).
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
start=$(date +%s)
status=0
"$fuzzer" "${limit[@]}" "${parallel[@]}" -dict="$dict" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
  -print_final_stats=1 -artifact_prefix="$build_dir/artifacts/" "${extra[@]}" \
  "$build_dir/corpus" "$seeds" || status=$?
echo "fuzz.sh: $(( $(date +%s) - start )) s, exit $status"
leftovers=$(find . -mindepth 1 ! -name 'fuzz-*.log' | head -5)
if [ -n "$leftovers" ]; then
  echo "fuzz.sh: the target wrote files: $leftovers" >&2
  status=1
fi
exit $status
