# Fuzzing and hardening tests (docs/hardening.md).
#
# Always (BUILD_TESTING): the plain replay drivers, one per fuzz target, built
# with the project's compiler against the shared library, replay the seeds,
# the saved corpus and the regression inputs (label "fuzz-replay"); the atomic-save
# test (label "hardening"); the threaded stress test (label "threads").
#
# With ROVER_BUILD_FUZZERS=ON (clang only): the libFuzzer targets fuzz_params,
# fuzz_files, fuzz_api, fuzz_sweep (the sweep file reader of src/sweep) and fuzz_solver (the
# solver-policy reader), linked against a copy of the core compiled with
# -fsanitize=fuzzer-no-link,address,undefined so that libFuzzer sees the
# library's coverage. Run them with scripts/fuzz.sh.

set(ROVER_FUZZ_TARGETS params files api solver)
set(ROVER_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

foreach(t IN LISTS ROVER_FUZZ_TARGETS)
  add_executable(replay_${t} fuzz_${t}.c replay_main.c)
  target_link_libraries(replay_${t} PRIVATE rover-mdp::rover-mdp m)
  add_test(NAME fuzz_replay_${t}
           COMMAND replay_${t} -q ${ROVER_FUZZ_DIR}/seeds/${t} ${ROVER_FUZZ_DIR}/corpus/${t}
                   ${ROVER_FUZZ_DIR}/regressions/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS "fuzz-replay" TIMEOUT 600)
endforeach()

# The sweep file reader (src/sweep, a client of the C API linked into the
# command and the MPI runner): its replay driver, when the command is built.
if(TARGET rover-sweep)
  add_executable(replay_sweep fuzz_sweep.cpp replay_main.c)
  target_link_libraries(replay_sweep PRIVATE rover-sweep)
  add_test(NAME fuzz_replay_sweep
           COMMAND replay_sweep -q ${ROVER_FUZZ_DIR}/seeds/sweep ${ROVER_FUZZ_DIR}/corpus/sweep
                   ${ROVER_FUZZ_DIR}/regressions/sweep)
  set_tests_properties(fuzz_replay_sweep PROPERTIES LABELS "fuzz-replay" TIMEOUT 600)
endif()

# Writes the seed corpora with the library itself (scripts/fuzz.sh --seed).
add_executable(make_fuzz_seeds make_seeds.c)
target_link_libraries(make_fuzz_seeds PRIVATE rover-mdp::rover-mdp)

# An interrupted or failed save never replaces a good file.
add_executable(test_atomic_save atomic_save.c)
target_link_libraries(test_atomic_save PRIVATE rover-mdp::rover-mdp m)
add_test(NAME hardening_atomic_save COMMAND test_atomic_save)
set_tests_properties(hardening_atomic_save PROPERTIES LABELS "hardening" TIMEOUT 120)

# One model shared by several threads; results compared with one thread.
add_executable(stress_threads stress_threads.c)
target_link_libraries(stress_threads PRIVATE rover-mdp::rover-mdp Threads::Threads m)
add_test(NAME hardening_stress_threads COMMAND stress_threads)
set_tests_properties(hardening_stress_threads PROPERTIES LABELS "threads;hardening" TIMEOUT 600)

if(ROVER_BUILD_FUZZERS)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROVER_BUILD_FUZZERS needs clang for C and C++ "
                        "(e.g. -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  if(ROVER_SANITIZE)
    message(FATAL_ERROR "ROVER_BUILD_FUZZERS brings its own sanitizers; leave ROVER_SANITIZE empty")
  endif()

  set(ROVER_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers of the libFuzzer targets")
  set(_fuzz_flags -fsanitize=${ROVER_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

  # A private, instrumented copy of the core (same sources, include paths,
  # definitions and dependencies as rover_core).
  get_target_property(_core_sources rover_core SOURCES)
  get_target_property(_core_dir rover_core SOURCE_DIR)
  list(TRANSFORM _core_sources PREPEND ${_core_dir}/)
  get_target_property(_core_includes rover_core INCLUDE_DIRECTORIES)
  get_target_property(_core_libs rover_core LINK_LIBRARIES)
  add_library(rover_fuzz_core STATIC ${_core_sources})
  target_include_directories(rover_fuzz_core PUBLIC ${_core_includes})
  target_link_libraries(rover_fuzz_core PUBLIC ${_core_libs})
  target_compile_definitions(rover_fuzz_core PUBLIC ROVER_STATIC PRIVATE ROVER_BUILDING_LIBRARY)
  target_compile_options(rover_fuzz_core PRIVATE ${_fuzz_flags} -fsanitize=fuzzer-no-link)

  foreach(t IN LISTS ROVER_FUZZ_TARGETS)
    add_executable(fuzz_${t} fuzz_${t}.c)
    target_link_libraries(fuzz_${t} PRIVATE rover_fuzz_core)
    target_compile_options(fuzz_${t} PRIVATE ${_fuzz_flags} -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,${ROVER_FUZZ_SANITIZERS})
    set_target_properties(fuzz_${t} PROPERTIES LINKER_LANGUAGE CXX)
  endforeach()

  # The sweep file reader: its sources compiled here with the fuzzer's
  # instrumentation, against the instrumented core (the fuzz build has no
  # command, so no rover-sweep library).
  find_package(nlohmann_json REQUIRED)
  set(_sweep_dir ${PROJECT_SOURCE_DIR}/src/sweep)
  add_executable(fuzz_sweep fuzz_sweep.cpp ${_sweep_dir}/spec.cpp ${_sweep_dir}/kinds.cpp ${_sweep_dir}/run.cpp
                            ${_sweep_dir}/folder.cpp ${_sweep_dir}/order.cpp)
  target_include_directories(fuzz_sweep PRIVATE ${_sweep_dir})
  target_link_libraries(fuzz_sweep PRIVATE rover_fuzz_core nlohmann_json::nlohmann_json Threads::Threads)
  target_compile_options(fuzz_sweep PRIVATE ${_fuzz_flags} -fsanitize=fuzzer)
  target_link_options(fuzz_sweep PRIVATE -fsanitize=fuzzer,${ROVER_FUZZ_SANITIZERS})
  # The replay driver of the fuzz build, as for the other targets.
  if(NOT TARGET replay_sweep)
    add_executable(replay_sweep fuzz_sweep.cpp replay_main.c ${_sweep_dir}/spec.cpp ${_sweep_dir}/kinds.cpp
                                ${_sweep_dir}/run.cpp ${_sweep_dir}/folder.cpp ${_sweep_dir}/order.cpp)
    target_include_directories(replay_sweep PRIVATE ${_sweep_dir})
    target_link_libraries(replay_sweep PRIVATE rover_fuzz_core nlohmann_json::nlohmann_json Threads::Threads)
    # The instrumented core needs the sanitizers' and the coverage's runtimes.
    target_compile_options(replay_sweep PRIVATE ${_fuzz_flags})
    target_link_options(replay_sweep PRIVATE -fsanitize=fuzzer-no-link,${ROVER_FUZZ_SANITIZERS})
    set_target_properties(replay_sweep PROPERTIES LINKER_LANGUAGE CXX)
  endif()
endif()
