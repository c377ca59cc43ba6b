#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the whole test suite with ctest.
#   scripts/test.sh              # the default suite (fast: minutes), in build/
#   scripts/test.sh --long       # also the long validations (ctest label "long")
#   scripts/test.sh --sanitize   # the default suite under ASan + UBSan, built in build-asan/
#                                # (gcc, -DTRIBOFIX_SANITIZE=ON: core, executable, tests and the
#                                # case plugins the solver compiles; see docs/robustness.md)
# CI (.ci/run) runs `scripts/test.sh` and then `scripts/test.sh --sanitize`.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

long=0 sanitize=0
for arg in "$@"; do
  case $arg in
    --long) long=1 ;;
    --sanitize) sanitize=1 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "test.sh: unknown argument '$arg' (--long, --sanitize)" >&2; exit 2 ;;
  esac
done

if [ "$sanitize" = 1 ]; then
  export BUILD_DIR=${BUILD_DIR:-$root/build-asan}
  # The benchmarks are no tests: not built here.
  export CMAKE_ARGS="-DTRIBOFIX_SANITIZE=ON -DTRIBOFIX_BENCH=OFF ${CMAKE_ARGS:-}"
  # Leak checking is off (detect_leaks=0): Open MPI and HDF5 keep allocations until exit by
  # design, and LeakSanitizer reports them in every process that calls MPI_Init; TriboFIX's own
  # memory is owned by RAII types. Every other ASan check stays on and aborts (halt_on_error).
  # No strict_string_checks: libgfortran's OPEN passes Fortran strings (not NUL-terminated) to
  # strndup, which that option reports as a heap overflow in every Fortran plugin that opens a file.
  # UBSan: print the stack and abort on the first report (the code is built with
  # -fno-sanitize-recover=undefined, so a report is a failing test).
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:halt_on_error=1:abort_on_error=1:check_initialization_order=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
fi
build_dir=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh"

# Open MPI refuses root without these; tests may start MPI ranks.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

label_args=(-LE long)
[ "$long" = 1 ] && label_args=()
ctest --test-dir "$build_dir" --output-on-failure -j"${JOBS:-2}" "${label_args[@]}"
