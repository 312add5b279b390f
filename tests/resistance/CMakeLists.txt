add_test(NAME resistance.lindqvist
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lindqvist.py ${CMAKE_SOURCE_DIR})
