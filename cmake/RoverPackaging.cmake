# Debian packages, one per install component (cmake/RoverInstall.cmake):
#   cmake --build <build> --target package   ->   <build>/packages/*.deb
# Configure with -DCMAKE_INSTALL_PREFIX=/usr (scripts/package.sh does) so that
# GNUInstallDirs picks Debian's multiarch libdir. docs/packaging.md explains
# the choices and the lintian results.

set(ROVER_DEB_RELEASE 1 CACHE STRING "Debian revision of the packages (the part after '-')")
# The Maintainer field: who builds the packages, never a placeholder. Set
# -DROVER_DEB_MAINTAINER="Name <address>", or it is taken, as Debian's own
# tools do, from DEBFULLNAME and DEBEMAIL, else from the author of the last
# commit of the source tree.
set(_rover_maintainer_default "")
if(DEFINED ENV{DEBEMAIL} AND NOT "$ENV{DEBEMAIL}" STREQUAL "")
  if(DEFINED ENV{DEBFULLNAME} AND NOT "$ENV{DEBFULLNAME}" STREQUAL "")
    set(_rover_maintainer_default "$ENV{DEBFULLNAME} <$ENV{DEBEMAIL}>")
  elseif("$ENV{DEBEMAIL}" MATCHES "<")
    set(_rover_maintainer_default "$ENV{DEBEMAIL}")
  endif()
endif()
if(_rover_maintainer_default STREQUAL "")
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} log -1 "--format=%an <%ae>"
      OUTPUT_VARIABLE _rover_maintainer_default OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
      RESULT_VARIABLE _rover_git_rc)
    if(NOT _rover_git_rc EQUAL 0 OR NOT _rover_maintainer_default MATCHES "^[^<]+ <[^>]+@[^>]+>$")
      set(_rover_maintainer_default "")
    endif()
  endif()
endif()
set(ROVER_DEB_MAINTAINER "${_rover_maintainer_default}"
    CACHE STRING "Maintainer field of the Debian packages (Name <address>)")
if(ROVER_DEB_MAINTAINER STREQUAL "")
  message(STATUS "rover-mdp: no package maintainer known; set -DROVER_DEB_MAINTAINER=\"Name <address>\" "
                 "(or DEBFULLNAME and DEBEMAIL) before building the Debian packages")
endif()
set(ROVER_DEB_VERSION "${PROJECT_VERSION}-${ROVER_DEB_RELEASE}")

if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  message(STATUS "rover-mdp: CMAKE_INSTALL_PREFIX is not /usr; the 'package' target still "
                 "installs into /usr, but with libdir '${CMAKE_INSTALL_LIBDIR}'")
endif()

# Package names, per component.
set(ROVER_DEB_runtime librover-mdp${ROVER_ABI_VERSION})
set(ROVER_DEB_development librover-mdp-dev)
set(ROVER_DEB_cli rover-mdp)
set(ROVER_DEB_python python3-rover-mdp)
set(ROVER_DEB_lua lua-rover-mdp)
set(ROVER_DEB_doc rover-mdp-doc)
set(ROVER_DEB_sweep_mpi rover-mdp-sweep-mpi)

set(ROVER_DEB_COMPONENTS runtime development)
if(ROVER_HAVE_CLI)
  list(APPEND ROVER_DEB_COMPONENTS cli)
endif()
if(ROVER_HAVE_PYTHON)
  list(APPEND ROVER_DEB_COMPONENTS python)
endif()
if(ROVER_HAVE_LUA)
  list(APPEND ROVER_DEB_COMPONENTS lua)
endif()
if(ROVER_HAVE_DOC)
  list(APPEND ROVER_DEB_COMPONENTS doc)
endif()
if(ROVER_HAVE_SWEEP_MPI)
  list(APPEND ROVER_DEB_COMPONENTS sweep_mpi)
endif()

