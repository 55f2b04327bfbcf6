-- Tests of the LuaJIT solver binding (bindings/lua/rover_mdp_solver.lua).
-- Prints "N passed, M failed" and exits non-zero on any failure.
local rover = require("rover_mdp")
local solver = require("rover_mdp_solver")

local passed, failed = 0, 0
local function test(name, fn)
  local ok, err = xpcall(fn, debug.traceback)
  if ok then passed = passed + 1 else
    failed = failed + 1
    io.stderr:write("FAIL ", name, ": ", tostring(err), "\n")
  end
end

local model = rover.Model()
local coarse = { time_step = 0.1, battery_step = 0.4 }

for _, actions in ipairs({ "macro", "primitive" }) do
  test("bracket " .. actions, function()
    local s = solver.Solver(model, { actions = actions, time_step = coarse.time_step, battery_step = coarse.battery_step })
    s:run()
    local up = s:upper()
    local lo = s:lower(2000, 1)
    assert(lo.mean - 3 * lo.se <= up, "lower above upper")
    local nt, nb, ns, nl = s:grid()
    assert(nt == 120 and nb == 25 and ns == 5 and nl == (actions == "macro" and 30 or 180))
    local v = s:value()
    assert(#v == nt and #v[1] == nb and #v[1][1] == ns)
    for j = 1, nb do for st = 1, ns do assert(v[1][j][st] == 0, "nothing completes in the last 0.1 h") end end
    local p = s:policy()
    assert(p:kind() == "3", "kind " .. tostring(p:kind()) .. ", expected ROVER_POLICY_SOLVER (3)")
    local r = rover.evaluate(model, s:lookahead_policy(), 2000, 1)
    assert(r.mean == lo.mean, "the lookahead policy handle is the simulated policy")
    local sec, bytes, h, a = s:lookahead_stats()
    assert(sec >= 0 and bytes > 0 and h > 0 and a > 0, "lookahead stats")
    local ok, err = pcall(function() s:lookahead_policy():save(os.tmpname(), model) end)
    assert(not ok and rover.is_error(err, "ROVER_E_INVALID_ARGUMENT"), "a lookahead policy is not savable: " .. tostring(err))
    local sim = rover.Simulator(model, 1)
    local a = solver.act(p, sim)
    assert(a >= 0 and a <= 3)
  end)
end

test("refusals and cancel", function()
  local ok, err = pcall(solver.Solver, model, { time_step = 0 })
  assert(not ok and rover.is_error(err, "ROVER_E_INVALID_ARGUMENT"), tostring(err))
  ok, err = pcall(solver.Solver, model, { time_step = 1e-3, battery_step = 1e-3 })
  assert(not ok and rover.is_error(err, "ROVER_E_LIMIT"), tostring(err))
  local s = solver.Solver(model, { actions = "macro", time_step = 0.1, battery_step = 0.4 })
  local calls = 0
  ok, err = pcall(s.run, s, function() calls = calls + 1; return calls >= 2 end)
  assert(not ok and rover.is_error(err, "ROVER_E_CANCELLED") and calls == 2, tostring(err))
end)

test("presets", function()
  -- A step given overrides the fine preset's: the same bound as without it.
  local a = solver.Solver(model, { actions = "macro", precision = "fine", time_step = 0.1, battery_step = 0.4 })
  local b = solver.Solver(model, { actions = "macro", time_step = 0.1, battery_step = 0.4 })
  a:run()
  b:run()
  assert(a:upper() == b:upper())
  -- The fine preset alone is refused under a 1 MB limit, with its estimate.
  local ok, err = pcall(solver.Solver, model, { actions = "macro", precision = "fine", memory_limit = 1000000 })
  assert(not ok and rover.is_error(err, "ROVER_E_LIMIT") and tostring(err.message):find("753 MB"), tostring(err))
  ok, err = pcall(solver.Solver, model, { precision = "finest" })
  assert(not ok and tostring(err):find("precision"), tostring(err))
end)

print(passed .. " passed, " .. failed .. " failed")
os.exit(failed == 0 and 0 or 1)
