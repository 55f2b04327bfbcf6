# Writes rover-mdp.pc from rover-mdp.pc.in. Used at install time (through the
# script cmake/RoverInstallPkgConfig.cmake.in) so that the prefix recorded in
# the file is the one actually installed to (`cmake --install --prefix`, CPack),
# and by tests/consumer to check the path logic in script mode.

# A GNUInstallDirs value is either relative to the prefix or absolute (as
# distributions sometimes pass -DCMAKE_INSTALL_LIBDIR=/usr/lib64). Writing
# "${prefix}/<absolute path>" would give a path that does not exist, so an
# absolute value is used as it is and a relative one is put under the
# pkg-config variable named by `base`.
function(rover_pc_join out base dir)
  if(IS_ABSOLUTE "${dir}")
    set(${out} "${dir}" PARENT_SCOPE)
  elseif(dir STREQUAL "")
    set(${out} "\${${base}}" PARENT_SCOPE)
  else()
    set(${out} "\${${base}}/${dir}" PARENT_SCOPE)
  endif()
endfunction()

# rover_write_pc(TEMPLATE <file> OUTPUT <file> PREFIX <dir> LIBDIR <dir>
#                INCLUDEDIR <dir> VERSION <v> DESCRIPTION <text> URL <url>)
function(rover_write_pc)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "TEMPLATE;OUTPUT;PREFIX;LIBDIR;INCLUDEDIR;VERSION;DESCRIPTION;URL" "")
  foreach(required TEMPLATE OUTPUT PREFIX LIBDIR INCLUDEDIR VERSION)
    if(NOT DEFINED arg_${required})
      message(FATAL_ERROR "rover_write_pc: ${required} is missing")
    endif()
  endforeach()
  # pkg-config treats a trailing slash in prefix literally ("//include").
  string(REGEX REPLACE "(.)/+$" "\\1" ROVER_PC_PREFIX "${arg_PREFIX}")
  rover_pc_join(ROVER_PC_LIBDIR exec_prefix "${arg_LIBDIR}")
  rover_pc_join(ROVER_PC_INCLUDEDIR prefix "${arg_INCLUDEDIR}")
  set(ROVER_PC_VERSION "${arg_VERSION}")
  set(ROVER_PC_DESCRIPTION "${arg_DESCRIPTION}")
  set(ROVER_PC_URL "${arg_URL}")
  configure_file("${arg_TEMPLATE}" "${arg_OUTPUT}" @ONLY)
  # No homepage configured (ROVER_HOMEPAGE): no URL field rather than an empty one.
  if("${arg_URL}" STREQUAL "")
    file(READ "${arg_OUTPUT}" pc)
    string(REGEX REPLACE "\nURL: *\n" "\n" pc "${pc}")
    file(WRITE "${arg_OUTPUT}" "${pc}")
  endif()
endfunction()
