# ABI guard: the built library against the committed baseline in abi/
# (scripts/abi-check.sh, docs/abi.md). It needs the library's DWARF, so in a
# build without debug information (Release) the test reports itself skipped;
# scripts/package.sh runs the same check on its -g build.
find_program(ROVER_ABIDIFF abidiff)
find_program(ROVER_ABIDW abidw)
if(NOT ROVER_ABIDIFF OR NOT ROVER_ABIDW)
  message(STATUS "rover-mdp: abigail-tools not found, no ABI test")
  return()
endif()
add_test(NAME abi.baseline
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/abi-check.sh $<TARGET_FILE:rover-mdp>)
set_tests_properties(abi.baseline PROPERTIES LABELS "abi" SKIP_RETURN_CODE 77)
