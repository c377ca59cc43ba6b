# es_pair_cost: cost per pair evaluation and error of the electrostatic pair forces (README.md).
add_executable(es_pair_cost main.cpp)
target_link_libraries(es_pair_cost PRIVATE tribofix_core tribofix_warnings)
# Set here rather than inherited: bench/attach.cmake may add this folder before the top-level
# file sets CMAKE_CXX_STANDARD.
set_target_properties(es_pair_cost PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _es_pair_cost_config)
set(_es_pair_cost_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_es_pair_cost_config}}")
if(TRIBOFIX_NATIVE)
  string(APPEND _es_pair_cost_flags " -march=native")
endif()
string(STRIP "${_es_pair_cost_flags}" _es_pair_cost_flags)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH _es_pair_cost_bench_dir)
target_compile_definitions(es_pair_cost PRIVATE
  TRIBOFIX_BENCH_RESULTS_DIR="${_es_pair_cost_bench_dir}/results"
  TRIBOFIX_BENCH_FLAGS="${CMAKE_BUILD_TYPE}: ${_es_pair_cost_flags}")
