# Tests: unit/ (GoogleTest on the core library), cli/ (the real executable: --check, overrides,
# the bad-input suite, run control), usr/ (case plugins in C++ and Fortran).
# Labels: "unit", "cli", "usr". Long validations (later issues) get the label "long", which
# scripts/test.sh leaves out unless asked (scripts/test.sh --long).
include(GoogleTest)

file(GLOB TRIBOFIX_UNIT_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp")
add_executable(test_unit ${TRIBOFIX_UNIT_TESTS})
target_link_libraries(test_unit PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
gtest_discover_tests(test_unit PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

file(GLOB TRIBOFIX_CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_executable(test_cli ${TRIBOFIX_CLI_TESTS})
target_link_libraries(test_cli PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
target_include_directories(test_cli PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_cli PRIVATE
  TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
  TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli tribofix)
gtest_discover_tests(test_cli PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

add_subdirectory(usr)
# MPI tests of the decomposition layer (label mpi; mpirun at 1, 2 and 4 ranks).
add_subdirectory(parallel)

# One GoogleTest executable per folder of tests: every .cpp in DIR becomes NAME, labelled LABEL,
# with the tests folder on the include path and the executable's and sources' paths defined (for
# tests that run the real tribofix).
function(tribofix_test_folder name dir label)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp")
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                             TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} tribofix)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# DEM (issue 3), electrostatics (5), gas (4), CFD-DEM runs through the executable; the long
# validations (minutes) of each get the label "long" (scripts/test.sh --long).
tribofix_test_folder(test_des des des)
tribofix_test_folder(test_des_long des/long long)
tribofix_test_folder(test_electrostatics electrostatics electrostatics)
tribofix_test_folder(test_gas gas gas)
tribofix_test_folder(test_cfd_dem cfd_dem cfd_dem)
tribofix_test_folder(test_cfd_dem_long cfd_dem/long long)
# Crash safety (SIGKILL during output, signals, superseded outputs) and input limits (issue 8).
tribofix_test_folder(test_crash crash crash)
tribofix_test_folder(test_crash_long crash/long long)
# The hard-case suite (issue 8 item 3): every case a bounded answer or a clear stop, each run
# under a time limit; in the default suite (about a minute in all).
tribofix_test_folder(test_hard hard hard)
