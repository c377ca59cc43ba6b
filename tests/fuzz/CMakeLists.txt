# tests/fuzz: libFuzzer targets (-DTRIBOFIX_FUZZ=ON with clang; never part of the normal build).
# scripts/fuzz.sh configures build-fuzz/, builds the target, makes the seed corpus and runs it.
add_executable(tribofix_fuzz_input fuzz_input.cpp)
target_link_libraries(tribofix_fuzz_input PRIVATE tribofix_core tribofix_warnings)
# libFuzzer's main; the core library is already instrumented (fuzzer-no-link, cmake/Sanitizers.cmake).
target_compile_options(tribofix_fuzz_input PRIVATE -fsanitize=fuzzer)
target_link_options(tribofix_fuzz_input PRIVATE -fsanitize=fuzzer)
