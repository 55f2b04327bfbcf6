# cmake -DCLI=<rover-mdp> -DOUT=<file> -P RoverCompletion.cmake
# Writes the bash completion of the command from its own --help output: the
# subcommands at each level, each subcommand's options, file names after
# options that take a FILE, DIR or POLICY, and the values an option allows
# when it allows a list of names (--format, --algorithm, --actions...: asked
# of the command itself, rover_option_values), else those its description
# lists. Built by the target rover-mdp-completion
# (cmake/RoverInstall.cmake); needs nothing but bash (not the
# bash-completion package's helpers).
cmake_minimum_required(VERSION 3.25)
foreach(var CLI OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "RoverCompletion.cmake: -D${var}=... is missing")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/RoverCliHelp.cmake)

set(cases "")
set(values_cases "")
set(all_files "")
# One "case" arm per command path ("", "learn", "policy show", ...).
function(visit path)
  string(REPLACE " " ";" words "${path}")
  rover_help(text ${words})
  rover_help_subcommands(subs "${text}")
  rover_help_options(opt "${text}")
  list(JOIN subs " " subs_text)
  list(JOIN opt_names " " opts_text)
  string(APPEND cases "        \"${path}\") subs=\"${subs_text}\"; opts=\"${opts_text}\" ;;\n")
  foreach(o IN LISTS opt_names)
    string(REGEX REPLACE "^-+" "" key "${o}")
    string(REPLACE "-" "_" key "${key}")
    set(values "")
    if(o IN_LIST opt_valued AND NOT o IN_LIST opt_files)
      rover_option_values(values "${o}" ${words})
    endif()
    if(NOT values AND DEFINED opt_values_${key})
      set(values "${opt_values_${key}}")
    endif()
    if(values)
      list(JOIN values " " v)
      string(APPEND values_cases "        \"${path}|${o}\") COMPREPLY=($(compgen -W \"${v}\" -- \"$cur\")); return ;;\n")
    endif()
  endforeach()
  foreach(f IN LISTS opt_files)
    string(APPEND values_cases "        \"${path}|${f}\") COMPREPLY=($(compgen -f -- \"$cur\")); compopt -o filenames 2>/dev/null; return ;;\n")
  endforeach()
  set(cases "${cases}" PARENT_SCOPE)
  set(values_cases "${values_cases}" PARENT_SCOPE)
  foreach(s IN LISTS subs)
    if(path STREQUAL "")
      visit("${s}")
    else()
      visit("${path} ${s}")
    endif()
    set(cases "${cases}" PARENT_SCOPE)
    set(values_cases "${values_cases}" PARENT_SCOPE)
  endforeach()
endfunction()
visit("")

file(WRITE "${OUT}" "# bash completion for rover-mdp. Generated from `rover-mdp --help` at build
# time (cmake/RoverCompletion.cmake); do not edit.
_rover_mdp() {
    local cur=\"\${COMP_WORDS[COMP_CWORD]}\" prev=\"\"
    [ \"$COMP_CWORD\" -gt 0 ] && prev=\"\${COMP_WORDS[COMP_CWORD-1]}\"
    local path=\"\" subs opts i w
    # The command path: the words before the cursor that are subcommands.
    for ((i = 1; i < COMP_CWORD; i++)); do
        w=\"\${COMP_WORDS[i]}\"
        case \"$w\" in -*) continue ;; esac
        _rover_mdp_level \"$path\"
        case \" $subs \" in *\" $w \"*) path=\"\${path:+$path }$w\" ;; esac
    done
    case \"$path|$prev\" in
${values_cases}    esac
    _rover_mdp_level \"$path\"
    if [[ \"$cur\" == -* ]]; then
        COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))
    elif [ -n \"$subs\" ]; then
        COMPREPLY=($(compgen -W \"$subs\" -- \"$cur\"))
    else
        COMPREPLY=($(compgen -f -- \"$cur\"))
        compopt -o filenames 2>/dev/null
    fi
}
_rover_mdp_level() {
    case \"$1\" in
${cases}        *) subs=\"\"; opts=\"\" ;;
    esac
}
complete -F _rover_mdp rover-mdp
")
