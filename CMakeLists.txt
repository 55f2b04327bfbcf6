cmake_minimum_required(VERSION 3.25)

# The project's home page, for the packages' Homepage field, the copyright
# file and rover-mdp.pc. Empty (the default): those fields are left out
# rather than filled with a placeholder.
set(ROVER_HOMEPAGE "" CACHE STRING "Home page URL of rover-mdp (empty: none is recorded)")

project(rover-mdp
  VERSION 1.2.0
  DESCRIPTION "Planetary rover control as a Markov decision process: simulator, policies and Monte Carlo learning behind a stable C ABI"
  HOMEPAGE_URL "${ROVER_HOMEPAGE}"
  LANGUAGES C CXX)

# The ABI major is the SONAME suffix. Bump it, and regenerate the ABI
# baseline (docs/abi.md), only for an incompatible change.
set(ROVER_ABI_VERSION 1)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

include(GNUInstallDirs)
# Where the HTML reference and the pages of docs/ are installed (component
# doc, package rover-mdp-doc); the command's --help and manual pages name it.
set(ROVER_INSTALL_DOCDIR "${CMAKE_INSTALL_DATAROOTDIR}/doc/rover-mdp-doc"
    CACHE STRING "Where the HTML reference and the pages of docs/ go (component doc)")
if(IS_ABSOLUTE "${ROVER_INSTALL_DOCDIR}")
  set(ROVER_INSTALL_FULL_DOCDIR "${ROVER_INSTALL_DOCDIR}")
else()
  set(ROVER_INSTALL_FULL_DOCDIR "${CMAKE_INSTALL_PREFIX}/${ROVER_INSTALL_DOCDIR}")
endif()
include(CTest)

# On by default, so that a plain install has the static library that
# `pkg-config --static` and rover-mdp::static link (docs/packaging.md).
option(ROVER_BUILD_STATIC "Also build and install the static library librover-mdp.a" ON)
option(ROVER_BUILD_CLI "Build the rover-mdp command" ON)
# The command's sources all include CLI11 and nlohmann-json, whose templates
# each file would otherwise compile again: two unity batches build the
# command in about a third of the time (README.md, "Build").
option(ROVER_CLI_UNITY_BUILD "Build the rover-mdp command as unity batches" ON)
option(ROVER_BUILD_DOCS "Add the 'docs' target (Doxygen reference of the public headers)" ON)
option(ROVER_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
option(ROVER_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
set(ROVER_SANITIZE "" CACHE STRING "Sanitizers for the whole build: '', 'address,undefined' or 'thread'")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

if(ROVER_SANITIZE)
  add_compile_options(-fsanitize=${ROVER_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ROVER_SANITIZE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.71 REQUIRED)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)
find_package(Threads REQUIRED)

# The public headers, installed and tested (tests/headers, tests/symbols) as
# one list; version.h is generated into the build tree by src/CMakeLists.txt.
file(GLOB ROVER_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/rover-mdp/*.h)
list(SORT ROVER_PUBLIC_HEADERS)
set(ROVER_GENERATED_HEADERS ${PROJECT_BINARY_DIR}/include/rover-mdp/version.h)

add_subdirectory(src)

# Install rules, pkg-config file and CMake package (components runtime,
# development, cli, python, lua), then the Debian packages built from them.
include(RoverInstall)
include(RoverPackaging)

if(ROVER_BUILD_DOCS)
  add_subdirectory(docs)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