# /usr/share/doc/<package>/{copyright,changelog.Debian.gz} for each package.
# EXCLUDE_FROM_ALL: a plain `cmake --install` leaves them out; CPack installs
# component by component, which includes them.
set(ROVER_DEB_DIR ${PROJECT_BINARY_DIR}/debian)
file(MAKE_DIRECTORY ${ROVER_DEB_DIR})
# The date honours SOURCE_DATE_EPOCH, so rebuilt packages are identical.
string(TIMESTAMP ROVER_DEB_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
configure_file(${PROJECT_SOURCE_DIR}/cmake/debian/changelog.in ${ROVER_DEB_DIR}/changelog @ONLY)
execute_process(
  COMMAND gzip -9n -c ${ROVER_DEB_DIR}/changelog
  OUTPUT_FILE ${ROVER_DEB_DIR}/changelog.Debian.gz
  RESULT_VARIABLE _rover_gzip)
if(NOT _rover_gzip EQUAL 0)
  message(FATAL_ERROR "gzip -9n of the Debian changelog failed")
endif()
# The licence text goes in as a DEP-5 paragraph: each line indented by one
# space, empty lines as " .".
file(STRINGS ${PROJECT_SOURCE_DIR}/LICENSE _rover_license_lines)
set(_rover_license_body "")
foreach(line IN LISTS _rover_license_lines)
  if(line STREQUAL "")
    string(APPEND _rover_license_body " .\n")
  else()
    string(APPEND _rover_license_body " ${line}\n")
  endif()
endforeach()
if(PROJECT_HOMEPAGE_URL STREQUAL "")
  set(ROVER_DEB_COPYRIGHT_SOURCE "")
else()
  set(ROVER_DEB_COPYRIGHT_SOURCE "Source: ${PROJECT_HOMEPAGE_URL}\n")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/debian/copyright.in ${ROVER_DEB_DIR}/copyright @ONLY)
# The upstream changelog (CHANGELOG.md), as Debian installs it: changelog.gz.
execute_process(
  COMMAND gzip -9n -c ${PROJECT_SOURCE_DIR}/CHANGELOG.md
  OUTPUT_FILE ${ROVER_DEB_DIR}/changelog.gz
  RESULT_VARIABLE _rover_gzip)
if(NOT _rover_gzip EQUAL 0)
  message(FATAL_ERROR "gzip -9n of CHANGELOG.md failed")
endif()
file(APPEND ${ROVER_DEB_DIR}/copyright "${_rover_license_body}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/cmake/debian/changelog.in
  ${PROJECT_SOURCE_DIR}/cmake/debian/copyright.in ${PROJECT_SOURCE_DIR}/CHANGELOG.md)

foreach(comp IN LISTS ROVER_DEB_COMPONENTS)
  install(FILES ${ROVER_DEB_DIR}/copyright ${ROVER_DEB_DIR}/changelog.Debian.gz ${ROVER_DEB_DIR}/changelog.gz
    DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/${ROVER_DEB_${comp}}
    COMPONENT ${comp}
    EXCLUDE_FROM_ALL)
endforeach()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rover-mdp)
set(CPACK_PACKAGE_VENDOR "rover-mdp developers")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_STRIP_FILES ON)
set(CPACK_COMPONENTS_ALL ${ROVER_DEB_COMPONENTS})

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE ${ROVER_DEB_RELEASE})
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${ROVER_DEB_MAINTAINER}")
if(NOT PROJECT_HOMEPAGE_URL STREQUAL "")
  set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${PROJECT_HOMEPAGE_URL}")
endif()
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The command links librover-mdp.so.1, which is in none of the installed
# packages yet: dpkg-shlibdeps finds it in the build tree, and the exact
# dependency on librover-mdp1 is written out below.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${PROJECT_BINARY_DIR}/src)

set(_rover_exact "${ROVER_DEB_runtime} (= ${ROVER_DEB_VERSION})")
# Descriptions: CPack indents the lines and turns an empty line into " .".
# CPackDeb puts CPACK_PACKAGE_DESCRIPTION_SUMMARY in front of every
# component's description unless it is left at CPack's own default, so it is
# set to exactly that default: each package's first line is its synopsis.
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${CMAKE_PROJECT_NAME} built using CMake")
set(_rover_long_intro
  "rover-mdp models a planetary rover's day of science as a Markov decision\nprocess (after Bernstein et al., 2001): a simulator, threshold and tabular\npolicies, parallel Monte Carlo evaluation with t-tests, and first-visit\nMonte Carlo control, behind a C API with a stable ABI.")
# Only the runtime package holds a shared library, so only it gets a shlibs
# file ("librover-mdp 1 librover-mdp1 (>= <version>)").
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")

# Runtime library.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME ${ROVER_DEB_runtime})
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION libs)
# The ldconfig trigger that Debian policy asks for. CPack 3.25 also writes
# postinst/postrm scripts calling ldconfig (docs/packaging.md, lintian).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/cmake/debian/triggers)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
  "rover MDP simulator and learner - shared library\n${_rover_long_intro}\n\nThis package contains the shared library.")

