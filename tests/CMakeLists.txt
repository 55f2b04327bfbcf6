# Each test suite lives in its own folder with its own CMakeLists.txt.
foreach(suite docs c unit headers symbols consumer install abi cli python lua fuzz bench reference sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
