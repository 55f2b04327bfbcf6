# The documentation must say what the code does: these tests compare the
# pages in docs/ with the library.
add_test(NAME docs.model_defaults
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_model_doc.py
          $<TARGET_FILE:rover-mdp> ${PROJECT_SOURCE_DIR}/docs/model.md
          ${PROJECT_SOURCE_DIR}/src/model/params_list.hpp)
set_tests_properties(docs.model_defaults PROPERTIES LABELS "docs")

# The check above must be able to fail: hand-edited copies of the table.
add_test(NAME docs.model_defaults_refuses_edits
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_model_doc_fails.py
          ${CMAKE_CURRENT_SOURCE_DIR}/check_model_doc.py
          $<TARGET_FILE:rover-mdp> ${PROJECT_SOURCE_DIR}/docs/model.md
          ${PROJECT_SOURCE_DIR}/src/model/params_list.hpp)
set_tests_properties(docs.model_defaults_refuses_edits PROPERTIES LABELS "docs")

# Every relative link (and #anchor) of README.md and docs/*.md resolves; the
# second test shows that the check catches broken ones.
add_test(NAME docs.links
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.links PROPERTIES LABELS "docs")
add_test(NAME docs.links_refuses_broken
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.links_refuses_broken PROPERTIES LABELS "docs")

# The include rules of docs/architecture.md hold for every file of src/, and
# the checker catches edits of its table.
add_test(NAME docs.layers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs.layers_refuses_edits
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.layers docs.layers_refuses_edits PROPERTIES LABELS "docs")
