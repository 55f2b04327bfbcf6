# Install rules. Components:
#   runtime      librover-mdp.so.<release> and its SONAME link  -> librover-mdp1
#   development  headers, librover-mdp.so link, static library, rover-mdp.pc
#                (and rover-mdp-static.pc with the static library),
#                CMake package files                             -> librover-mdp-dev
#   cli          the rover-mdp command                           -> rover-mdp
#   python       the rover_mdp Python package                    -> python3-rover-mdp
#   lua          the rover_mdp LuaJIT module                     -> lua-rover-mdp
#   doc          HTML reference, docs/*.md, CHANGELOG.md         -> rover-mdp-doc
# Debian package names in cmake/RoverPackaging.cmake.
include(CMakePackageConfigHelpers)

set(ROVER_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/rover-mdp"
    CACHE STRING "Where the CMake package files go (relative to the prefix or absolute)")
set(ROVER_INSTALL_PYTHONDIR "lib/python3/dist-packages"
    CACHE STRING "Where the rover_mdp Python package goes (Debian's dist-packages layout)")
set(ROVER_INSTALL_LUADIR "${CMAKE_INSTALL_DATADIR}/lua/5.1"
    CACHE STRING "Where rover_mdp.lua goes (LuaJIT is a Lua 5.1)")
set(ROVER_INSTALL_BASH_COMPLETIONDIR "${CMAKE_INSTALL_DATADIR}/bash-completion/completions"
    CACHE STRING "Where the bash completion of rover-mdp goes (bash-completion loads it on demand)")
# ROVER_INSTALL_DOCDIR (the documentation package's directory, which the
# manual pages and --help name) is set in the top-level CMakeLists.txt.

