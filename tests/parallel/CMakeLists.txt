# MPI tests of the decomposition layer (model/parallel, docs/parallel.md): one GoogleTest
# executable per test program with an MPI-aware main (mpi_test_main.cpp: a failure on any rank
# fails the run), each registered as  mpirun --allow-run-as-root --oversubscribe -np N <exe>
# for N = 1, 2, 4, label "mpi". RESOURCE_LOCK keeps ctest -j from starting several MPI runs on
# the two cores at once.
add_library(tribofix_mpi_test_main STATIC mpi_test_main.cpp)
target_link_libraries(tribofix_mpi_test_main PUBLIC tribofix_core GTest::gtest PRIVATE tribofix_warnings)
target_include_directories(tribofix_mpi_test_main PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")

set(TRIBOFIX_MPIRUN "${MPIEXEC_EXECUTABLE}" --allow-run-as-root --oversubscribe)

# tribofix_mpi_test(NAME [ARGS ...]): NAME.cpp, run at 1, 2 and 4 ranks.
function(tribofix_mpi_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tribofix_mpi_test_main tribofix_warnings)
  foreach(ranks 1 2 4)
    add_test(NAME parallel.${name}.np${ranks}
             COMMAND ${TRIBOFIX_MPIRUN} -np ${ranks} $<TARGET_FILE:${name}> ${ARGN})
    set_tests_properties(parallel.${name}.np${ranks} PROPERTIES
      LABELS mpi PROCESSORS ${ranks} RESOURCE_LOCK mpi TIMEOUT 120)
  endforeach()
endfunction()

tribofix_mpi_test(test_decomposition)
tribofix_mpi_test(test_halo)
tribofix_mpi_test(test_particles)
tribofix_mpi_test(test_particle_io)
tribofix_mpi_test(test_replicated_grid)

# N -> M restart: a file written by 2 ranks, read at 1 and at 4 ranks (separate mpirun runs; the
# fixture orders them and ctest -R of a reader pulls the writer in).
set(_pio_file "${CMAKE_CURRENT_BINARY_DIR}/particles_written_np2.h5")
add_test(NAME parallel.particle_io.write_np2
         COMMAND ${TRIBOFIX_MPIRUN} -np 2 $<TARGET_FILE:test_particle_io>
                 --gtest_filter=ParallelParticleIoAcrossRuns.Write --write=${_pio_file})
set_tests_properties(parallel.particle_io.write_np2 PROPERTIES
  LABELS mpi PROCESSORS 2 RESOURCE_LOCK mpi TIMEOUT 120 FIXTURES_SETUP pio_np2_file)
foreach(ranks 1 4)
  add_test(NAME parallel.particle_io.read_np2_file_np${ranks}
           COMMAND ${TRIBOFIX_MPIRUN} -np ${ranks} $<TARGET_FILE:test_particle_io>
                   --gtest_filter=ParallelParticleIoAcrossRuns.Read --read=${_pio_file})
  set_tests_properties(parallel.particle_io.read_np2_file_np${ranks} PROPERTIES
    LABELS mpi PROCESSORS ${ranks} RESOURCE_LOCK mpi TIMEOUT 120 FIXTURES_REQUIRED pio_np2_file)
endforeach()

# The parallel DEM through the real executable (tests/parallel/cases/dem_pour): serial against
# mpirun -np 1, 2, 4 on slabs, blocks and METIS; a 2 -> 1 rank restart; the METIS re-balance;
# refusals. A plain
# GoogleTest program that starts the runs itself (one ctest entry per group of tests).
add_executable(test_dem_mpi test_dem_mpi.cpp)
target_link_libraries(test_dem_mpi PRIVATE tribofix_core GTest::gtest_main tribofix_warnings)
target_compile_definitions(test_dem_mpi PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                                TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                TRIBOFIX_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_dem_mpi tribofix)
foreach(group Pour Monitor Restart Snapshots LoadBalance Outlet Unsupported)
  if(group STREQUAL "Pour")
    set(_filter "Layouts/DemMpiPour.*")
  else()
    set(_filter "DemMpi.*${group}*")
  endif()
  add_test(NAME parallel.dem_mpi.${group} COMMAND test_dem_mpi --gtest_filter=${_filter})
  set_tests_properties(parallel.dem_mpi.${group} PROPERTIES
    LABELS mpi PROCESSORS 4 RESOURCE_LOCK mpi TIMEOUT 900)
endforeach()

# The charged DEM (electrostatics + tribocharging) through the real executable
# (tests/parallel/cases/charged_bed): serial against mpirun -np 1, 2, 4 (slabs, blocks, METIS)
# for COULOMB, DIPOLE and DIPOLE_LR; a 2 -> 1 rank restart; neutral particles stay neutral.
add_executable(test_es_mpi test_es_mpi.cpp)
target_link_libraries(test_es_mpi PRIVATE tribofix_core GTest::gtest_main tribofix_warnings)
target_compile_definitions(test_es_mpi PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                               TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               TRIBOFIX_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_es_mpi tribofix)
foreach(group Models Restart Neutral Unsupported)
  if(group STREQUAL "Models")
    set(_filter "Models/EsMpi.*")
  else()
    set(_filter "EsMpi${group}.*")
  endif()
  add_test(NAME parallel.es_mpi.${group} COMMAND test_es_mpi --gtest_filter=${_filter})
  set_tests_properties(parallel.es_mpi.${group} PROPERTIES
    LABELS mpi PROCESSORS 4 RESOURCE_LOCK mpi TIMEOUT 900)
endforeach()

# CFD-DEM on several ranks (tests/parallel/cases/fluid_bed, the gas replicated): serial against
# mpirun -np 1, 2 (slabs, METIS) and 4; GARG_2012 and SQUARE_DPVM at 2 ranks; a 2 -> 1 rank restart; an overpacked cell and a pure-CFD
# case stop every rank. Like test_dem_mpi, a plain GoogleTest program that starts the runs.
add_executable(test_cfd_dem_mpi test_cfd_dem_mpi.cpp)
target_link_libraries(test_cfd_dem_mpi PRIVATE tribofix_core GTest::gtest_main tribofix_warnings)
target_compile_definitions(test_cfd_dem_mpi PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                                    TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    TRIBOFIX_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_cfd_dem_mpi tribofix)
foreach(group Bed Schemes Restart Stops)
  if(group STREQUAL "Bed")
    set(_filter "Layouts/CfdDemMpiBed.*")
  elseif(group STREQUAL "Schemes")
    set(_filter "Schemes/CfdDemMpiScheme.*")
  elseif(group STREQUAL "Restart")
    set(_filter "CfdDemMpi.Restart*")
  else()
    set(_filter "CfdDemMpi.Overpacked*:CfdDemMpi.PureCfd*")
  endif()
  add_test(NAME parallel.cfd_dem_mpi.${group} COMMAND test_cfd_dem_mpi --gtest_filter=${_filter})
  set_tests_properties(parallel.cfd_dem_mpi.${group} PROPERTIES
    LABELS mpi PROCESSORS 4 RESOURCE_LOCK mpi TIMEOUT 900)
endforeach()
