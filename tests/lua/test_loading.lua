-- How bindings/lua/rover_mdp.lua finds the library. Run by CTest without
-- ROVER_MDP_LIBRARY and with LD_LIBRARY_PATH pointing at the build tree,
-- so ffi.load("rover-mdp") must succeed.

local passed, failed = 0, 0
local function test(name, fn)
  local ok, err = xpcall(fn, debug.traceback)
  if ok then passed = passed + 1 else
    failed = failed + 1
    io.stderr:write("FAIL ", name, ": ", tostring(err), "\n")
  end
end

local luajit = arg[-1] or "luajit"

test("loads through the dynamic loader without ROVER_MDP_LIBRARY", function()
  assert(os.getenv("ROVER_MDP_LIBRARY") == nil or os.getenv("ROVER_MDP_LIBRARY") == "",
    "run this test without ROVER_MDP_LIBRARY")
  local rover = require("rover_mdp")
  assert(rover.library == "rover-mdp" or rover.library == "librover-mdp.so.1", rover.library)
  assert(rover.abi_version() == 1)
end)

test("a wrong ROVER_MDP_LIBRARY is an error naming it", function()
  local cmd = "ROVER_MDP_LIBRARY=/nonexistent/librover-mdp.so.1 " .. luajit
    .. " -e 'require(\"rover_mdp\")' 2>&1; echo rc=$?"
  local p = io.popen(cmd)
  local out = p:read("*a")
  p:close()
  assert(out:find("/nonexistent/librover-mdp.so.1", 1, true), out)
  assert(not out:find("rc=0", 1, true), out)
end)

print(string.format("%d passed, %d failed", passed, failed))
os.exit(failed == 0 and 0 or 1)
