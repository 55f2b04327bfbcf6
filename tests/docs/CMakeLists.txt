# The documentation must say what the code does: these tests compare the
# pages in docs/ with the library.
add_test(NAME docs.model_defaults
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_model_doc.py
          $<TARGET_FILE:rover-mdp> ${PROJECT_SOURCE_DIR}/docs/model.md)
set_tests_properties(docs.model_defaults PROPERTIES LABELS "docs")
