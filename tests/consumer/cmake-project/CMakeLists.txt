# An outside project that uses an installed rover-mdp the documented way:
#   find_package(rover-mdp CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE rover-mdp::rover-mdp)
# tests/consumer/check-installed.sh configures it with CMAKE_PREFIX_PATH
# pointing at the installation under test and ROVER_EXPECT_DIR naming where
# the package files must come from (so a system copy cannot stand in).
cmake_minimum_required(VERSION 3.16)
project(rover_consumer LANGUAGES C)

if(NOT ROVER_EXAMPLE OR NOT ROVER_EXPECT_DIR)
  message(FATAL_ERROR "configure with -DROVER_EXAMPLE=<file.c> -DROVER_EXPECT_DIR=<dir>")
endif()

# The version file accepts the same release major only.
find_package(rover-mdp 999 CONFIG QUIET)
if(rover-mdp_FOUND)
  message(FATAL_ERROR "find_package(rover-mdp 999) accepted version ${rover-mdp_VERSION}")
endif()
unset(rover-mdp_DIR CACHE)

find_package(rover-mdp 1 CONFIG REQUIRED)
get_filename_component(_found "${rover-mdp_DIR}" REALPATH)
get_filename_component(_expect "${ROVER_EXPECT_DIR}" REALPATH)
if(NOT _found STREQUAL _expect)
  message(FATAL_ERROR "rover-mdp was found in ${_found}, expected ${_expect}")
endif()
if(NOT TARGET rover-mdp::rover-mdp)
  message(FATAL_ERROR "the package defines no rover-mdp::rover-mdp target")
endif()
message(STATUS "rover-mdp ${rover-mdp_VERSION} (ABI ${rover-mdp_ABI_VERSION}) from ${rover-mdp_DIR}")

add_executable(quickstart ${ROVER_EXAMPLE})
target_link_libraries(quickstart PRIVATE rover-mdp::rover-mdp)
target_compile_options(quickstart PRIVATE -Wall -Wextra -pedantic -Werror)
set_target_properties(quickstart PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

# The static library from this C-only project: the exported target brings in
# the C++ runtime (rover-mdp-config.cmake), no enable_language(CXX) here.
if(rover-mdp_static_FOUND)
  get_property(_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if("CXX" IN_LIST _languages)
    message(FATAL_ERROR "this consumer must stay C-only (enabled: ${_languages})")
  endif()
  if(NOT TARGET rover-mdp::static)
    message(FATAL_ERROR "the static component is found but defines no rover-mdp::static target")
  endif()
  # Both names of the static library: rover-mdp::static and the longer
  # rover-mdp::rover-mdp-static.
  add_executable(quickstart_static ${ROVER_EXAMPLE})
  target_link_libraries(quickstart_static PRIVATE rover-mdp::static)
  add_executable(quickstart_static_long ${ROVER_EXAMPLE})
  target_link_libraries(quickstart_static_long PRIVATE rover-mdp::rover-mdp-static)
  foreach(t quickstart_static quickstart_static_long)
    target_compile_options(${t} PRIVATE -Wall -Wextra -pedantic -Werror)
    set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  endforeach()
endif()
