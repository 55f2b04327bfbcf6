# Tests of the rover-mdp command (src/cli, docs/cli.md). Each group of
# tests/cli/test_cli.py is its own CTest test; cli.docs checks that
# docs/cli.md and every --help list the same options.
if(NOT TARGET rover-mdp-cli)
  return()
endif()

# Debian's interpreter: the tests need nothing beyond its standard library.
set(ROVER_CLI_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter of the CLI tests")

foreach(group help success json errors files simulate reproduce solve hardening variants)
  add_test(NAME cli.${group}
           COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
                   $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-${group} ${group})
  set_tests_properties(cli.${group} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()
# reproduce simulates the two solvers' lookahead policies on 100,000 episodes
# in each of its runs: on a loaded machine it needs more than 300 s.
set_tests_properties(cli.reproduce PROPERTIES TIMEOUT 600)

add_test(NAME cli.docs
         COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py
                 $<TARGET_FILE:rover-mdp-cli> ${PROJECT_SOURCE_DIR}/docs/cli.md)
set_tests_properties(cli.docs PROPERTIES LABELS cli TIMEOUT 60)

# The bash completion and the manual pages made from --help at build time.
if(TARGET rover-mdp-completion AND TARGET rover-mdp-man)
  add_test(NAME cli.generated
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.sh
                   $<TARGET_FILE:rover-mdp-cli> ${ROVER_COMPLETION_FILE} ${ROVER_MAN_DIR})
  # "generated": files made from --help, nothing for the sanitizers
  # (scripts/sanitize.sh leaves the label out).
  set_tests_properties(cli.generated PROPERTIES LABELS "cli;generated" TIMEOUT 120)
  # The manual pages: one written page per subcommand, every section, every
  # option, no troff warning (man --warnings), 80 columns.
  set(_rover_man_test_mpi "")
  if(TARGET rover-mdp-sweep-mpi)
    set(_rover_man_test_mpi $<TARGET_FILE:rover-mdp-sweep-mpi> ${PROJECT_BINARY_DIR}/man-sweep-mpi)
  endif()
  add_test(NAME cli.man
           COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_man_pages.py
                   $<TARGET_FILE:rover-mdp-cli> ${ROVER_MAN_DIR} ${PROJECT_SOURCE_DIR}/docs/man ${_rover_man_test_mpi})
  set_tests_properties(cli.man PROPERTIES LABELS "cli;generated" TIMEOUT 120)
endif()

# The learners' options of learn and experiment learners (docs/learners.md): a smoke run.
add_test(NAME cli.learners
         COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_learners_cli.py
                 $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-learners)
set_tests_properties(cli.learners PROPERTIES LABELS cli TIMEOUT 300)

# learn --checkpoint-every, --resume and --warm-start (docs/cli.md): bit-identical resumes, signals.
add_test(NAME cli.resume
         COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_resume_cli.py
                 $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-resume)
set_tests_properties(cli.resume PROPERTIES LABELS cli TIMEOUT 300)

# experiment learners|variants --plot (scripts/experiment_plot.py): tiny runs, valid PNGs; skipped without matplotlib.
add_test(NAME cli.plot
         COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_experiment_plot.py
                 $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-plot)
set_tests_properties(cli.plot PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)

# learn --warm-start-policy, --potential and --shaping solver (docs/learners.md): shaped resumes, refusals.
add_test(NAME cli.shaping
         COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_shaping_cli.py
                 $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-shaping)
set_tests_properties(cli.shaping PROPERTIES LABELS cli TIMEOUT 300)

# benchmark (docs/benchmark.md): its JSON and score against the shipped reference file, refusals,
# and learn refusing the reserved seeds.
add_test(NAME cli.benchmark
         COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_benchmark_cli.py
                 $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-benchmark
                 ${PROJECT_SOURCE_DIR}/bindings/python/rover_mdp/benchmark_reference.json)
set_tests_properties(cli.benchmark PROPERTIES LABELS cli TIMEOUT 300)
# Hardening, round three (docs/hardening.md): atomic writers (symlinks, FIFOs, a full tmpfs when root may
# mount one), destinations checked before the work, solver-policy values and sizes.
foreach(group writers before values)
  add_test(NAME cli.hardening_${group}
           COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_hardening_cli.py
                   $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-hardening-${group} ${group})
  set_tests_properties(cli.hardening_${group} PROPERTIES LABELS "cli;hardening" TIMEOUT 300)
endforeach()
# The progress layer (docs/cli.md, "Common options"): progress lines with an ETA on a
# pseudo-terminal, --quiet, --progress without a terminal, the SIGINT hint.
add_test(NAME cli.progress
         COMMAND ${ROVER_CLI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_progress_cli.py
                 $<TARGET_FILE:rover-mdp-cli> ${CMAKE_CURRENT_BINARY_DIR}/work-progress)
set_tests_properties(cli.progress PROPERTIES LABELS cli TIMEOUT 300)
