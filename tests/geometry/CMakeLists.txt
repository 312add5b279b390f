add_test(NAME geometry.hull COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_hull.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:liggghts-ice>)
set_tests_properties(geometry.hull PROPERTIES TIMEOUT 300 LABELS geometry)
