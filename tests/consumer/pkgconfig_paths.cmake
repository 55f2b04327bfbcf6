# cmake -DSOURCE_DIR=... -DWORK_DIR=... -DPKG_CONFIG=... -P pkgconfig_paths.cmake
# Generates rover-mdp.pc with cmake/RoverPkgConfig.cmake for relative and
# absolute GNUInstallDirs values and checks what pkg-config makes of each.
cmake_minimum_required(VERSION 3.25)
include(${SOURCE_DIR}/cmake/RoverPkgConfig.cmake)
file(REMOVE_RECURSE ${WORK_DIR})

set(failures 0)
function(expect_pc case prefix libdir includedir want_libdir want_includedir want_cflags want_libs)
  set(dir ${WORK_DIR}/${case})
  rover_write_pc(TEMPLATE ${SOURCE_DIR}/rover-mdp.pc.in OUTPUT ${dir}/rover-mdp.pc
    PREFIX "${prefix}" LIBDIR "${libdir}" INCLUDEDIR "${includedir}"
    VERSION 0.0.0 DESCRIPTION "path test" URL "https://example.invalid")
  foreach(query "--variable=libdir" "--variable=includedir" "--cflags" "--libs")
    execute_process(
      COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_LIBDIR=${dir} PKG_CONFIG_PATH=
              PKG_CONFIG_ALLOW_SYSTEM_CFLAGS=1 PKG_CONFIG_ALLOW_SYSTEM_LIBS=1 --unset=PKG_CONFIG_SYSROOT_DIR
              ${PKG_CONFIG} ${query} rover-mdp
      OUTPUT_VARIABLE got OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
    if(query STREQUAL "--variable=libdir")
      set(want "${want_libdir}")
    elseif(query STREQUAL "--variable=includedir")
      set(want "${want_includedir}")
    elseif(query STREQUAL "--cflags")
      set(want "${want_cflags}")
    else()
      set(want "${want_libs}")
    endif()
    if(NOT rc EQUAL 0 OR NOT got STREQUAL want)
      message("FAIL ${case}: pkg-config ${query} gave '${got}' (exit ${rc}), expected '${want}'")
      math(EXPR n "${failures} + 1")
      set(failures ${n} PARENT_SCOPE)
    else()
      message("ok ${case}: ${query} = ${got}")
    endif()
  endforeach()
endfunction()

expect_pc(relative /opt/rover lib/x86_64-linux-gnu include
  /opt/rover/lib/x86_64-linux-gnu /opt/rover/include
  "-I/opt/rover/include" "-L/opt/rover/lib/x86_64-linux-gnu -lrover-mdp")
expect_pc(absolute /opt/rover /srv/lib64 /srv/include/rover
  /srv/lib64 /srv/include/rover
  "-I/srv/include/rover" "-L/srv/lib64 -lrover-mdp")
expect_pc(mixed /opt/rover/ /srv/lib include
  /srv/lib /opt/rover/include
  "-I/opt/rover/include" "-L/srv/lib -lrover-mdp")

# The pkg-config variables keep the indirection for relative directories,
# so `pkg-config --define-variable=prefix=...` can still move them.
file(READ ${WORK_DIR}/relative/rover-mdp.pc text)
if(NOT text MATCHES "\nlibdir=\\\${exec_prefix}/lib/x86_64-linux-gnu\n" OR NOT text MATCHES "\nincludedir=\\\${prefix}/include\n")
  message("FAIL relative: libdir/includedir are not written relative to the prefix:\n${text}")
  math(EXPR failures "${failures} + 1")
endif()

# No home page configured: no URL field at all (an empty one is not valid
# metadata), for rover-mdp.pc and rover-mdp-static.pc alike.
foreach(pc rover-mdp rover-mdp-static)
  rover_write_pc(TEMPLATE ${SOURCE_DIR}/${pc}.pc.in OUTPUT ${WORK_DIR}/no-url/${pc}.pc
    PREFIX /opt/rover LIBDIR lib INCLUDEDIR include VERSION 0.0.0 DESCRIPTION "path test" URL "")
  file(READ ${WORK_DIR}/no-url/${pc}.pc text)
  if(text MATCHES "\nURL:")
    message("FAIL no-url: ${pc}.pc has a URL field:\n${text}")
    math(EXPR failures "${failures} + 1")
  else()
    message("ok no-url: ${pc}.pc has no URL field")
  endif()
endforeach()

# rover-mdp-static.pc names the archive itself, under the same libdir.
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_LIBDIR=${WORK_DIR}/no-url PKG_CONFIG_PATH=
          PKG_CONFIG_ALLOW_SYSTEM_CFLAGS=1 PKG_CONFIG_ALLOW_SYSTEM_LIBS=1 --unset=PKG_CONFIG_SYSROOT_DIR
          ${PKG_CONFIG} --cflags --libs rover-mdp-static
  OUTPUT_VARIABLE got OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
set(want "-I/opt/rover/include -DROVER_STATIC -L/opt/rover/lib -l:librover-mdp.a -lstdc++ -lm -pthread")
if(NOT rc EQUAL 0 OR NOT got STREQUAL want)
  message("FAIL static: pkg-config --cflags --libs rover-mdp-static gave '${got}' (exit ${rc}), expected '${want}'")
  math(EXPR failures "${failures} + 1")
else()
  message("ok static: ${got}")
endif()

if(failures)
  message(FATAL_ERROR "${failures} pkg-config path checks failed")
endif()
