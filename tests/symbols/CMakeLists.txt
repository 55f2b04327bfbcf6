# Symbol hygiene of the shared library: only rover_* functions (and the
# version node ROVER_MDP_*) are exported, every ROVER_API function of the
# headers is exported, every export is listed in src/rover-mdp.map, and the
# SONAME is librover-mdp.so.<ABI major>.
find_program(ROVER_NM NAMES nm REQUIRED)
find_program(ROVER_READELF NAMES readelf REQUIRED)

add_test(NAME symbols.exports
  COMMAND ${CMAKE_COMMAND}
    -DLIBRARY=$<TARGET_FILE:rover-mdp>
    -DNM=${ROVER_NM}
    -DREADELF=${ROVER_READELF}
    -DMAP=${PROJECT_SOURCE_DIR}/src/rover-mdp.map
    -DEXPECTED_SONAME=$<TARGET_SONAME_FILE_NAME:rover-mdp>
    -DABI_VERSION=${ROVER_ABI_VERSION}
    "-DHEADERS=${ROVER_PUBLIC_HEADERS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
set_tests_properties(symbols.exports PROPERTIES LABELS "symbols")

# The checker must catch what it is meant to catch: run it on a library that
# leaks a C++ symbol, misses a declared function and has the wrong SONAME.
add_library(rover_symbols_bad SHARED EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/bad_library.cpp)
set_target_properties(rover_symbols_bad PROPERTIES SOVERSION 99)
add_test(NAME symbols.checker_build_bad
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target rover_symbols_bad)
set_tests_properties(symbols.checker_build_bad PROPERTIES
  FIXTURES_SETUP rover_symbols_bad LABELS "symbols")
add_test(NAME symbols.checker_rejects_bad
  COMMAND ${CMAKE_COMMAND}
    -DLIBRARY=$<TARGET_FILE:rover_symbols_bad>
    -DNM=${ROVER_NM}
    -DREADELF=${ROVER_READELF}
    -DMAP=${PROJECT_SOURCE_DIR}/src/rover-mdp.map
    -DEXPECTED_SONAME=$<TARGET_SONAME_FILE_NAME:rover-mdp>
    -DABI_VERSION=${ROVER_ABI_VERSION}
    "-DHEADERS=${ROVER_PUBLIC_HEADERS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
set_tests_properties(symbols.checker_rejects_bad PROPERTIES
  FIXTURES_REQUIRED rover_symbols_bad
  # Each kind of problem must be found, not just any failure.
  PASS_REGULAR_EXPRESSION "leaks=[1-9][0-9]* missing=[1-9][0-9]* unmapped=[1-9][0-9]* soname=1"
  LABELS "symbols")
