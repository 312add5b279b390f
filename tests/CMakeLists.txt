# Every test is named <area>.<subject>.<check>. The Python-driven tests use one
# harness (scripts/icefoam/testing.py) and import the icefoam package, which they
# find through the PYTHONPATH that icefoam_test_environment() gives every test of
# the folder it is called in (at the end of each area's CMakeLists.txt).
function(icefoam_test_environment)
  get_property(folder_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${folder_tests} APPEND PROPERTY ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/scripts")
endfunction()

foreach(area bond_kernel cases cfd coupling geometry liggghts resistance)
  add_subdirectory(${area})
endforeach()

add_test(NAME tools.launchers.run_anywhere COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_launchers.sh ${CMAKE_SOURCE_DIR})
