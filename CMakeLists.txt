cmake_minimum_required(VERSION 3.25)

# Fortran is optional (case plugins in Fortran need it): C and C++ are declared here, Fortran is
# enabled below when a compiler exists, with a clear message when it does not.
project(TriboFIX VERSION 0.1.0
        DESCRIPTION "CFD-DEM with tribocharging and electrostatics, MFIX-compatible input"
        LANGUAGES C CXX)

include(CheckLanguage)
option(TRIBOFIX_FORTRAN "Build the Fortran usr module (needs gfortran)" ON)
option(TRIBOFIX_TESTS "Build the test suite" ON)
option(TRIBOFIX_NATIVE "Compile with -march=native (benchmarks; binaries then do not move between CPUs)" OFF)
# Robustness builds, each in its own folder (cmake/Sanitizers.cmake): ASan + UBSan on everything
# including case plugins (scripts/test.sh --sanitize), and the libFuzzer targets (scripts/fuzz.sh).
option(TRIBOFIX_SANITIZE "Build with -fsanitize=address,undefined (core, executable, tests, case plugins)" OFF)
option(TRIBOFIX_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

set(TRIBOFIX_HAVE_FORTRAN OFF)
if(TRIBOFIX_FORTRAN)
  check_language(Fortran)
  if(CMAKE_Fortran_COMPILER)
    enable_language(Fortran)
    set(TRIBOFIX_HAVE_FORTRAN ON)
  else()
    message(STATUS "No Fortran compiler found: Fortran usr hooks and their tests are disabled "
                   "(apt-get install gfortran, then reconfigure).")
  endif()
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Sanitizers)

# ---- dependencies (Debian 12 packages; scripts/setup.sh installs them) ----
find_package(MPI REQUIRED COMPONENTS C CXX)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C HL)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "HDF5 found at ${HDF5_INCLUDE_DIRS} is serial; TriboFIX needs parallel HDF5 "
                      "(apt-get install libhdf5-openmpi-dev).")
endif()
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS nvecserial nvecparallel sunlinsolpcg sunlinsolspgmr sunlinsolspbcgs)
find_package(METIS REQUIRED)
if(TRIBOFIX_TESTS)
  find_package(GTest REQUIRED)
endif()

add_library(tribofix_warnings INTERFACE)
target_compile_options(tribofix_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
# GCC 12 reports -Wrestrict inside libstdc++'s std::string operator+ at -O2 (GCC bug 105329, a
# false positive fixed in GCC 13); keep every other warning.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(tribofix_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
endif()
if(TRIBOFIX_NATIVE)
  target_compile_options(tribofix_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()

# Where case plugins find the usr headers and the Fortran module (build tree and install tree).
set(TRIBOFIX_FORTRAN_MODULE_DIR "${CMAKE_BINARY_DIR}/fortran_modules")

# ---- the core library and the executable ----
add_library(tribofix_core SHARED)
target_include_directories(tribofix_core PUBLIC
  "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(tribofix_core
  PUBLIC MPI::MPI_CXX HDF5::HDF5 ${CMAKE_DL_LIBS}
         SUNDIALS::nvecserial SUNDIALS::nvecparallel SUNDIALS::sunlinsolpcg SUNDIALS::sunlinsolspgmr SUNDIALS::sunlinsolspbcgs
         METIS::METIS
  PRIVATE tribofix_warnings)
set_target_properties(tribofix_core PROPERTIES OUTPUT_NAME tribofix)
# OMPI_SKIP_MPICXX: only the C API of MPI is used; its deprecated C++ bindings warn.
target_compile_definitions(tribofix_core PUBLIC TRIBOFIX_VERSION="${PROJECT_VERSION}" OMPI_SKIP_MPICXX=1)

add_subdirectory(usr)
add_subdirectory(model)
add_subdirectory(des)
add_subdirectory(electrostatics)

add_executable(tribofix model/run/main.cpp)
target_link_libraries(tribofix PRIVATE tribofix_core tribofix_warnings)

# docs/keywords.md is generated from the registry; `cmake --build build --target docs` refreshes
# it and the test registry_docs_fresh fails when the committed file is stale.
add_custom_target(docs
  COMMAND tribofix --keywords --format markdown --output "${CMAKE_CURRENT_SOURCE_DIR}/docs/keywords.md"
  DEPENDS tribofix
  COMMENT "Generating docs/keywords.md from the keyword registry")

if(TRIBOFIX_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRIBOFIX_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(bench)

message(STATUS "TriboFIX ${PROJECT_VERSION}: ${CMAKE_BUILD_TYPE}, Fortran hooks ${TRIBOFIX_HAVE_FORTRAN}, "
               "HDF5 ${HDF5_VERSION} (parallel), SUNDIALS ${SUNDIALS_VERSION}, METIS ${METIS_VERSION}")
