# LIGGGHTS-side tests: each runs liggghts-ice on generated inputs and checks physics.
set(PY /usr/bin/python3)
foreach(name driver bond_pair bond_beam bond_parallel_restart bond_record bond_strength_spread bond_timestep mesh_wall_forces
             floating_sheet)
  add_test(NAME liggghts.${name}
           COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py $<TARGET_FILE:liggghts-ice>)
  set_tests_properties(liggghts.${name} PROPERTIES LABELS liggghts)
endforeach()

# tests that also need the repository root
foreach(name fragments packing)
  add_test(NAME liggghts.${name}
           COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py $<TARGET_FILE:liggghts-ice> ${CMAKE_SOURCE_DIR})
  set_tests_properties(liggghts.${name} PROPERTIES LABELS liggghts TIMEOUT 900)
endforeach()
