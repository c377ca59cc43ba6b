# bench/: benchmarks and speed-vs-error studies (README.md). Each writes its results under
# bench/results/ when run; none is a test and none asserts a speed.
# The top-level CMakeLists.txt adds this folder; the option lives here.
option(TRIBOFIX_BENCH "Build the benchmarks under bench/ (never run by ctest)" ON)
if(NOT TRIBOFIX_BENCH)
  return()
endif()

add_subdirectory(dem_throughput)
add_subdirectory(es_pair_cost)
add_subdirectory(es_throughput)
add_subdirectory(gas_step)
add_subdirectory(decomposition)
add_subdirectory(cfd_dem_split)
add_subdirectory(neighbor_list_build)
