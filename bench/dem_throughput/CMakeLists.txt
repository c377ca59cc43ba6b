# dem_throughput: particle-steps per second per core of the DEM step (README.md).
add_executable(dem_throughput main.cpp packing.cpp dem_loop.cpp)
target_link_libraries(dem_throughput PRIVATE tribofix_core tribofix_warnings)
# Set here rather than inherited: bench/attach.cmake may add this folder before the top-level
# file sets CMAKE_CXX_STANDARD.
set_target_properties(dem_throughput PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# What the results files record about the build (TRIBOFIX_NATIVE adds -march=native through
# tribofix_warnings, to this target and to the core library alike).
string(TOUPPER "${CMAKE_BUILD_TYPE}" _tribofix_bench_config)
set(_tribofix_bench_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_tribofix_bench_config}}")
if(TRIBOFIX_NATIVE)
  string(APPEND _tribofix_bench_flags " -march=native")
endif()
string(STRIP "${_tribofix_bench_flags}" _tribofix_bench_flags)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH _tribofix_bench_dir)
target_compile_definitions(dem_throughput PRIVATE
  TRIBOFIX_BENCH_RESULTS_DIR="${_tribofix_bench_dir}/results"
  TRIBOFIX_BENCH_FLAGS="${CMAKE_BUILD_TYPE}: ${_tribofix_bench_flags}")
