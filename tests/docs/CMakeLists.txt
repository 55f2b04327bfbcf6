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

# Every fenced example of README.md and docs/*.md marked runnable
# (docs/contributing.md) runs as written against this build; the self-test
# shows that a broken example, or a marker that cannot run, fails it.
if(TARGET rover-mdp-cli)
  add_test(NAME docs.examples
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_examples.py
            --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR}
            --cli-dir $<TARGET_FILE_DIR:rover-mdp-cli> --library $<TARGET_FILE:rover-mdp>)
  set_tests_properties(docs.examples PROPERTIES LABELS "docs" TIMEOUT 900)
endif()
add_test(NAME docs.examples_refuses_broken
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_examples.py --self-test)
set_tests_properties(docs.examples_refuses_broken PROPERTIES LABELS "docs")

# No source, script, binding, test or doc outside CHANGELOG.md names an
# issue number (docs/contributing.md); the self-test shows the check finds them.
add_test(NAME docs.no_issue_numbers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_no_issue_numbers.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs.no_issue_numbers_refuses
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_no_issue_numbers.py --self-test)
set_tests_properties(docs.no_issue_numbers docs.no_issue_numbers_refuses PROPERTIES LABELS "docs")
