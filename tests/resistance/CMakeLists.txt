add_test(NAME resistance.lindqvist.limits
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lindqvist.py)
add_test(NAME resistance.ice_resistance.window_and_statistics
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ice_resistance.py)
add_test(NAME resistance.grid_convergence.three_grids
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_grid_convergence.py)

icefoam_test_environment()
