add_test(NAME resistance.lindqvist.limits
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lindqvist.py)

icefoam_test_environment()
