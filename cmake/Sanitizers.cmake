# The two robustness builds (docs/robustness.md), both off by default and each in its own build
# folder; included from the top-level CMakeLists.txt after the options.
#
# TRIBOFIX_SANITIZE (scripts/test.sh --sanitize, build-asan/): everything CMake compiles and links
#   -- the core, the executable, the tests, the benchmarks, the Fortran usr module -- and the case
#   plugins the solver compiles at run time (TRIBOFIX_PLUGIN_FLAGS -> build_config.h ->
#   model/run/plugin_builder.cpp) get AddressSanitizer + UndefinedBehaviorSanitizer. UB aborts
#   (-fno-sanitize-recover) so that ctest sees it as a failure instead of a line on stderr.
# TRIBOFIX_FUZZ (scripts/fuzz.sh, build-fuzz/, clang): the core is instrumented for libFuzzer's
#   coverage (fuzzer-no-link) with ASan + UBSan; tests/fuzz/ adds the fuzz targets, linked with
#   -fsanitize=fuzzer (libFuzzer's main).

# What case plugins add to their compile and link lines ("" = nothing): a sanitized solver loads
# sanitized plugins, so a bug in a hook is reported like one in the solver.
set(TRIBOFIX_PLUGIN_FLAGS "")

if(TRIBOFIX_SANITIZE AND TRIBOFIX_FUZZ)
  message(FATAL_ERROR "TRIBOFIX_SANITIZE and TRIBOFIX_FUZZ are separate builds (build-asan/, build-fuzz/); "
                      "turn one off.")
endif()

if(TRIBOFIX_SANITIZE)
  set(_tfx_sanitize -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # -g1: line tables for the reports' stack traces, little build time.
  add_compile_options(${_tfx_sanitize} -g1)
  add_link_options(-fsanitize=address,undefined)
  list(JOIN _tfx_sanitize " " TRIBOFIX_PLUGIN_FLAGS)
  message(STATUS "TRIBOFIX_SANITIZE: ASan + UBSan on every target and on case plugins (${TRIBOFIX_PLUGIN_FLAGS})")
endif()

if(TRIBOFIX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TRIBOFIX_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (scripts/fuzz.sh does).")
  endif()
  # Coverage instrumentation for libFuzzer in every object; only the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  message(STATUS "TRIBOFIX_FUZZ: fuzz targets in tests/fuzz (scripts/fuzz.sh)")
endif()
