# The rover-mdp command (docs/cli.md). A client of the public C API only: it
# links the shared library and nothing of src/ besides its own folder.
find_package(CLI11 REQUIRED CONFIG)

set(ROVER_CLI_SOURCES
  main.cpp
  common.cpp
  cmd_eval.cpp
  cmd_learn.cpp
  cmd_reproduce.cpp
  cmd_inspect.cpp
  cmd_simulate.cpp
  cmd_sweep.cpp
  cmd_solve.cpp
  cmd_benchmark.cpp
  lookahead_spec.cpp
  cmd_experiment.cpp
  cmd_experiment_variants.cpp
  output.cpp
  jobs.cpp
  options.cpp
  progress.cpp
  suggest.cpp
  plot.cpp)

# `rover-mdp calibrate` exists only when calibrate.cpp (the calibration search
# of docs/reproduction.md) is in the tree.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibrate.cpp)
  list(APPEND ROVER_CLI_SOURCES calibrate.cpp cmd_calibrate.cpp)
  set(ROVER_CLI_HAVE_CALIBRATE ON)
else()
  set(ROVER_CLI_HAVE_CALIBRATE OFF)
endif()
# Re-run the configuration when calibrate.cpp appears or disappears.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(rover-mdp-cli ${ROVER_CLI_SOURCES})
target_link_libraries(rover-mdp-cli PRIVATE rover-mdp CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
if(ROVER_CLI_UNITY_BUILD)
  # Batches of 8: two translation units, one per core of a small machine.
  set_target_properties(rover-mdp-cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
if(ROVER_CLI_HAVE_CALIBRATE)
  target_compile_definitions(rover-mdp-cli PRIVATE ROVER_CLI_HAVE_CALIBRATE)
endif()
# `rover-mdp sweep` (src/sweep) and where `sweep --plot` finds its script.
target_link_libraries(rover-mdp-cli PRIVATE rover-sweep)
# (No source-tree path is compiled in, so that builds stay reproducible; a
# build-tree run sets ROVER_MDP_SWEEP_PLOT.)
target_compile_definitions(rover-mdp-cli PRIVATE
  ROVER_CLI_SWEEP_PLOT="${CMAKE_INSTALL_FULL_DATADIR}/rover-mdp/sweep_plot.py")
# Where `benchmark` finds its reference figures ($ROVER_MDP_BENCHMARK_REFERENCE in a build tree).
target_compile_definitions(rover-mdp-cli PRIVATE
  ROVER_CLI_BENCHMARK_REFERENCE="${CMAKE_INSTALL_FULL_DATADIR}/rover-mdp/benchmark_reference.json")
# Where `experiment learners|variants --plot` find theirs ($ROVER_MDP_EXPERIMENT_PLOT in a build tree).
target_compile_definitions(rover-mdp-cli PRIVATE
  ROVER_CLI_EXPERIMENT_PLOT="${CMAKE_INSTALL_FULL_DATADIR}/rover-mdp/experiment_plot.py")
target_compile_options(rover-mdp-cli PRIVATE -Wall -Wextra -Wpedantic)
# --help names the installed documentation (package rover-mdp-doc).
target_compile_definitions(rover-mdp-cli PRIVATE "ROVER_CLI_DOCDIR=\"${ROVER_INSTALL_FULL_DOCDIR}\"")
set_target_properties(rover-mdp-cli PROPERTIES
  OUTPUT_NAME rover-mdp
  # The build tree keeps CMake's default build RPATH (it finds
  # build/src/librover-mdp.so). Installed beside the library in the system
  # directories (/usr/bin, /usr/lib/<triplet>) no RPATH is needed; for any
  # other prefix point at the installed library directory, relative to the
  # executable so the installation can be moved.
  INSTALL_RPATH "")
set(_rover_cli_system_dirs ${CMAKE_PLATFORM_IMPLICIT_LINK_DIRECTORIES} ${CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES})
list(FIND _rover_cli_system_dirs "${CMAKE_INSTALL_FULL_LIBDIR}" _rover_cli_system_libdir)
if(_rover_cli_system_libdir EQUAL -1)
  file(RELATIVE_PATH _rover_cli_rel "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
  set_target_properties(rover-mdp-cli PROPERTIES INSTALL_RPATH "$ORIGIN/${_rover_cli_rel}")
endif()

install(TARGETS rover-mdp-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
