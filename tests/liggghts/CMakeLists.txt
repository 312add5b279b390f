# LIGGGHTS-side tests: each runs liggghts-ice on generated inputs and checks physics.
# Names: liggghts.<subject>.<check>; each test_<subject>.py is one harness run (icefoam.testing).
set(PY /usr/bin/python3)
foreach(test driver:styles_and_errors bond_pair:loads_and_rupture bond_beam:euler_bernoulli
             bond_parallel_restart:restart_and_ranks bond_record:once_per_bond
             bond_strength_spread:weibull bond_timestep:stability_limit
             mesh_wall_forces:hull_loads floating_sheet:hydrostatic_draft
             bond_damping:mode_ratios_and_limit
             bond_spin:energy_drift
             bond_abort:log_and_stderr
             bond_blowup:names_the_cause
             rolling_friction:epsd2_deceleration
             active_zone:wake_without_jump)
  string(REPLACE ":" ";" parts ${test})
  list(GET parts 0 subject)
  list(GET parts 1 check)
  add_test(NAME liggghts.${subject}.${check}
           COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_${subject}.py $<TARGET_FILE:liggghts-ice>)
  set_tests_properties(liggghts.${subject}.${check} PROPERTIES LABELS liggghts)
endforeach()

# tests that also need the repository root
foreach(test fragments:labels packing:sheets)
  string(REPLACE ":" ";" parts ${test})
  list(GET parts 0 subject)
  list(GET parts 1 check)
  add_test(NAME liggghts.${subject}.${check}
           COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_${subject}.py $<TARGET_FILE:liggghts-ice> ${CMAKE_SOURCE_DIR})
  set_tests_properties(liggghts.${subject}.${check} PROPERTIES LABELS liggghts TIMEOUT 900)
endforeach()

icefoam_test_environment()
