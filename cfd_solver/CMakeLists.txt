# Why wmake and not CMake compiling OpenFOAM code: wmake holds OpenFOAM's build rules (flags, defines,
# include order, lnInclude trees, Make/options), so calling it builds the solver exactly as Debian built the libraries.
#
# iceInterFoam: VOF solver, built by wmake against the OpenFOAM v1912 source fetched by
# scripts/fetch_openfoam_source; the binary goes to <repo>/build/openfoam/bin (FOAM_USER_APPBIN
# of scripts/openfoam_env.sh). Objects stay in the CMake build tree (staged copy of the sources).

get_filename_component(_icefoam_root "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(ICEINTERFOAM_EXE "${_icefoam_root}/build/openfoam/bin/iceInterFoam"
    CACHE INTERNAL "iceInterFoam binary built by wmake")

set(_solver "${CMAKE_CURRENT_SOURCE_DIR}/iceInterFoam")
file(GLOB _solver_sources CONFIGURE_DEPENDS "${_solver}/*.C" "${_solver}/*.H")
list(APPEND _solver_sources "${_solver}/Make/files" "${_solver}/Make/options")

set(_stamp "${_icefoam_root}/build/_deps/openfoam/.fetch_openfoam_source.stamp")
if(EXISTS "${_stamp}")
    list(APPEND _solver_sources "${_stamp}")    # re-fetched OpenFOAM source: rebuild
else()
    message(WARNING "OpenFOAM source not fetched: run scripts/fetch_openfoam_source before building iceInterFoam")
endif()

add_custom_command(
    OUTPUT "${ICEINTERFOAM_EXE}"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/wmake_solver.sh"
            "${_solver}" "${CMAKE_CURRENT_BINARY_DIR}/iceInterFoam" "${ICEINTERFOAM_EXE}"
    DEPENDS ${_solver_sources}
            "${CMAKE_CURRENT_SOURCE_DIR}/wmake_solver.sh"
            "${_icefoam_root}/scripts/openfoam_env.sh"
    COMMENT "wmake iceInterFoam -> ${ICEINTERFOAM_EXE}"
    VERBATIM)

add_custom_target(iceInterFoam ALL DEPENDS "${ICEINTERFOAM_EXE}")
