# C test suites of the public API (cmocka), one executable per area.
#
# Labels: "unit" (fast, exact checks), "statistical" (Monte Carlo checks
# against the paper), "threads" (concurrency; the target of a TSan run).
# Select with e.g. `ctest -L unit` or `ctest -LE statistical`.

# --- cmocka: CMake config (1.1.5 on Debian 12 sets CMOCKA_INCLUDE_DIR and
# CMOCKA_LIBRARIES; newer releases export cmocka::cmocka), else pkg-config,
# else a plain search.
if(NOT TARGET rover_test_cmocka)
  find_package(cmocka CONFIG QUIET)
  add_library(rover_test_cmocka INTERFACE)
  if(TARGET cmocka::cmocka)
    target_link_libraries(rover_test_cmocka INTERFACE cmocka::cmocka)
  elseif(cmocka_FOUND AND CMOCKA_LIBRARIES)
    target_include_directories(rover_test_cmocka INTERFACE ${CMOCKA_INCLUDE_DIR})
    target_link_libraries(rover_test_cmocka INTERFACE ${CMOCKA_LIBRARIES})
  else()
    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
      pkg_check_modules(ROVER_CMOCKA QUIET IMPORTED_TARGET cmocka)
    endif()
    if(ROVER_CMOCKA_FOUND)
      target_link_libraries(rover_test_cmocka INTERFACE PkgConfig::ROVER_CMOCKA)
    else()
      find_path(ROVER_CMOCKA_INCLUDE cmocka.h)
      find_library(ROVER_CMOCKA_LIB cmocka)
      if(ROVER_CMOCKA_INCLUDE AND ROVER_CMOCKA_LIB)
        target_include_directories(rover_test_cmocka INTERFACE ${ROVER_CMOCKA_INCLUDE})
        target_link_libraries(rover_test_cmocka INTERFACE ${ROVER_CMOCKA_LIB})
      else()
        message(WARNING "cmocka not found (install libcmocka-dev): the C test suites are not built")
        return()
      endif()
    endif()
  endif()
endif()

set(ROVER_C_TEST_TMPDIR ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${ROVER_C_TEST_TMPDIR})

# rover_c_test(<name> LABELS <labels...> [TIMEOUT <s>] [THREADS])
function(rover_c_test name)
  cmake_parse_arguments(T "THREADS" "TIMEOUT" "LABELS" ${ARGN})
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE rover-mdp rover_test_cmocka m)
  if(T_THREADS)
    target_link_libraries(${name} PRIVATE Threads::Threads)
  endif()
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE -Wall -Wextra)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_test(NAME c.${name} COMMAND ${name})
  set_tests_properties(c.${name} PROPERTIES
    LABELS "c;${T_LABELS}"
    TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "ROVER_TEST_TMPDIR=${ROVER_C_TEST_TMPDIR}")
endfunction()

rover_c_test(test_version LABELS unit)
rover_c_test(test_model LABELS unit)
rover_c_test(test_sim LABELS unit)
rover_c_test(test_sim_state LABELS unit)
rover_c_test(test_policy LABELS unit)
rover_c_test(test_evaluate LABELS unit)
rover_c_test(test_learner LABELS unit)
rover_c_test(test_stats LABELS unit)
rover_c_test(test_persistence LABELS unit)
rover_c_test(test_batch LABELS unit)
rover_c_test(test_misuse LABELS unit)
rover_c_test(test_options LABELS unit)
rover_c_test(test_threads LABELS threads THREADS)
rover_c_test(test_reproduction LABELS statistical TIMEOUT 600)
rover_c_test(test_solver LABELS unit)
rover_c_test(test_learner_file LABELS unit)
rover_c_test(test_hardening LABELS unit hardening TIMEOUT 300)
