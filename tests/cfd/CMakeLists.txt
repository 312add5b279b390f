# CFD tests: tests/cfd/damBreakTiny serial vs decomposePar + mpirun -np 2 + reconstructPar,
# water-volume conservation, surge-front plausibility. Needs the iceInterFoam target built.
if(NOT DEFINED ICEFOAM_SOURCE_DIR)
    get_filename_component(ICEFOAM_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
endif()

add_test(NAME cfd.dam_break.serial_vs_parallel
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_damBreakTiny.py"
                 "${ICEFOAM_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(cfd.dam_break.serial_vs_parallel PROPERTIES
    TIMEOUT 300 PROCESSORS 2 LABELS "cfd;mpi")

# reconstructCheck: OpenFOAM utility (wmake, like the solver) that reconstructs a uniform
# field's flux with iceInterFoam's reconstructFlux and with fvc::reconstruct.
set(_reconstruct_check "${CMAKE_CURRENT_SOURCE_DIR}/reconstructCheck")
set(_reconstruct_check_exe "${ICEFOAM_SOURCE_DIR}/build/openfoam/bin/reconstructCheck")
add_custom_command(
    OUTPUT "${_reconstruct_check_exe}"
    COMMAND "${ICEFOAM_SOURCE_DIR}/cfd_solver/wmake_solver.sh"
            "${_reconstruct_check}" "${CMAKE_CURRENT_BINARY_DIR}/reconstructCheck" "${_reconstruct_check_exe}"
    DEPENDS "${_reconstruct_check}/reconstructCheck.C" "${_reconstruct_check}/Make/files"
            "${_reconstruct_check}/Make/options" "${ICEFOAM_SOURCE_DIR}/cfd_solver/iceInterFoam/reconstructFlux.H"
            "${ICEFOAM_SOURCE_DIR}/cfd_solver/wmake_solver.sh"
    COMMENT "wmake reconstructCheck -> ${_reconstruct_check_exe}"
    VERBATIM)
add_custom_target(reconstructCheck ALL DEPENDS "${_reconstruct_check_exe}")

add_test(NAME cfd.reconstruct.uniform_flux
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_reconstruct.py"
                 "${ICEFOAM_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(cfd.reconstruct.uniform_flux PROPERTIES TIMEOUT 120 LABELS "cfd")

# Hull in calm water (scripts/mesh_hull.py + cases/common/CFD/hullCalmWater, hullDoubleBody):
# mesh_hull error handling, hull at rest (flat surface, hydrostatics), 5 kn resistance
# vs ITTC-1957, serial vs mpirun -np 2. Coarse mesh (h = 4 m, ~5e3 cells), ~20 s on 2 quiet cores.
add_test(NAME cfd.hull.calm_water_and_double_body
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_hullCalmWater.py"
                 "${ICEFOAM_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(cfd.hull.calm_water_and_double_body PROPERTIES
    TIMEOUT 600 PROCESSORS 2 LABELS "cfd;mpi")

# The frozen-flow coupling grid (scripts/sample_flow.py, icefoam.hull_cfd.sample) from the steady
# double body at h = 4 m, serial, sampled at 2 m: the file, far field, OpenFOAM probes, Bernoulli
# ahead of the stem, no water in the hull, stagnation. About 10 s on one core.
add_test(NAME cfd.sample_flow.double_body_grid
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_sample_flow.py"
                 "${ICEFOAM_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(cfd.sample_flow.double_body_grid PROPERTIES TIMEOUT 300 LABELS "cfd")

# The live coupling grid (iceInterFoam's snapshots with system/couplingGrid, run_hull --coupling-grid):
# refusals of bad dictionaries, the hull at rest (flat surface from alpha, still water), 5 kn against
# OpenFOAM's own sampling at the moved nodes, serial vs mpirun -np 2. h = 4 m, 2 m spacing; ~20 s on 2 cores.
add_test(NAME cfd.coupling_grid.live_snapshots
         COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_coupling_grid.py"
                 "${ICEFOAM_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(cfd.coupling_grid.live_snapshots PROPERTIES
    TIMEOUT 180 PROCESSORS 2 LABELS "cfd;mpi")

icefoam_test_environment()
