# Install test of the Debian packages (run.sh). Building packages takes a
# while and wants a build configured for /usr, so it is opt-in here:
#   -DROVER_TEST_PACKAGES=ON   ->  ctest -L package
# scripts/package.sh (and so .ci/run) runs run.sh directly on build-pkg/.
option(ROVER_TEST_PACKAGES "Register the CTest tests that build and check the Debian packages" OFF)
if(NOT ROVER_TEST_PACKAGES)
  return()
endif()
find_program(ROVER_DPKG_DEB dpkg-deb)
if(NOT ROVER_DPKG_DEB)
  message(WARNING "ROVER_TEST_PACKAGES is ON but dpkg-deb is missing: no package tests")
  return()
endif()

set(_rover_pkg_dir ${CMAKE_CURRENT_BINARY_DIR}/packages)
add_test(NAME install.build_packages
  COMMAND ${CMAKE_COMMAND} -E env --unset=DESTDIR
    ${CMAKE_CPACK_COMMAND} --config ${PROJECT_BINARY_DIR}/CPackConfig.cmake -B ${_rover_pkg_dir})
set_tests_properties(install.build_packages PROPERTIES
  FIXTURES_SETUP rover_debs LABELS "package" TIMEOUT 900)
add_test(NAME install.debs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${_rover_pkg_dir} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install.debs PROPERTIES
  FIXTURES_REQUIRED rover_debs LABELS "package" TIMEOUT 900)
