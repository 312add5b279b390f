# Tests of the one-way fluid coupling: force models (GoogleTest) and
# fix fluid/force in LIGGGHTS (a floating ice sphere against heave physics).
include(GoogleTest)

add_executable(test_coupling_force_models test_force_models.cpp)
target_link_libraries(test_coupling_force_models PRIVATE ice_coupling GTest::gtest_main)
gtest_discover_tests(test_coupling_force_models TEST_PREFIX "coupling." DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS "coupling;unit" TIMEOUT 30)

add_executable(test_coupling_grid_field test_grid_field.cpp)
target_link_libraries(test_coupling_grid_field PRIVATE ice_coupling GTest::gtest_main)
gtest_discover_tests(test_coupling_grid_field TEST_PREFIX "coupling." DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS "coupling;unit" TIMEOUT 30)

# the submerged volume in C++ against its Python copy (icefoam.ice_sheet)
add_executable(cap_volume_values cap_volume_values.cpp)
target_link_libraries(cap_volume_values PRIVATE ice_coupling)
add_test(NAME coupling.cap_volume.cpp_matches_python
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cap_volume_python.py $<TARGET_FILE:cap_volume_values>)
set_tests_properties(coupling.cap_volume.cpp_matches_python PROPERTIES LABELS "coupling;unit" TIMEOUT 30)

# Debian's python3 (numpy etc.) lives in /usr/bin; the script itself needs only the standard library.
find_program(ICE_COUPLING_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ICE_COUPLING_PYTHON)
  find_program(ICE_COUPLING_PYTHON NAMES python3 REQUIRED)
endif()
set(heave_script ${CMAKE_CURRENT_SOURCE_DIR}/fluid_force_heave_test.py)
set(heave_common --binary $<TARGET_FILE:liggghts-ice> --source-dir ${CMAKE_SOURCE_DIR}
  --mpiexec ${MPIEXEC_EXECUTABLE})

add_test(NAME coupling.fix_fluid_force.heave_np1
  COMMAND ${ICE_COUPLING_PYTHON} ${heave_script} ${heave_common} --np 1
          --workdir ${CMAKE_CURRENT_BINARY_DIR}/heave_np1)
# -np 2 (each rank owns two spheres) and the same trajectories as -np 1
add_test(NAME coupling.fix_fluid_force.heave_np2
  COMMAND ${ICE_COUPLING_PYTHON} ${heave_script} ${heave_common} --np 2 --compare-np 1
          --workdir ${CMAKE_CURRENT_BINARY_DIR}/heave_np2)
add_test(NAME coupling.fix_fluid_force.errors
  COMMAND ${ICE_COUPLING_PYTHON} ${heave_script} ${heave_common} --mode errors
          --workdir ${CMAKE_CURRENT_BINARY_DIR}/errors)
set_tests_properties(coupling.fix_fluid_force.heave_np1 coupling.fix_fluid_force.heave_np2
  coupling.fix_fluid_force.errors PROPERTIES LABELS "coupling;liggghts" TIMEOUT 120)
set_tests_properties(coupling.fix_fluid_force.heave_np2 PROPERTIES PROCESSORS 2)

# fix fluid/force frozen_flow: drag relaxation to a current, pressure force on a moving,
# mirrored grid, 1 against 2 ranks, error messages
add_test(NAME coupling.frozen_flow.analytic_fields
  COMMAND ${ICE_COUPLING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_frozen_flow.py $<TARGET_FILE:liggghts-ice>
          ${CMAKE_CURRENT_BINARY_DIR}/frozen_flow)
set_tests_properties(coupling.frozen_flow.analytic_fields PROPERTIES LABELS "coupling;liggghts" TIMEOUT 180
  PROCESSORS 2)

# fix fluid/force live_flow: synthetic snapshots of a fluid run: which snapshot holds at each DEM
# step, live transport = recorded playback bit for bit, 1 against 2 ranks, the failures of a fluid run
add_test(NAME coupling.live_flow.snapshots
  COMMAND ${ICE_COUPLING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_live_flow.py $<TARGET_FILE:liggghts-ice>
          ${CMAKE_CURRENT_BINARY_DIR}/live_flow)
set_tests_properties(coupling.live_flow.snapshots PROPERTIES LABELS "coupling;liggghts" TIMEOUT 180 PROCESSORS 2)

icefoam_test_environment()
