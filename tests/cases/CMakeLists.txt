# End-to-end runs of cases/ (CI smoke versions only; full cases are benchmarks).
add_test(NAME cases.ship_smoke.run
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ship_smoke.py ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cases.ship_smoke.run PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS "cases;mpi")
add_test(NAME cases.ship_smoke.kill_and_resume
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ship_resume.py ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cases.ship_smoke.kill_and_resume PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS "cases;mpi")
add_test(NAME cases.bad_inputs.catalogue
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_inputs.py ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cases.bad_inputs.catalogue PROPERTIES TIMEOUT 300 LABELS "cases")
add_test(NAME cases.ship_smoke.derived_settings
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_derived_settings.py ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cases.ship_smoke.derived_settings PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS "cases;mpi")
add_test(NAME cases.matrix.smoke_validation
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_matrix.py ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cases.matrix.smoke_validation PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS "cases;mpi")
add_test(NAME cases.variables.page_current COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_case_variables_page.py)
set_tests_properties(cases.variables.page_current PROPERTIES TIMEOUT 30 LABELS "cases")

icefoam_test_environment()
