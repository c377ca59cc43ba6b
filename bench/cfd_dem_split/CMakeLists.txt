# cfd_dem_split: where the wall time of a CFD-DEM step goes (fluid, DEM, coupling), README.md.
add_executable(cfd_dem_split main.cpp)
target_link_libraries(cfd_dem_split PRIVATE tribofix_warnings)
set_target_properties(cfd_dem_split PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
add_dependencies(cfd_dem_split tribofix)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH _tribofix_split_bench_dir)
target_compile_definitions(cfd_dem_split PRIVATE TRIBOFIX_BENCH_RESULTS_DIR="${_tribofix_split_bench_dir}/results"
                                                 TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                                 TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 TRIBOFIX_BENCH_BUILD="${CMAKE_BUILD_TYPE}")
