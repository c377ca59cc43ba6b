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
tribofix_mpi_test(test_gas_slabs)
tribofix_mpi_test(test_restart_io)
tribofix_mpi_test(test_partition_weights)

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

# A GoogleTest program (test_<name>.cpp, helpers in run_support.h) that starts the real
# executable itself, serially and under mpirun: one ctest entry parallel.<name>.<group> per
# GROUP=FILTER argument (FILTER: the --gtest_filter of that group).
function(tribofix_executable_mpi_test name)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE tribofix_core GTest::gtest_main tribofix_warnings)
  target_compile_definitions(test_${name} PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                                  TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  TRIBOFIX_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(test_${name} tribofix)
  foreach(entry IN LISTS ARGN)
    string(FIND "${entry}" "=" at)
    string(SUBSTRING "${entry}" 0 ${at} group)
    math(EXPR from "${at} + 1")
    string(SUBSTRING "${entry}" ${from} -1 filter)
    add_test(NAME parallel.${name}.${group} COMMAND test_${name} --gtest_filter=${filter})
    set_tests_properties(parallel.${name}.${group} PROPERTIES
      LABELS mpi PROCESSORS 4 RESOURCE_LOCK mpi TIMEOUT 900)
  endforeach()
endfunction()

# The parallel DEM (tests/parallel/cases/dem_pour): serial against mpirun -np 1, 2, 4 on slabs,
# blocks and METIS; collective restarts continued 2 -> 1, 2 -> 4 and 1 -> 2; collective snapshots;
# the METIS re-balance; an outlet; refusals.
tribofix_executable_mpi_test(dem_mpi
  "Pour=Layouts/DemMpiPour.*" "Monitor=DemMpi.*Monitor*" "Restart=DemMpi.*Restart*"
  "Snapshots=DemMpi.*Snapshots*" "LoadBalance=DemMpi.*LoadBalance*" "Outlet=DemMpi.*Outlet*"
  "Unsupported=DemMpi.*Unsupported*")

# The charged DEM (electrostatics + tribocharging, tests/parallel/cases/charged_bed): serial
# against mpirun -np 1, 2, 4 (slabs, blocks, METIS) for COULOMB, DIPOLE and DIPOLE_LR; a 2 -> 1
# rank restart; neutral particles stay neutral.
tribofix_executable_mpi_test(es_mpi
  "Models=Models/EsMpi.*" "Restart=EsMpiRestart.*" "Neutral=EsMpiNeutral.*" "Unsupported=EsMpiUnsupported.*")

# CFD-DEM on several ranks (tests/parallel/cases/fluid_bed, the gas in slabs or replicated): serial against
# mpirun -np 1, 2 (slabs, METIS, replicated gas) and 4; GARG_2012 and SQUARE_DPVM at 2 ranks; a 2 -> 1 rank
# restart; an overpacked cell stops every rank; a pure-CFD case runs in slabs at 2 and 4 ranks.
tribofix_executable_mpi_test(cfd_dem_mpi
  "Bed=Layouts/CfdDemMpiBed.*" "Schemes=Schemes/CfdDemMpiScheme.*" "Restart=CfdDemMpi.Restart*"
  "Stops=CfdDemMpi.Overpacked*" "PureCfd=CfdDemMpi.PureCfd*")
