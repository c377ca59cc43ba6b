# model/: the core (input, run control; grid, fluid, parallel and io come with later issues).

file(GLOB TRIBOFIX_KEYWORD_TABLES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/input/keywords/*.cpp")
# geometry/: BC regions (and later the grid), shared by the DEM and the gas solver.
file(GLOB TRIBOFIX_GEOMETRY_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp")
# grid/: the Cartesian staggered grid; fluid/: the gas solver (issue 4).
file(GLOB TRIBOFIX_GRID_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/grid/*.cpp")
file(GLOB TRIBOFIX_FLUID_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fluid/*.cpp")
# parallel/: domain decomposition, halos, particle migration and ghosts, collective HDF5 (issue 7).
file(GLOB TRIBOFIX_PARALLEL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/parallel/*.cpp")

target_sources(tribofix_core PRIVATE
  input/diagnostics.cpp
  input/value.cpp
  input/keyword_registry.cpp
  input/core_keywords.cpp
  input/deck.cpp
  input/arithmetic.cpp
  input/mfix_parser.cpp
  input/validation.cpp
  input/keyword_docs.cpp
  ${TRIBOFIX_KEYWORD_TABLES}
  ${TRIBOFIX_GEOMETRY_SOURCES}
  ${TRIBOFIX_GRID_SOURCES}
  ${TRIBOFIX_FLUID_SOURCES}
  ${TRIBOFIX_PARALLEL_SOURCES}
  run/usr_context.cpp
  run/plugin_builder.cpp
  run/plugin_loader.cpp
  run/module_state.cpp
  run/module_table.cpp
  run/run_log.cpp
  run/restart_file.cpp
  run/collective_restart.cpp
  run/run_loop.cpp
  run/parallel_support.cpp
  run/run_validation.cpp
  run/resource_limits.cpp
  run/usr_plugin_module.cpp
  run/dem_step.cpp
  run/cfd_dem_link.cpp
  run/gas_step.cpp
  run/command_line.cpp
  run/batch.cpp
  run/batch_exec.cpp
)

# Paths and compilers the plugin builder uses to compile a case's usr_* sources at run time.
configure_file(run/build_config.h.in "${CMAKE_BINARY_DIR}/generated/tribofix/build_config.h" @ONLY)

# The gas solver's Krylov vectors are NVECTOR_SERIAL (model/fluid/krylov_solver.h says why).
target_link_libraries(tribofix_core PUBLIC SUNDIALS::nvecserial)
