# decomposition: load imbalance of Cartesian blocks vs METIS on a settled bed (README.md).
add_executable(decomposition main.cpp)
target_link_libraries(decomposition PRIVATE tribofix_core tribofix_warnings)
set_target_properties(decomposition PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH _decomposition_bench_dir)
target_compile_definitions(decomposition PRIVATE TRIBOFIX_BENCH_RESULTS_DIR="${_decomposition_bench_dir}/results")
