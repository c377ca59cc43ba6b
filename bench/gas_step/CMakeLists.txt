# gas_step: wall time per fluid time step of the gas solver against the grid size (README.md).
add_executable(gas_step main.cpp)
target_link_libraries(gas_step PRIVATE tribofix_core tribofix_warnings)
set_target_properties(gas_step PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH _tribofix_gas_bench_dir)
target_compile_definitions(gas_step PRIVATE TRIBOFIX_BENCH_RESULTS_DIR="${_tribofix_gas_bench_dir}/results"
                                            TRIBOFIX_BENCH_BUILD="${CMAKE_BUILD_TYPE}")
