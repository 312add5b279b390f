add_test(NAME geometry.hull.generate_and_measure COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_hull.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:liggghts-ice>)
set_tests_properties(geometry.hull.generate_and_measure PROPERTIES TIMEOUT 300 LABELS geometry)

icefoam_test_environment()
