# CFD tests: damBreakTiny serial vs decomposePar + mpirun -np 2 + reconstructPar,
# water-volume conservation, surge-front plausibility. Needs the iceInterFoam target built.
if(NOT DEFINED ICEFOAM_SOURCE_DIR)
    get_filename_component(ICEFOAM_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
endif()

add_test(NAME cfd_damBreakTiny_serial_vs_parallel
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_damBreakTiny.py"
                 "${ICEFOAM_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(cfd_damBreakTiny_serial_vs_parallel PROPERTIES
    TIMEOUT 300 PROCESSORS 2 LABELS "cfd;mpi")
