# `cmake --build <build> --target docs` writes the HTML reference of the
# public headers and of the pages docs/*.md into <build>/docs/html. Any
# Doxygen warning (an undocumented function, parameter or return value, a
# broken reference) fails the target.
find_package(Doxygen)
if(NOT DOXYGEN_FOUND)
  message(STATUS "rover-mdp: Doxygen not found, no 'docs' target")
  return()
endif()

file(GLOB ROVER_DOC_PAGES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.md)
list(SORT ROVER_DOC_PAGES)
# Pages written for a GitHub-style renderer only (heading anchors that
# Doxygen 1.9 does not generate, code spans across lines) would fail the
# warning-free run; they are listed here until they are made Doxygen-clean.
set(ROVER_DOCS_EXCLUDE_PAGES "" CACHE STRING
    "Pages of docs/ left out of the Doxygen reference (semicolon list of file names)")
foreach(page IN LISTS ROVER_DOCS_EXCLUDE_PAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${page})
    list(REMOVE_ITEM ROVER_DOC_PAGES ${CMAKE_CURRENT_SOURCE_DIR}/${page})
    message(STATUS "rover-mdp: docs/${page} is left out of the 'docs' target (ROVER_DOCS_EXCLUDE_PAGES)")
  endif()
endforeach()
set(ROVER_DOCS_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(_rover_doxygen_input ${ROVER_PUBLIC_HEADERS} ${ROVER_GENERATED_HEADERS} ${ROVER_DOC_PAGES})
# Doxygen's INPUT is a space-separated list; quote each item for paths with spaces.
set(ROVER_DOXYGEN_INPUT "")
foreach(item IN LISTS _rover_doxygen_input)
  string(APPEND ROVER_DOXYGEN_INPUT " \\\n    \"${item}\"")
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)

# The stamp is written only after Doxygen succeeded, so a failed run is
# repeated by the next build instead of being taken as up to date.
set(_rover_docs_stamp ${CMAKE_CURRENT_BINARY_DIR}/docs.stamp)
add_custom_command(
  OUTPUT ${_rover_docs_stamp}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/html ${_rover_docs_stamp}
  COMMAND Doxygen::doxygen ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  COMMAND ${CMAKE_COMMAND} -E touch ${_rover_docs_stamp}
  DEPENDS ${ROVER_PUBLIC_HEADERS} ${ROVER_GENERATED_HEADERS} ${ROVER_DOC_PAGES}
          ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "Doxygen: C API reference in ${CMAKE_CURRENT_BINARY_DIR}/html"
  VERBATIM)
add_custom_target(docs DEPENDS ${_rover_docs_stamp})