# Development files.
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME ${ROVER_DEB_development})
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS "${_rover_exact}")
set(CPACK_COMPONENT_DEVELOPMENT_DESCRIPTION
  "rover MDP simulator and learner - development files\n${_rover_long_intro}\n\nThis package contains the C headers, the pkg-config file and the CMake\npackage (find_package(rover-mdp)) needed to build programs against it.")

# Command.
set(CPACK_DEBIAN_CLI_PACKAGE_NAME ${ROVER_DEB_cli})
set(CPACK_DEBIAN_CLI_PACKAGE_SECTION science)
set(CPACK_DEBIAN_CLI_PACKAGE_DEPENDS "${_rover_exact}")
set(CPACK_COMPONENT_CLI_DESCRIPTION
  "rover MDP simulator and learner - command-line tool\n${_rover_long_intro}\n\nThis package contains the rover-mdp command, which evaluates and compares\npolicies, learns with Monte Carlo control and reproduces the paper's runs.")

# Python binding (ctypes: no compiled code, so one package for every architecture).
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME ${ROVER_DEB_python})
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_DEBIAN_PYTHON_PACKAGE_ARCHITECTURE all)
# NumPy is required since 1.2 (docs/python.md says why); gymnasium is not in Debian.
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3, python3-numpy, ${_rover_exact}")
# Byte-compilation at install and its removal before removal, as dh_python3
# does, so that purging leaves no __pycache__ behind.
set(CPACK_DEBIAN_PYTHON_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/cmake/debian/python/postinst ${PROJECT_SOURCE_DIR}/cmake/debian/python/prerm)
set(CPACK_DEBIAN_PYTHON_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_COMPONENT_PYTHON_DESCRIPTION
  "rover MDP simulator and learner - Python 3 binding\n${_rover_long_intro}\n\nThis package contains the rover_mdp module for Python 3.")

# Lua binding (LuaJIT FFI).
set(CPACK_DEBIAN_LUA_PACKAGE_NAME ${ROVER_DEB_lua})
set(CPACK_DEBIAN_LUA_PACKAGE_SECTION interpreters)
set(CPACK_DEBIAN_LUA_PACKAGE_ARCHITECTURE all)
set(CPACK_DEBIAN_LUA_PACKAGE_DEPENDS "luajit, ${_rover_exact}")
set(CPACK_COMPONENT_LUA_DESCRIPTION
  "rover MDP simulator and learner - LuaJIT binding\n${_rover_long_intro}\n\nThis package contains the rover_mdp module for LuaJIT (FFI).")

# Documentation.
set(CPACK_DEBIAN_DOC_PACKAGE_NAME ${ROVER_DEB_doc})
set(CPACK_DEBIAN_DOC_PACKAGE_SECTION doc)
set(CPACK_DEBIAN_DOC_PACKAGE_ARCHITECTURE all)
set(CPACK_COMPONENT_DOC_DESCRIPTION
  "rover MDP simulator and learner - documentation\n${_rover_long_intro}\n\nThis package contains the HTML reference of the C API and the\nspecification pages: the model, the C API contract, the command line,\nthe bindings, reproduction, performance and packaging.")

# `rover-mdp sweep --plot` (scripts/sweep_plot.py) and `experiment ... --plot`
# (scripts/experiment_plot.py) need matplotlib.
set(CPACK_DEBIAN_CLI_PACKAGE_SUGGESTS python3-matplotlib)

# MPI sweep runner (docs/sweep.md). dpkg-shlibdeps adds the Open MPI
# library; mpirun comes from openmpi-bin.
set(CPACK_DEBIAN_SWEEP_MPI_PACKAGE_NAME ${ROVER_DEB_sweep_mpi})
set(CPACK_DEBIAN_SWEEP_MPI_PACKAGE_SECTION science)
set(CPACK_DEBIAN_SWEEP_MPI_PACKAGE_DEPENDS "openmpi-bin, ${_rover_exact}")
set(CPACK_COMPONENT_SWEEP_MPI_DESCRIPTION
  "rover MDP simulator and learner - MPI sweep runner\n${_rover_long_intro}\n\nThis package contains rover-mdp-sweep-mpi, which runs the parameter x policy\nx seed grids of 'rover-mdp sweep' across the ranks of an MPI job\n(mpirun), resumably, with the same results as on one process.")

include(CPack)
