# usr/: the user-hook ABI (tribofix_usr.h), the Fortran mirror module and the plugin ABI stamp.
#
# Case plugins are compiled at run time by model/run/plugin_builder.cpp, not by CMake. This file
# builds what that compiler run needs (the Fortran module + its static library) and hands the
# paths to model/run/build_config.h.in through the variables set with PARENT_SCOPE below (usr/ is
# added before model/, so model/'s configure_file sees them).

# Modules (electrostatics/) and tests that are written only against the usr API link this: it
# carries the include path under which "usr/tribofix_usr.h" resolves.
add_library(tribofix_usr_api INTERFACE)
target_include_directories(tribofix_usr_api INTERFACE "${PROJECT_SOURCE_DIR}")

# Defaults when there is no Fortran: the builder then refuses usr_*.f90 with a clear message.
set(TRIBOFIX_USR_FORTRAN_COMPILER "")
set(TRIBOFIX_USR_FORTRAN_LIBRARY "")
set(TRIBOFIX_USR_FORTRAN_LINK_FLAGS "")

if(TRIBOFIX_HAVE_FORTRAN)
  add_library(tribofix_usr_fortran STATIC tribofix_usr.f90)
  # The output directory is a generator expression so that multi-config generators do not append
  # a per-config subfolder: build_config.h must know the exact path of the archive.
  set(_tfx_usr_lib_dir "${CMAKE_BINARY_DIR}/usr")
  set_target_properties(tribofix_usr_fortran PROPERTIES
    POSITION_INDEPENDENT_CODE ON   # linked into case plugins, which are shared objects
    Fortran_MODULE_DIRECTORY "${TRIBOFIX_FORTRAN_MODULE_DIR}"
    ARCHIVE_OUTPUT_DIRECTORY "$<1:${_tfx_usr_lib_dir}>"
    OUTPUT_NAME tribofix_usr_fortran)
  target_compile_options(tribofix_usr_fortran PRIVATE
    $<$<Fortran_COMPILER_ID:GNU>:-Wall -Wextra -std=f2018>)
  target_include_directories(tribofix_usr_fortran INTERFACE "${TRIBOFIX_FORTRAN_MODULE_DIR}")

  # The solver compiles Fortran plugins against this archive and module at run time, so building
  # the solver must build them too (nothing links the archive at build time).
  add_dependencies(tribofix_core tribofix_usr_fortran)

  # The gfortran runtime a C++-linked plugin needs: the Fortran implicit libraries the C++ driver
  # does not add by itself (on Debian 12: -lgfortran -lquadmath).
  set(_tfx_flags "")
  foreach(_dir IN LISTS CMAKE_Fortran_IMPLICIT_LINK_DIRECTORIES)
    if(NOT _dir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
      list(APPEND _tfx_flags "-L${_dir}")
    endif()
  endforeach()
  foreach(_lib IN LISTS CMAKE_Fortran_IMPLICIT_LINK_LIBRARIES)
    if(_lib IN_LIST CMAKE_CXX_IMPLICIT_LINK_LIBRARIES)
      continue()
    endif()
    if(IS_ABSOLUTE "${_lib}" OR _lib MATCHES "^-")
      set(_flag "${_lib}")
    else()
      set(_flag "-l${_lib}")
    endif()
    if(NOT _flag IN_LIST _tfx_flags)
      list(APPEND _tfx_flags "${_flag}")
    endif()
  endforeach()
  list(JOIN _tfx_flags " " _tfx_flags)

  set(TRIBOFIX_USR_FORTRAN_COMPILER "${CMAKE_Fortran_COMPILER}")
  set(TRIBOFIX_USR_FORTRAN_LIBRARY
      "${_tfx_usr_lib_dir}/${CMAKE_STATIC_LIBRARY_PREFIX}tribofix_usr_fortran${CMAKE_STATIC_LIBRARY_SUFFIX}")
  set(TRIBOFIX_USR_FORTRAN_LINK_FLAGS "${_tfx_flags}")
endif()

set(TRIBOFIX_USR_FORTRAN_COMPILER "${TRIBOFIX_USR_FORTRAN_COMPILER}" PARENT_SCOPE)
set(TRIBOFIX_USR_FORTRAN_LIBRARY "${TRIBOFIX_USR_FORTRAN_LIBRARY}" PARENT_SCOPE)
set(TRIBOFIX_USR_FORTRAN_LINK_FLAGS "${TRIBOFIX_USR_FORTRAN_LINK_FLAGS}" PARENT_SCOPE)
