# cmake -DCLI=<program> -DOUTDIR=<dir> -DVERSION=<v> -DDOCDIR=<dir> [-DNAME=<name>] -P RoverManPage.cmake
# Writes the manual pages of a program from its own --help output:
# <name>.1.gz (the overview and every subcommand's help) and, as git does,
# <name>-<subcommand>.1.gz for each subcommand (with its own subcommands'
# help), so the pages cannot drift from the program. NAME defaults to
# rover-mdp; rover-mdp-sweep-mpi, which has no subcommands, gets one page.
# Built by the targets rover-mdp-man and rover-mdp-sweep-mpi-man
# (cmake/RoverInstall.cmake).
cmake_minimum_required(VERSION 3.25)
foreach(var CLI OUTDIR VERSION DOCDIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "RoverManPage.cmake: -D${var}=... is missing")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/RoverCliHelp.cmake)
if(NOT DEFINED NAME)
  set(NAME rover-mdp)
endif()
string(REPLACE "-" "\\-" roff_name "${NAME}")
string(TOUPPER "${roff_name}" title_name)

# Text for a no-fill block: roff must not see a backslash, a leading dot or
# quote as markup; '-' is written \- so options print as ASCII hyphens.
function(roff_literal out text)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  string(REGEX REPLACE "\n+$" "" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

function(roff_text out text)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# The one-line summary of a help text: its first line.
function(first_line out text)
  string(REGEX MATCH "^[^\n]*" line "${text}")
  set(${out} "${line}" PARENT_SCOPE)
endfunction()

function(write_page name text)
  file(WRITE "${OUTDIR}/${name}" "${text}")
  # gzip -9n: no name or time stamp inside, as Debian wants.
  execute_process(COMMAND gzip -9nf "${OUTDIR}/${name}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gzip failed on ${OUTDIR}/${name}")
  endif()
endfunction()

file(MAKE_DIRECTORY "${OUTDIR}")
string(TIMESTAMP date "%Y-%m-%d" UTC)
roff_text(docdir_roff "${DOCDIR}")
set(see_docs "The HTML reference and the pages of docs/ are in \\fI${docdir_roff}\\fR (package rover\\-mdp\\-doc).\n")

rover_help(overview)
first_line(first "${overview}")
# First line: "<name> <version>: <summary>".
string(REGEX REPLACE "^${NAME} [^:]*: *" "" summary "${first}")
if(summary STREQUAL "" OR summary STREQUAL first)
  set(summary "planetary rover MDP simulator, policies and learner")
endif()
roff_text(summary "${summary}")
rover_help_subcommands(subcommands "${overview}")

roff_literal(body "${overview}")
set(page ".TH ${title_name} 1 \"${date}\" \"rover\\-mdp ${VERSION}\" \"User Commands\"\n")
string(APPEND page ".SH NAME\n${roff_name} \\- ${summary}\n")
if(subcommands)
  string(APPEND page ".SH SYNOPSIS\n.B ${roff_name}\n[\\fIOPTIONS\\fR] \\fISUBCOMMAND\\fR [\\fIARGS\\fR]\n")
else()
  string(APPEND page ".SH SYNOPSIS\n.B ${roff_name}\n[\\fIOPTIONS\\fR] [\\fIARGS\\fR]\n")
endif()
string(APPEND page ".SH DESCRIPTION\n.nf\n${body}\n.fi\n")
set(see_also "")
if(subcommands)
  string(APPEND page ".SH SUBCOMMANDS\n")
  foreach(sub IN LISTS subcommands)
    rover_help(text ${sub})
    roff_literal(lit "${text}")
    string(REPLACE "-" "\\-" title "${sub}")
    string(APPEND page ".SS ${title}\n.nf\n${lit}\n.fi\n")
    list(APPEND see_also "\\fB${roff_name}\\-${title}\\fR(1)")

    # The subcommand's own page, with its subcommands' help.
    first_line(sub_summary "${text}")
    roff_text(sub_summary "${sub_summary}")
    string(TOUPPER "${title}" upper)
    set(sp ".TH ${title_name}\\-${upper} 1 \"${date}\" \"rover\\-mdp ${VERSION}\" \"User Commands\"\n")
    string(APPEND sp ".SH NAME\n${roff_name}\\-${title} \\- ${sub_summary}\n")
    string(APPEND sp ".SH SYNOPSIS\n.B ${roff_name} ${title}\n[\\fIOPTIONS\\fR]\n")
    string(APPEND sp ".SH DESCRIPTION\n.nf\n${lit}\n.fi\n")
    rover_help_subcommands(subsubs "${text}")
    foreach(ss IN LISTS subsubs)
      rover_help(sstext ${sub} ${ss})
      roff_literal(sslit "${sstext}")
      string(REPLACE "-" "\\-" sstitle "${ss}")
      string(APPEND sp ".SS ${title} ${sstitle}\n.nf\n${sslit}\n.fi\n")
    endforeach()
    string(APPEND sp ".SH SEE ALSO\n\\fB${roff_name}\\fR(1)\n.PP\n${see_docs}")
    write_page("${NAME}-${sub}.1" "${sp}")
  endforeach()
endif()
if(NOT NAME STREQUAL "rover-mdp")
  list(PREPEND see_also "\\fBrover\\-mdp\\fR(1)")
endif()
list(JOIN see_also ",\n" see_also)
string(APPEND page ".SH SEE ALSO\n${see_also}\n.PP\n${see_docs}")
write_page("${NAME}.1" "${page}")
