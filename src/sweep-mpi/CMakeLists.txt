# rover-mdp-sweep-mpi (docs/sweep.md): built only when MPI is found, so that
# neither the library nor the rover-mdp command ever depends on MPI. Its own
# install component and Debian package (cmake/RoverPackaging.cmake).
option(ROVER_BUILD_SWEEP_MPI "Build rover-mdp-sweep-mpi when MPI is found" ON)
if(NOT ROVER_BUILD_SWEEP_MPI)
  return()
endif()
find_package(MPI COMPONENTS C QUIET)
if(NOT MPI_C_FOUND)
  message(STATUS "rover-mdp: MPI not found, rover-mdp-sweep-mpi is not built")
  return()
endif()
find_package(CLI11 REQUIRED CONFIG)

add_executable(rover-mdp-sweep-mpi main.cpp)
target_link_libraries(rover-mdp-sweep-mpi PRIVATE rover-sweep MPI::MPI_C CLI11::CLI11)
target_compile_options(rover-mdp-sweep-mpi PRIVATE -Wall -Wextra -Wpedantic)
# The C bindings only: mpi.h in a C++ file would pull in the deprecated C++
# bindings, which MPI::MPI_C does not link.
target_compile_definitions(rover-mdp-sweep-mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
# As for rover-mdp (src/cli): no RPATH in the system directories, a relative
# one elsewhere.
set_target_properties(rover-mdp-sweep-mpi PROPERTIES INSTALL_RPATH "")
set(_rover_mpi_system_dirs ${CMAKE_PLATFORM_IMPLICIT_LINK_DIRECTORIES} ${CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES})
list(FIND _rover_mpi_system_dirs "${CMAKE_INSTALL_FULL_LIBDIR}" _rover_mpi_system_libdir)
if(_rover_mpi_system_libdir EQUAL -1)
  file(RELATIVE_PATH _rover_mpi_rel "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
  set_target_properties(rover-mdp-sweep-mpi PROPERTIES INSTALL_RPATH "$ORIGIN/${_rover_mpi_rel}")
endif()
install(TARGETS rover-mdp-sweep-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sweep_mpi)
