# Unit tests of the C++ internals, one executable per file, in folders that
# mirror src/: a rule is tested where it lives (src/util/parallel.hpp in
# util/test_parallel.cpp), not only through the C API as tests/c does.
# They link the core's objects directly and use cmocka like the C suites.
if(NOT TARGET rover_test_cmocka)
  return()
endif()

set(ROVER_UNIT_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
file(GLOB_RECURSE ROVER_UNIT_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)

foreach(src ${ROVER_UNIT_SOURCES})
  get_filename_component(folder ${src} DIRECTORY)
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" area ${stem})
  set(exe unit_${folder}_${area})
  add_executable(${exe} ${src} $<TARGET_OBJECTS:rover_core>)
  target_include_directories(${exe} PRIVATE
    ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include ${PCG_INCLUDE_DIR})
  target_link_libraries(${exe} PRIVATE rover_test_cmocka ${ROVER_UNIT_DEPS})
  target_compile_options(${exe} PRIVATE -Wall -Wextra -ffp-contract=off)
  add_test(NAME unit.${folder}.${area} COMMAND ${exe})
  set_tests_properties(unit.${folder}.${area} PROPERTIES LABELS "unit;c" TIMEOUT 300)
endforeach()
