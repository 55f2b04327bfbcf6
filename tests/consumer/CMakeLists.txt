# Installs this build into a fresh prefix (cmake --install --prefix), then
# builds examples/c/quickstart.c against it with pkg-config and through an
# outside CMake project, and runs both (check-installed.sh).
# A second test checks the path logic of the generated rover-mdp.pc,
# including absolute CMAKE_INSTALL_LIBDIR / INCLUDEDIR.
find_program(ROVER_PKG_CONFIG NAMES pkg-config pkgconf)
if(NOT ROVER_PKG_CONFIG)
  message(WARNING "pkg-config not found: tests/consumer is not run")
  return()
endif()

set(_rover_consumer_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME consumer.install_and_build
  COMMAND ${CMAKE_COMMAND} -E env --unset=DESTDIR
    bash ${CMAKE_CURRENT_SOURCE_DIR}/run-consumer.sh
      ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${_rover_consumer_prefix}
      --prefix ${_rover_consumer_prefix}
      --libdir ${CMAKE_INSTALL_LIBDIR}
      --abi ${ROVER_ABI_VERSION}
      --version ${PROJECT_VERSION}
      --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/work
      --cc ${CMAKE_C_COMPILER}
      --cmake ${CMAKE_COMMAND})
set_tests_properties(consumer.install_and_build PROPERTIES
  LABELS "consumer"
  SKIP_RETURN_CODE 77
  TIMEOUT 600)

add_test(NAME consumer.pkgconfig_paths
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/pc-paths
    -DPKG_CONFIG=${ROVER_PKG_CONFIG}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/pkgconfig_paths.cmake)
set_tests_properties(consumer.pkgconfig_paths PROPERTIES LABELS "consumer")