install(TARGETS rover-mdp
  EXPORT rover-mdp-targets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    COMPONENT runtime
    NAMELINK_COMPONENT development
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    COMPONENT runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Separate export set: only the static library needs Threads at find time.
set(ROVER_HAVE_STATIC_LIBRARY OFF)
if(TARGET rover-mdp-static)
  set(ROVER_HAVE_STATIC_LIBRARY ON)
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
  # CPack strips shared libraries and executables (CPACK_STRIP_FILES), not
  # archives: strip the packaged one too, with the options dh_strip uses for
  # static libraries (cmake --install --strip does it as well).
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(_rover_static_path "${CMAKE_INSTALL_LIBDIR}/$<TARGET_FILE_NAME:rover-mdp-static>")
  else()
    set(_rover_static_path "\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_FILE_NAME:rover-mdp-static>")
  endif()
  install(CODE "if(CMAKE_INSTALL_DO_STRIP)
  execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-debug --remove-section=.comment --remove-section=.note
                          --enable-deterministic-archives
                          \"\$ENV{DESTDIR}${_rover_static_path}\" RESULT_VARIABLE _rover_rc)
  if(NOT _rover_rc EQUAL 0)
    message(FATAL_ERROR \"strip of the static library failed\")
  endif()
endif()" COMPONENT development)
endif()

install(FILES ${ROVER_PUBLIC_HEADERS} ${ROVER_GENERATED_HEADERS}
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rover-mdp
  COMPONENT development)

install(EXPORT rover-mdp-targets
  NAMESPACE rover-mdp::
  DESTINATION ${ROVER_INSTALL_CMAKEDIR}
  COMPONENT development)

# The C++ runtime the static library needs, for consumers that link it from
# a C-only project (rover-mdp-config.cmake adds it there; with CXX enabled
# CMake's C++ linker brings it in). GCC's libstdc++ (and libm, which it
# needs), or libc++ when the library was built with clang -stdlib=libc++.
set(ROVER_CXX_RUNTIME "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(ROVER_CXX_RUNTIME "stdc++;m")
elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  if(CMAKE_CXX_FLAGS MATCHES "-stdlib=libc\\+\\+")
    set(ROVER_CXX_RUNTIME "c++")
  else()
    set(ROVER_CXX_RUNTIME "stdc++;m")
  endif()
endif()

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

# scdoc and the interpreter of docs/man/man_pages.py, which make the manual pages.
macro(rover_need_scdoc)
  find_program(ROVER_SCDOC scdoc)
  if(NOT ROVER_SCDOC)
    message(FATAL_ERROR "rover-mdp: scdoc (Debian package scdoc) makes the manual pages; "
                        "install it with scripts/install-deps.sh")
  endif()
  set(ROVER_MAN_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter of docs/man/man_pages.py")
endmacro()

# The command: src/cli/CMakeLists.txt defines the target rover-mdp-cli and
# its install rule (component cli, with its RPATH choice); packaging only needs
# to know that it exists.
if(TARGET rover-mdp-cli)
  set(ROVER_HAVE_CLI ON)
  # Its manual pages (rover-mdp.1 and one per subcommand), written in
  # docs/man/*.1.scd with their OPTIONS taken from the command's --help,
  # made by scdoc (docs/man/man_pages.py); and its bash completion, made
  # from --help (cmake/RoverCompletion.cmake). The pages point at the
  # installed docs of rover-mdp-doc.
  rover_need_scdoc()
  file(GLOB _rover_man_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/man/*.1.scd)
  set(ROVER_MAN_DIR ${PROJECT_BINARY_DIR}/man)
  set(_rover_man_stamp ${ROVER_MAN_DIR}/rover-mdp.1.gz)
  add_custom_command(OUTPUT ${_rover_man_stamp}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${ROVER_MAN_DIR}
    COMMAND ${ROVER_MAN_PYTHON} ${PROJECT_SOURCE_DIR}/docs/man/man_pages.py --program $<TARGET_FILE:rover-mdp-cli>
            --src ${PROJECT_SOURCE_DIR}/docs/man --out ${ROVER_MAN_DIR} --scdoc ${ROVER_SCDOC}
            --version ${PROJECT_VERSION} --docdir ${ROVER_INSTALL_FULL_DOCDIR}
    DEPENDS rover-mdp-cli ${PROJECT_SOURCE_DIR}/docs/man/man_pages.py ${_rover_man_sources}
    COMMENT "Manual pages rover-mdp.1 and rover-mdp-*.1 from docs/man"
    VERBATIM)
  add_custom_target(rover-mdp-man ALL DEPENDS ${_rover_man_stamp})
  install(DIRECTORY ${ROVER_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT cli
    FILES_MATCHING PATTERN "*.1.gz")
  set(ROVER_COMPLETION_FILE ${PROJECT_BINARY_DIR}/completion/rover-mdp)
  add_custom_command(OUTPUT ${ROVER_COMPLETION_FILE}
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rover-mdp-cli> -DOUT=${ROVER_COMPLETION_FILE}
            -P ${PROJECT_SOURCE_DIR}/cmake/RoverCompletion.cmake
    DEPENDS rover-mdp-cli ${PROJECT_SOURCE_DIR}/cmake/RoverCompletion.cmake ${PROJECT_SOURCE_DIR}/cmake/RoverCliHelp.cmake
    COMMENT "bash completion of rover-mdp from rover-mdp --help"
    VERBATIM)
  add_custom_target(rover-mdp-completion ALL DEPENDS ${ROVER_COMPLETION_FILE})
  install(FILES ${ROVER_COMPLETION_FILE} DESTINATION ${ROVER_INSTALL_BASH_COMPLETIONDIR} COMPONENT cli)
  # `rover-mdp sweep --plot` runs it with /usr/bin/python3 (docs/sweep.md).
  install(FILES ${PROJECT_SOURCE_DIR}/scripts/sweep_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rover-mdp COMPONENT cli)
  # `rover-mdp experiment learners|variants --plot` (docs/learners.md, docs/variants.md).
  install(FILES ${PROJECT_SOURCE_DIR}/scripts/experiment_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rover-mdp COMPONENT cli)
  # `rover-mdp benchmark`'s reference figures: the one file the Python package ships too (docs/benchmark.md).
  install(FILES ${PROJECT_SOURCE_DIR}/bindings/python/rover_mdp/benchmark_reference.json
          DESTINATION ${CMAKE_INSTALL_DATADIR}/rover-mdp COMPONENT cli)
else()
  set(ROVER_HAVE_CLI OFF)
endif()

# The MPI sweep runner (src/sweep-mpi, only when MPI was found): its own
# component and package, with its manual page.
if(TARGET rover-mdp-sweep-mpi)
  set(ROVER_HAVE_SWEEP_MPI ON)
  rover_need_scdoc()
  # Its own directory: the command's (man/) is remade whole by rover-mdp-man.
  set(_rover_mpi_man ${PROJECT_BINARY_DIR}/man-sweep-mpi/rover-mdp-sweep-mpi.1.gz)
  add_custom_command(OUTPUT ${_rover_mpi_man}
    COMMAND ${ROVER_MAN_PYTHON} ${PROJECT_SOURCE_DIR}/docs/man/man_pages.py --program $<TARGET_FILE:rover-mdp-sweep-mpi>
            --name rover-mdp-sweep-mpi --src ${PROJECT_SOURCE_DIR}/docs/man --out ${PROJECT_BINARY_DIR}/man-sweep-mpi
            --scdoc ${ROVER_SCDOC} --version ${PROJECT_VERSION} --docdir ${ROVER_INSTALL_FULL_DOCDIR}
    DEPENDS rover-mdp-sweep-mpi ${PROJECT_SOURCE_DIR}/docs/man/man_pages.py
            ${PROJECT_SOURCE_DIR}/docs/man/rover-mdp-sweep-mpi.1.scd
    COMMENT "Manual page rover-mdp-sweep-mpi.1 from docs/man"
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
    FILES_MATCHING PATTERN "*.py" PATTERN "py.typed" PATTERN "benchmark_reference.json"
    PATTERN "__pycache__" EXCLUDE)
  # The distribution's metadata, as pip writes it, so that
  # importlib.metadata.version("rover-mdp") works for the installed package
  # too. No RECORD file: pip then refuses to uninstall what dpkg installed.
  set(_rover_distinfo "rover_mdp-${PROJECT_VERSION}.dist-info")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/python/METADATA.in
    ${PROJECT_BINARY_DIR}/python/${_rover_distinfo}/METADATA @ONLY)
  file(WRITE ${PROJECT_BINARY_DIR}/python/${_rover_distinfo}/top_level.txt "rover_mdp\n")
  file(WRITE ${PROJECT_BINARY_DIR}/python/${_rover_distinfo}/INSTALLER "dpkg\n")
  install(DIRECTORY ${PROJECT_BINARY_DIR}/python/${_rover_distinfo}
    DESTINATION ${ROVER_INSTALL_PYTHONDIR}
    COMPONENT python)
  set(ROVER_HAVE_PYTHON ON)
else()
  set(ROVER_HAVE_PYTHON OFF)
endif()

set(ROVER_LUA_MODULE ${PROJECT_SOURCE_DIR}/bindings/lua/rover_mdp.lua)
if(EXISTS ${ROVER_LUA_MODULE})
  install(FILES ${ROVER_LUA_MODULE} DESTINATION ${ROVER_INSTALL_LUADIR} COMPONENT lua)
  # The experimental families' modules (docs/lua.md), beside it.
  install(FILES ${PROJECT_SOURCE_DIR}/bindings/lua/rover_mdp_solver.lua ${PROJECT_SOURCE_DIR}/bindings/lua/rover_mdp_learners.lua
                ${PROJECT_SOURCE_DIR}/bindings/lua/rover_mdp_variants.lua
                ${PROJECT_SOURCE_DIR}/bindings/lua/rover_mdp_benchmark.lua
          DESTINATION ${ROVER_INSTALL_LUADIR} COMPONENT lua)
  set(ROVER_HAVE_LUA ON)
else()
  set(ROVER_HAVE_LUA OFF)
endif()

# Documentation: the Doxygen HTML reference (the 'docs' target, which must
# have been built: scripts/package.sh builds it first), the pages of docs/
# with their pictures, and the README. OPTIONAL: a build without the
# reference still installs the pages.
if(ROVER_BUILD_DOCS)
  install(DIRECTORY ${PROJECT_BINARY_DIR}/docs/html
    DESTINATION ${ROVER_INSTALL_DOCDIR}
    COMPONENT doc
    OPTIONAL)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/
    DESTINATION ${ROVER_INSTALL_DOCDIR}
    COMPONENT doc
    FILES_MATCHING PATTERN "*.md" PATTERN "*.png" PATTERN "*.json")
  install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${ROVER_INSTALL_DOCDIR} COMPONENT doc)
  # The doc-base registration of the HTML reference (Debian's documentation
  # index), written at install time: see RoverInstallDocBase.cmake.in.
  configure_file(${PROJECT_SOURCE_DIR}/cmake/RoverInstallDocBase.cmake.in
                 ${PROJECT_BINARY_DIR}/cmake/RoverInstallDocBase.cmake @ONLY)
  install(SCRIPT ${PROJECT_BINARY_DIR}/cmake/RoverInstallDocBase.cmake COMPONENT doc)
  set(ROVER_HAVE_DOC ON)
else()
  set(ROVER_HAVE_DOC OFF)
endif()

