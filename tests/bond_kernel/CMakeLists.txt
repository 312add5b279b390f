# Unit tests of the parallel-bond kernel (liggghts_plugins/bond_kernel.h), a header
# without LIGGGHTS: two spheres against the beam formulas of doc/fix_bond_parallel.txt.
include(GoogleTest)

add_executable(test_bond_kernel test_bond_kernel.cpp)
target_include_directories(test_bond_kernel PRIVATE ${CMAKE_SOURCE_DIR}/liggghts_plugins)
target_link_libraries(test_bond_kernel PRIVATE GTest::gtest_main)
# four-lane values pass between the test's helpers (fix bond/parallel inlines them all)
target_compile_options(test_bond_kernel PRIVATE -Wno-psabi)
gtest_discover_tests(test_bond_kernel TEST_PREFIX "liggghts.bond_kernel." DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS "liggghts;unit" TIMEOUT 30)
