# End-to-end runs of cases/ (CI smoke versions only; full cases are benchmarks).
# case_test(NAME SCRIPT TIMEOUT LABELS [PROCESSORS]): the script gets the repository root and
# this folder's build directory for its runs.
function(case_test name script timeout labels)
  add_test(NAME ${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} LABELS "${labels}")
  if(ARGC GREATER 4)
    set_tests_properties(${name} PROPERTIES PROCESSORS ${ARGV4})
  endif()
endfunction()

case_test(cases.ship_smoke.run test_ship_smoke.py 900 "cases;mpi" 2)
case_test(cases.ship_smoke.kill_and_resume test_ship_resume.py 900 "cases;mpi" 2)
case_test(cases.bad_inputs.catalogue test_bad_inputs.py 300 "cases")
case_test(cases.ship_smoke.derived_settings test_derived_settings.py 600 "cases;mpi" 2)
case_test(cases.ship_smoke.frozen_flow test_ship_frozen.py 900 "cases;mpi;cfd" 2)
case_test(cases.ship_smoke.live_flow test_ship_live.py 900 "cases;mpi;cfd" 2)
case_test(cases.ship_smoke.live_fluid_step test_ship_live_fluid_step.py 900 "cases;mpi;cfd" 2)
case_test(cases.ship_smoke.frozen_vs_live test_ship_frozen_vs_live.py 900 "cases;mpi;cfd" 2)
case_test(cases.matrix.smoke_validation test_matrix.py 900 "cases;mpi" 2)
case_test(cases.sensitivity.smoke_rows test_sensitivity.py 900 "cases;mpi" 2)
case_test(cases.cost_accuracy.report test_cost_accuracy.py 120 "cases")
add_test(NAME cases.presets.valid_and_overridable COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_presets.py ${CMAKE_SOURCE_DIR})
set_tests_properties(cases.presets.valid_and_overridable PROPERTIES TIMEOUT 60 LABELS "cases")
add_test(NAME cases.variables.page_current COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_case_variables_page.py)
set_tests_properties(cases.variables.page_current PROPERTIES TIMEOUT 30 LABELS "cases")

icefoam_test_environment()
