# Tests of sweeps (docs/sweep.md): `rover-mdp sweep`, and with MPI
# rover-mdp-sweep-mpi under mpirun -n 2 against one process.
if(NOT TARGET rover-mdp-cli)
  return()
endif()

set(_sweep_mpi "")
set(_sweep_mpiexec "")
if(TARGET rover-mdp-sweep-mpi)
  set(_sweep_mpi $<TARGET_FILE:rover-mdp-sweep-mpi>)
  set(_sweep_mpiexec ${MPIEXEC_EXECUTABLE})
endif()

set(_sweep_groups run errors kill harden)
if(TARGET rover-mdp-sweep-mpi)
  list(APPEND _sweep_groups mpi)
endif()
foreach(group IN LISTS _sweep_groups)
  add_test(NAME sweep.${group}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py
                   $<TARGET_FILE:rover-mdp-cli> "${_sweep_mpi}" "${_sweep_mpiexec}"
                   ${CMAKE_CURRENT_BINARY_DIR}/work-${group} ${group})
  # CI runs as root: Open MPI refuses that unless told twice.
  set_tests_properties(sweep.${group} PROPERTIES LABELS sweep TIMEOUT 300
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
