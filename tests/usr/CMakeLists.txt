# tests/usr: the usr door end to end (test_usr.cpp). Case plugins are compiled at test time by
# the plugin builder, so the tests need the executable and, for Fortran, the module library built.
add_executable(test_usr test_usr.cpp)
target_link_libraries(test_usr PRIVATE tribofix_core tribofix_warnings GTest::gtest_main)
target_compile_definitions(test_usr PRIVATE
  TRIBOFIX_EXE="$<TARGET_FILE:tribofix>"
  TRIBOFIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_usr tribofix)
if(TARGET tribofix_usr_fortran)
  add_dependencies(test_usr tribofix_usr_fortran)
endif()
# Each test compiles a plugin (about a second per source): generous timeout.
gtest_discover_tests(test_usr PROPERTIES LABELS usr TIMEOUT 300 DISCOVERY_TIMEOUT 60)
