# The pure-Python reference implementation (rover_reference.py) as a test
# oracle: it must reproduce the library's episodes bit for bit. The helper
# program is the library's side: it dumps the default parameters and the
# per-episode returns through the public C API.

add_executable(rover_reference_helper reference_helper.c)
target_link_libraries(rover_reference_helper PRIVATE rover-mdp)

# Debian's interpreter first (the reference needs only the standard library;
# a python3 found earlier on PATH may be a separate build).
find_program(ROVER_REFERENCE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(ROVER_REFERENCE_PYTHON NAMES python3)

if(ROVER_REFERENCE_PYTHON)
  add_test(NAME reference.pcg32_known_answer
           COMMAND ${ROVER_REFERENCE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rover_reference.py selftest)
  add_test(NAME reference.exact_and_table2
           COMMAND ${ROVER_REFERENCE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rover_reference.py check
                   --helper $<TARGET_FILE:rover_reference_helper> --episodes 2000 --seed 1)
  set_tests_properties(reference.pcg32_known_answer reference.exact_and_table2 PROPERTIES
    LABELS reference
    TIMEOUT 600)
else()
  message(STATUS "rover-mdp: no python3 found; the reference tests are not registered")
endif()
