# C++ unit tests of the core's parts, linked from the rover_core objects (not
# only through the C API): one executable per part, label "unit".
set(ROVER_CORE_TEST_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers Threads::Threads rover_test_cmocka)

foreach(t test_lookahead)
  add_executable(core_${t} ${t}.cpp $<TARGET_OBJECTS:rover_core>)
  target_include_directories(core_${t} PRIVATE
    ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include ${PCG_INCLUDE_DIR})
  target_link_libraries(core_${t} PRIVATE ${ROVER_CORE_TEST_DEPS})
  target_compile_options(core_${t} PRIVATE -Wall -Wextra)
  add_test(NAME core.${t} COMMAND core_${t})
  set_tests_properties(core.${t} PROPERTIES LABELS unit TIMEOUT 300)
endforeach()
