# Reading the rover-mdp command's own --help output, for the bash completion
# made from it at build time (RoverCompletion.cmake), so that it cannot drift
# from the program. CLI must be set to the command's path.

# The --help text of `rover-mdp <words...>`.
function(rover_help out)
  execute_process(COMMAND ${CLI} ${ARGN} --help
    OUTPUT_VARIABLE text ERROR_VARIABLE err RESULT_VARIABLE rc
    ENCODING UTF-8)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "`${CLI} ${ARGN} --help` failed (${rc}): ${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# The lines of a help text as a CMake list. Brackets and semicolons would
# change how CMake splits a list ("[0, 1]" hides the separators inside it),
# and nothing read from the lines needs them.
function(rover_help_lines out text)
  string(REGEX REPLACE "[][;]" " " text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()

# The indented names under "Subcommands:" of a help text.
function(rover_help_subcommands out text)
  set(names "")
  if(text MATCHES "\nSubcommands:\n(.*)$")
    rover_help_lines(lines "${CMAKE_MATCH_1}")
    foreach(line IN LISTS lines)
      if(line MATCHES "^  +([a-z][a-z0-9-]*)( |$)")
        list(APPEND names "${CMAKE_MATCH_1}")
      elseif(line MATCHES "^[^ ]")
        break()
      endif()
    endforeach()
  endif()
  set(${out} "${names}" PARENT_SCOPE)
endfunction()

# The options under "Options:": sets <prefix>_names (every spelling, such as
# -h and --help), <prefix>_files (those whose value is a FILE or a DIR),
# <prefix>_valued (those that take a value) and,
# for options whose description lists "Output format: a|b|c" or
# "... (a|b)" values, <prefix>_values_<name-without-dashes> (a;b;c).
function(rover_help_options prefix text)
  set(names "")
  set(files "")
  if(text MATCHES "\nOptions:\n(.*)$")
    rover_help_lines(lines "${CMAKE_MATCH_1}")
    foreach(line IN LISTS lines)
      if(line MATCHES "^  +(-[-a-zA-Z0-9,]+)( +([A-Z][A-Z_]*))?(.*)$")
        set(spellings "${CMAKE_MATCH_1}")
        set(type "${CMAKE_MATCH_3}")
        set(desc "${CMAKE_MATCH_4}")
        string(REPLACE "," ";" spellings "${spellings}")
        list(APPEND names ${spellings})
        if(line MATCHES "^  +-[-a-zA-Z0-9,]+ [A-Za-z]")
          list(APPEND valued ${spellings})
        endif()
        if(type STREQUAL "FILE" OR type STREQUAL "DIR" OR type STREQUAL "POLICY")
          list(APPEND files ${spellings})
        endif()
        if(desc MATCHES ": ([a-z][a-z0-9-]*(\\|[a-z][a-z0-9-]*)+)")
          string(REPLACE "|" ";" values "${CMAKE_MATCH_1}")
          foreach(s IN LISTS spellings)
            string(REGEX REPLACE "^-+" "" key "${s}")
            string(REPLACE "-" "_" key "${key}")
            set(${prefix}_values_${key} "${values}" PARENT_SCOPE)
          endforeach()
        endif()
      elseif(line MATCHES "^[^ ]")
        break()
      endif()
    endforeach()
  endif()
  set(${prefix}_names "${names}" PARENT_SCOPE)
  set(${prefix}_files "${files}" PARENT_SCOPE)
  set(${prefix}_valued "${valued}" PARENT_SCOPE)
endfunction()

# The values an option of `rover-mdp <words...>` allows, when it allows a
# list of names (its OneOf check): the command is asked with a value that no
# list holds, and refuses it with "... is not one of a, b, c". --help comes
# last: CLI11 checks the values before it looks at --help, and an option
# without a list then only prints the help, so that nothing ever runs.
# Empty for an option that takes a number or a file.
function(rover_option_values out option)
  execute_process(COMMAND ${CLI} ${ARGN} ${option} @@@@@@@@ --help
    OUTPUT_VARIABLE ignored ERROR_VARIABLE err RESULT_VARIABLE rc ENCODING UTF-8)
  set(values "")
  if(err MATCHES "is not one of ([a-z0-9, -]+)")
    string(REGEX REPLACE "[, ]+$" "" list "${CMAKE_MATCH_1}")
    string(REPLACE ", " ";" values "${list}")
  endif()
  set(${out} "${values}" PARENT_SCOPE)
endfunction()
