# Each test suite lives in its own folder with its own CMakeLists.txt.
foreach(suite c headers symbols consumer cli python lua fuzz bench reference)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
