# Install rules. Components:
#   runtime      librover-mdp.so.<release> and its SONAME link  -> librover-mdp1
#   development  headers, librover-mdp.so link, static library, rover-mdp.pc,
#                CMake package files                             -> librover-mdp-dev
#   cli          the rover-mdp command                           -> rover-mdp
#   python       the rover_mdp Python package                    -> python3-rover-mdp
#   lua          the rover_mdp LuaJIT module                     -> lua-rover-mdp
# Debian package names in cmake/RoverPackaging.cmake.
include(CMakePackageConfigHelpers)

set(ROVER_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/rover-mdp"
    CACHE STRING "Where the CMake package files go (relative to the prefix or absolute)")
set(ROVER_INSTALL_PYTHONDIR "lib/python3/dist-packages"
    CACHE STRING "Where the rover_mdp Python package goes (Debian's dist-packages layout)")
set(ROVER_INSTALL_LUADIR "${CMAKE_INSTALL_DATADIR}/lua/5.1"
    CACHE STRING "Where rover_mdp.lua goes (LuaJIT is a Lua 5.1)")

install(TARGETS rover-mdp
  EXPORT rover-mdp-targets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    COMPONENT runtime
    NAMELINK_COMPONENT development
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    COMPONENT runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Separate export set: only the static library needs Threads at find time.
if(TARGET rover-mdp-static)
  set_target_properties(rover-mdp-static PROPERTIES EXPORT_NAME rover-mdp-static)
  install(TARGETS rover-mdp-static
    EXPORT rover-mdp-static-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      COMPONENT development
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT rover-mdp-static-targets
    NAMESPACE rover-mdp::
    DESTINATION ${ROVER_INSTALL_CMAKEDIR}
    COMPONENT development)
endif()

install(FILES ${ROVER_PUBLIC_HEADERS} ${ROVER_GENERATED_HEADERS}
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rover-mdp
  COMPONENT development)

install(EXPORT rover-mdp-targets
  NAMESPACE rover-mdp::
  DESTINATION ${ROVER_INSTALL_CMAKEDIR}
  COMPONENT development)

configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/rover-mdp-config.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/rover-mdp-config.cmake
  INSTALL_DESTINATION ${ROVER_INSTALL_CMAKEDIR})
# Release majors and ABI majors move together (an incompatible change bumps
# both), so "same release major" is "same ABI".
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/cmake/rover-mdp-config-version.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES
    ${PROJECT_BINARY_DIR}/cmake/rover-mdp-config.cmake
    ${PROJECT_BINARY_DIR}/cmake/rover-mdp-config-version.cmake
  DESTINATION ${ROVER_INSTALL_CMAKEDIR}
  COMPONENT development)

# rover-mdp.pc is written at install time: see RoverPkgConfig.cmake.
configure_file(${PROJECT_SOURCE_DIR}/cmake/RoverInstallPkgConfig.cmake.in
               ${PROJECT_BINARY_DIR}/cmake/RoverInstallPkgConfig.cmake @ONLY)
install(SCRIPT ${PROJECT_BINARY_DIR}/cmake/RoverInstallPkgConfig.cmake COMPONENT development)

# The command: src/cli/CMakeLists.txt defines the target rover-mdp-cli and
# its install rule (component cli, with its RPATH choice); packaging only needs
# to know that it exists.
if(TARGET rover-mdp-cli)
  set(ROVER_HAVE_CLI ON)
  # Its manual page, made from its --help output (cmake/RoverManPage.cmake).
  set(_rover_man ${PROJECT_BINARY_DIR}/man/rover-mdp.1.gz)
  add_custom_command(OUTPUT ${_rover_man}
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rover-mdp-cli> -DOUT=${_rover_man}
            -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/RoverManPage.cmake
    DEPENDS rover-mdp-cli ${PROJECT_SOURCE_DIR}/cmake/RoverManPage.cmake
    COMMENT "Manual page rover-mdp.1 from rover-mdp --help"
    VERBATIM)
  add_custom_target(rover-mdp-man ALL DEPENDS ${_rover_man})
  install(FILES ${_rover_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT cli)
  # `rover-mdp sweep --plot` runs it with /usr/bin/python3 (docs/sweep.md).
  install(FILES ${PROJECT_SOURCE_DIR}/scripts/sweep_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rover-mdp COMPONENT cli)
else()
  set(ROVER_HAVE_CLI OFF)
endif()

# The MPI sweep runner (src/sweep-mpi, only when MPI was found): its own
# component and package, with its manual page.
if(TARGET rover-mdp-sweep-mpi)
  set(ROVER_HAVE_SWEEP_MPI ON)
  set(_rover_mpi_man ${PROJECT_BINARY_DIR}/man/rover-mdp-sweep-mpi.1.gz)
  add_custom_command(OUTPUT ${_rover_mpi_man}
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rover-mdp-sweep-mpi> -DNAME=rover-mdp-sweep-mpi
            -DOUT=${_rover_mpi_man} -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/RoverManPage.cmake
    DEPENDS rover-mdp-sweep-mpi ${PROJECT_SOURCE_DIR}/cmake/RoverManPage.cmake
    COMMENT "Manual page rover-mdp-sweep-mpi.1 from rover-mdp-sweep-mpi --help"
    VERBATIM)
  add_custom_target(rover-mdp-sweep-mpi-man ALL DEPENDS ${_rover_mpi_man})
  install(FILES ${_rover_mpi_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT sweep_mpi)
else()
  set(ROVER_HAVE_SWEEP_MPI OFF)
endif()

# Bindings: plain files, installed only once they exist in the tree.
set(ROVER_PYTHON_PACKAGE_DIR ${PROJECT_SOURCE_DIR}/bindings/python/rover_mdp)
if(EXISTS ${ROVER_PYTHON_PACKAGE_DIR}/__init__.py)
  install(DIRECTORY ${ROVER_PYTHON_PACKAGE_DIR}
    DESTINATION ${ROVER_INSTALL_PYTHONDIR}
    COMPONENT python
    FILES_MATCHING PATTERN "*.py" PATTERN "py.typed"
    PATTERN "__pycache__" EXCLUDE)
  set(ROVER_HAVE_PYTHON ON)
else()
  set(ROVER_HAVE_PYTHON OFF)
endif()

set(ROVER_LUA_MODULE ${PROJECT_SOURCE_DIR}/bindings/lua/rover_mdp.lua)
if(EXISTS ${ROVER_LUA_MODULE})
  install(FILES ${ROVER_LUA_MODULE} DESTINATION ${ROVER_INSTALL_LUADIR} COMPONENT lua)
  set(ROVER_HAVE_LUA ON)
else()
  set(ROVER_HAVE_LUA OFF)
endif()
