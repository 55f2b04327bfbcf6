configure_file(${PROJECT_SOURCE_DIR}/include/rover-mdp/version.h.in
               ${PROJECT_BINARY_DIR}/include/rover-mdp/version.h @ONLY)

set(ROVER_CORE_SOURCES
  model/params.cpp
  model/params_json.cpp
  util/error.cpp
  util/json.cpp
  util/memory.cpp
  util/parallel.cpp
  io/policy_io.cpp
  io/solver_io.cpp
  sim/model.cpp
  policy/abstraction.cpp
  policy/policy.cpp
  policy/lookahead.cpp
  eval/evaluate.cpp
  learn/mc_learner.cpp
  learn/learner.cpp
  learn/q_learner.cpp
  learn/sarsa_learner.cpp
  learn/hierarchical_learner.cpp
  learn/shaping.cpp
  learn/warm_start.cpp
  solver/grid.cpp
  solver/solver.cpp
  solver/approx_values.cpp
  stats/ttest.cpp
  capi/common.cpp
  capi/model.cpp
  capi/sim.cpp
  capi/policy.cpp
  capi/evaluate.cpp
  capi/learner.cpp
  capi/batch.cpp
  capi/benchmark.cpp
  capi/solver.cpp
  capi/variants.cpp)

# The core is compiled once into an object library shared by the shared and
# static libraries (and by the fuzzers and benchmarks, which link it directly).
add_library(rover_core OBJECT ${ROVER_CORE_SOURCES})
target_include_directories(rover_core
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}
    ${PCG_INCLUDE_DIR})
target_link_libraries(rover_core PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
target_compile_definitions(rover_core PRIVATE ROVER_BUILDING_LIBRARY)
# No fused multiply-adds: an FMA rounds differently, and the same seed must give
# the same trajectory (battery to the last bit) on every platform and compiler.
target_compile_options(rover_core PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
set_target_properties(rover_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

add_library(rover-mdp SHARED $<TARGET_OBJECTS:rover_core>)
add_library(rover-mdp::rover-mdp ALIAS rover-mdp)
target_include_directories(rover-mdp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rover-mdp PRIVATE Threads::Threads)
set_target_properties(rover-mdp PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${ROVER_ABI_VERSION}
  OUTPUT_NAME rover-mdp
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# The version script names every exported symbol; it keeps the ABI explicit.
set(ROVER_VERSION_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/rover-mdp.map)
target_link_options(rover-mdp PRIVATE "LINKER:--version-script=${ROVER_VERSION_SCRIPT}" "LINKER:--no-undefined")
set_property(TARGET rover-mdp APPEND PROPERTY LINK_DEPENDS ${ROVER_VERSION_SCRIPT})

if(ROVER_BUILD_STATIC)
  add_library(rover-mdp-static STATIC $<TARGET_OBJECTS:rover_core>)
  add_library(rover-mdp::rover-mdp-static ALIAS rover-mdp-static)
  add_library(rover-mdp::static ALIAS rover-mdp-static)
  target_include_directories(rover-mdp-static PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_definitions(rover-mdp-static INTERFACE ROVER_STATIC)
  target_link_libraries(rover-mdp-static PUBLIC Threads::Threads)
  # Consumers see it as rover-mdp::static and rover-mdp::rover-mdp-static
  # (cmake/RoverInstall.cmake, cmake/rover-mdp-config.cmake.in).
  set_target_properties(rover-mdp-static PROPERTIES OUTPUT_NAME rover-mdp)
endif()

if(ROVER_BUILD_CLI)
  add_subdirectory(sweep)
  add_subdirectory(cli)
  add_subdirectory(sweep-mpi)
endif()
