foreach(dir bond_kernel cases cfd coupling geometry liggghts resistance)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

add_test(NAME launchers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_launchers.sh ${CMAKE_SOURCE_DIR})
