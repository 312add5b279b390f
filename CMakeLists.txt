cmake_minimum_required(VERSION 3.18)
project(icefoam_dem LANGUAGES C CXX)

# scripts/setup configures this with -B build; everything built lands in build/.
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(ICEFOAM_SOURCE_DIR ${CMAKE_SOURCE_DIR})

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)

enable_testing()

add_subdirectory(coupling)
add_subdirectory(liggghts_plugins)
add_subdirectory(cfd_solver)
add_subdirectory(tests)
