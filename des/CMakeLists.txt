# des/: discrete elements. Sources are globbed by subfolder so that parallel work on the DEM does
# not collide on this file; every .cpp under des/ belongs to the core library.
file(GLOB_RECURSE TRIBOFIX_DES_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
target_sources(tribofix_core PRIVATE ${TRIBOFIX_DES_SOURCES})
