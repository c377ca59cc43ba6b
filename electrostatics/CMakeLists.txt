# electrostatics/: built-in modules written only against usr/ (electrostatics issue), and the
# pure-physics kernels they use (effective dipole, exact two-sphere reference). Every .cpp under
# this folder goes into the core library except the small programs under tools/.
file(GLOB_RECURSE TRIBOFIX_ES_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(FILTER TRIBOFIX_ES_SOURCES EXCLUDE REGEX "/tools/")
target_sources(tribofix_core PRIVATE ${TRIBOFIX_ES_SOURCES})

# Small programs (one .cpp each under tools/): built next to tribofix.
file(GLOB TRIBOFIX_ES_TOOLS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp")
foreach(tool_source IN LISTS TRIBOFIX_ES_TOOLS)
  get_filename_component(tool_name "${tool_source}" NAME_WE)
  add_executable(${tool_name} "${tool_source}")
  target_link_libraries(${tool_name} PRIVATE tribofix_core tribofix_warnings)
  set_target_properties(${tool_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
endforeach()
