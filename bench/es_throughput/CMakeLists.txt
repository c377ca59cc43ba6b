# es_throughput: cost and error of the electrostatic force models on the DEM benchmark bed (README.md).
add_executable(es_throughput main.cpp ../dem_throughput/packing.cpp)
target_link_libraries(es_throughput PRIVATE tribofix_core tribofix_warnings)
set_target_properties(es_throughput PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH _es_throughput_bench_dir)
target_compile_definitions(es_throughput PRIVATE TRIBOFIX_BENCH_RESULTS_DIR="${_es_throughput_bench_dir}/results")
