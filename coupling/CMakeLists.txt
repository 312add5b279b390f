# ice_coupling: fluid force models on ice particles and the fluid field sources
# that feed them (one-way coupling). See README.md.
add_library(ice_coupling STATIC
  src/fluid_field.cpp
  src/grid_field.cpp)  # the force models are inline in include/ice_coupling/force_models.h
target_include_directories(ice_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ice_coupling PUBLIC Eigen3::Eigen)
target_compile_features(ice_coupling PUBLIC cxx_std_14)
target_compile_options(ice_coupling PRIVATE -Wall -Wextra)
# linked into liggghts-ice (and possibly into shared fluid-side libraries)
set_target_properties(ice_coupling PROPERTIES POSITION_INDEPENDENT_CODE ON)
