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
target_compile_definitions(test_cli PRIVATE
  TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
  TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli tribofix)
gtest_discover_tests(test_cli PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

add_subdirectory(usr)

# DEM tests: tests/des/*.cpp (fast, label "des") and tests/des/long/*.cpp (validations that take
# minutes, label "long": scripts/test.sh --long).
file(GLOB TRIBOFIX_DES_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/des/*.cpp")
if(TRIBOFIX_DES_TESTS)
  add_executable(test_des ${TRIBOFIX_DES_TESTS})
  target_link_libraries(test_des PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
  target_include_directories(test_des PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_des PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                              TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_des tribofix)
  gtest_discover_tests(test_des PROPERTIES LABELS des DISCOVERY_TIMEOUT 60)
endif()
file(GLOB TRIBOFIX_DES_LONG_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/des/long/*.cpp")
if(TRIBOFIX_DES_LONG_TESTS)
  add_executable(test_des_long ${TRIBOFIX_DES_LONG_TESTS})
  target_link_libraries(test_des_long PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
  target_include_directories(test_des_long PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(test_des_long PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
endif()

# Electrostatics tests: tests/electrostatics/*.cpp (label "electrostatics").
file(GLOB TRIBOFIX_ES_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/electrostatics/*.cpp")
if(TRIBOFIX_ES_TESTS)
  add_executable(test_electrostatics ${TRIBOFIX_ES_TESTS})
  target_link_libraries(test_electrostatics PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
  target_include_directories(test_electrostatics PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_electrostatics PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                                         TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_electrostatics tribofix)
  gtest_discover_tests(test_electrostatics PROPERTIES LABELS electrostatics DISCOVERY_TIMEOUT 60)
endif()

# Gas solver tests: tests/gas/*.cpp (label "gas"; issue 4).
file(GLOB TRIBOFIX_GAS_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/gas/*.cpp")
if(TRIBOFIX_GAS_TESTS)
  add_executable(test_gas ${TRIBOFIX_GAS_TESTS})
  target_link_libraries(test_gas PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
  target_include_directories(test_gas PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_gas PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                              TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_gas tribofix)
  gtest_discover_tests(test_gas PROPERTIES LABELS gas DISCOVERY_TIMEOUT 60)
endif()

# CFD-DEM runs through the executable (gas + DEM + coupling): tests/cfd_dem/*.cpp (label "cfd_dem";
# the long ones in tests/cfd_dem/long, label "long").
file(GLOB TRIBOFIX_CFD_DEM_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cfd_dem/*.cpp")
if(TRIBOFIX_CFD_DEM_TESTS)
  add_executable(test_cfd_dem ${TRIBOFIX_CFD_DEM_TESTS})
  target_link_libraries(test_cfd_dem PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
  target_include_directories(test_cfd_dem PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_cfd_dem PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                                  TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cfd_dem tribofix)
  gtest_discover_tests(test_cfd_dem PROPERTIES LABELS cfd_dem DISCOVERY_TIMEOUT 60)
endif()
file(GLOB TRIBOFIX_CFD_DEM_LONG_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cfd_dem/long/*.cpp")
if(TRIBOFIX_CFD_DEM_LONG_TESTS)
  add_executable(test_cfd_dem_long ${TRIBOFIX_CFD_DEM_LONG_TESTS})
  target_link_libraries(test_cfd_dem_long PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
  target_include_directories(test_cfd_dem_long PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_cfd_dem_long PRIVATE TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
                                                       TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cfd_dem_long tribofix)
  gtest_discover_tests(test_cfd_dem_long PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
endif()
