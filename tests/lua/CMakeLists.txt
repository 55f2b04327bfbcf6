# LuaJIT FFI binding tests and the Lua example.

find_program(ROVER_LUAJIT luajit)
if(NOT ROVER_LUAJIT)
  message(STATUS "rover-mdp: luajit not found; Lua binding tests disabled")
  return()
endif()

set(_lua_path "LUA_PATH=${PROJECT_SOURCE_DIR}/bindings/lua/?.lua\;\;")
set(_lua_env "ROVER_MDP_LIBRARY=$<TARGET_FILE:rover-mdp>" "${_lua_path}")

add_test(NAME lua-binding
  COMMAND "${ROVER_LUAJIT}" "${CMAKE_CURRENT_SOURCE_DIR}/test_rover_mdp.lua")
add_test(NAME lua-example-quickstart
  COMMAND "${ROVER_LUAJIT}" "${PROJECT_SOURCE_DIR}/examples/lua/quickstart.lua" --quick)
set_tests_properties(lua-binding lua-example-quickstart PROPERTIES
  ENVIRONMENT "${_lua_env}"
  TIMEOUT 600
  LABELS "lua")
# The scripts exit non-zero on failure; the expression also fails a run that
# reports failures or passes nothing.
set(_lua_fail "[1-9][0-9]* failed;FAIL ;^0 passed")
set_tests_properties(lua-binding PROPERTIES FAIL_REGULAR_EXPRESSION "${_lua_fail}")

# Library lookup without ROVER_MDP_LIBRARY: through the dynamic loader.
add_test(NAME lua-loading
  COMMAND "${ROVER_LUAJIT}" "${CMAKE_CURRENT_SOURCE_DIR}/test_loading.lua")
set_tests_properties(lua-loading PROPERTIES
  ENVIRONMENT "${_lua_path};LD_LIBRARY_PATH=$<TARGET_FILE_DIR:rover-mdp>"
  ENVIRONMENT_MODIFICATION "ROVER_MDP_LIBRARY=unset:"
  FAIL_REGULAR_EXPRESSION "${_lua_fail}"
  TIMEOUT 120
  LABELS "lua")

# Under plain Lua 5.1 (no FFI) the module says that it needs LuaJIT.
find_program(ROVER_LUA51 NAMES lua5.1)
if(ROVER_LUA51)
  add_test(NAME lua-plain-lua-message
    COMMAND "${ROVER_LUA51}" -e "require('rover_mdp')")
  set_tests_properties(lua-plain-lua-message PROPERTIES
    ENVIRONMENT "${_lua_env}"
    PASS_REGULAR_EXPRESSION "rover_mdp: this module needs LuaJIT"
    LABELS "lua")
else()
  message(STATUS "rover-mdp: lua5.1 not found; the plain-Lua message is not tested")
endif()

# The solver's binding (experimental tier).
add_test(NAME lua-solver
  COMMAND "${ROVER_LUAJIT}" "${CMAKE_CURRENT_SOURCE_DIR}/test_solver.lua")
set_tests_properties(lua-solver PROPERTIES
  ENVIRONMENT "${_lua_env}"
  TIMEOUT 300
  LABELS "lua"
  FAIL_REGULAR_EXPRESSION "${_lua_fail}")

# The bindings of the learners and of the model variants (experimental tier).
foreach(_lua_family learners variants benchmark)
  add_test(NAME lua-${_lua_family}
    COMMAND "${ROVER_LUAJIT}" "${CMAKE_CURRENT_SOURCE_DIR}/test_${_lua_family}.lua")
  set_tests_properties(lua-${_lua_family} PROPERTIES
    ENVIRONMENT "${_lua_env}"
    TIMEOUT 300
    LABELS "lua"
    FAIL_REGULAR_EXPRESSION "${_lua_fail}")
endforeach()
