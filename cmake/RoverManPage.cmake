# cmake -DCLI=<rover-mdp> -DOUT=<rover-mdp.1.gz> -DVERSION=<v> -P RoverManPage.cmake
# Writes the manual page of the command from its own --help output (the
# overview and every subcommand's), so the page cannot drift from the
# program. Built by the target rover-mdp-man (cmake/RoverInstall.cmake).
cmake_minimum_required(VERSION 3.25)
foreach(var CLI OUT VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "RoverManPage.cmake: -D${var}=... is missing")
  endif()
endforeach()

function(help out)
  execute_process(COMMAND ${CLI} ${ARGN} --help
    OUTPUT_VARIABLE text ERROR_VARIABLE err RESULT_VARIABLE rc
    ENCODING UTF-8)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "`${CLI} ${ARGN} --help` failed (${rc}): ${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# Text for a no-fill block: roff must not see a backslash, a leading dot or
# quote as markup; '-' is written \- so options print as ASCII hyphens.
function(roff_literal out text)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  string(REGEX REPLACE "\n+$" "" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# NAME: the program (default rover-mdp; rover-mdp-sweep-mpi has a page too).
if(NOT DEFINED NAME)
  set(NAME rover-mdp)
endif()

help(overview)
# First line: "<name> <version>: <summary>".
string(REGEX MATCH "^[^\n]*" first "${overview}")
string(REGEX REPLACE "^${NAME} [^:]*: *" "" summary "${first}")
if(summary STREQUAL "" OR summary STREQUAL first)
  set(summary "planetary rover MDP simulator, policies and learner")
endif()
string(REPLACE "-" "\\-" summary "${summary}")

# Subcommands: the indented names under "Subcommands:".
set(subcommands "")
if(overview MATCHES "\nSubcommands:\n(.*)$")
  string(REPLACE "\n" ";" lines "${CMAKE_MATCH_1}")
  foreach(line IN LISTS lines)
    if(line MATCHES "^  +([a-z][a-z0-9-]*)( |$)")
      list(APPEND subcommands "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^[^ ]")
      break()
    endif()
  endforeach()
endif()

string(TIMESTAMP date "%Y-%m-%d" UTC)
roff_literal(body "${overview}")
string(TOUPPER "${NAME}" title_name)
string(REPLACE "-" "\\-" title_name "${title_name}")
string(REPLACE "-" "\\-" roff_name "${NAME}")
set(page ".TH ${title_name} 1 \"${date}\" \"rover\\-mdp ${VERSION}\" \"User Commands\"\n")
string(APPEND page ".SH NAME\n${roff_name} \\- ${summary}\n")
if(subcommands)
  string(APPEND page ".SH SYNOPSIS\n.B ${roff_name}\n[\\fIOPTIONS\\fR] \\fISUBCOMMAND\\fR [\\fIARGS\\fR]\n")
else()
  string(APPEND page ".SH SYNOPSIS\n.B ${roff_name}\n[\\fIOPTIONS\\fR] [\\fIARGS\\fR]\n")
endif()
string(APPEND page ".SH DESCRIPTION\n.nf\n${body}\n.fi\n")
if(subcommands)
  string(APPEND page ".SH SUBCOMMANDS\n")
  foreach(sub IN LISTS subcommands)
    help(text ${sub})
    roff_literal(text "${text}")
    string(REPLACE "-" "\\-" title "${sub}")
    string(APPEND page ".SS ${title}\n.nf\n${text}\n.fi\n")
  endforeach()
endif()
string(APPEND page ".SH SEE ALSO\nThe rover\\-mdp documentation, docs/ in the source tree.\n")

get_filename_component(dir "${OUT}" DIRECTORY)
string(REGEX REPLACE "\\.gz$" "" plain "${OUT}")
file(WRITE "${plain}" "${page}")
# gzip -9n: no name or time stamp inside, as Debian wants.
execute_process(COMMAND gzip -9n -c "${plain}" OUTPUT_FILE "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip failed on ${plain}")
endif()
