-- Tests of the LuaJIT binding of the learners (bindings/lua/rover_mdp_learners.lua;
-- experimental tier, rover-mdp/learners.h, docs/learners.md).
-- Prints "N passed, M failed" and exits non-zero on any failure.
local rover = require("rover_mdp")
local learners = require("rover_mdp_learners")

local passed, failed = 0, 0
local function test(name, fn)
  local ok, err = xpcall(fn, debug.traceback)
  if ok then passed = passed + 1 else
    failed = failed + 1
    io.stderr:write("FAIL ", name, ": ", tostring(err), "\n")
  end
end

-- A call that must fail with the library's status `name` and a message.
local function raises(name, fn, ...)
  local ok, err = pcall(fn, ...)
  assert(not ok, "expected " .. name .. ", got success")
  assert(rover.is_error(err, name), "expected " .. name .. ", got " .. tostring(err))
  assert(type(err.message) == "string" and #err.message > 0, "no message")
  assert(tostring(err) == name .. ": " .. err.message, tostring(err))
  return err
end

local model = rover.Model()
local NAMES = { "mc", "mc-every", "q", "sarsa", "hierarchical" }

test("algorithm names", function()
  for v, name in ipairs(NAMES) do
    assert(learners.algorithm_name(v - 1) == name, "name of " .. (v - 1))
    assert(learners.algorithm_parse(name) == v - 1, "value of " .. name)
  end
  assert(learners.Algorithm.SARSA == learners.algorithm_parse("sarsa"))
  local e = raises("ROVER_E_INVALID_ARGUMENT", learners.algorithm_parse, "td")
  assert(e.message:find("td", 1, true), e.message)
  raises("ROVER_E_INVALID_ARGUMENT", learners.algorithm_name, #NAMES)
  assert(not pcall(learners.algorithm_name, 1.5))
  assert(not pcall(learners.algorithm_parse, 3))
end)

test("every algorithm over both action sets", function()
  for _, alg in ipairs(NAMES) do
    for _, actions in ipairs({ "macro", "primitive" }) do
      local l = learners.Learner(model, { algorithm = alg, actions = actions, seed = 5, lambda = 0.5 })
      local k = learners.action_count(l)
      assert(k == (actions == "macro" and 2 or 4), alg .. " " .. actions .. ": " .. k .. " actions")
      assert(l:n_states() == (actions == "macro" and 60 or 360), alg .. " " .. actions .. ": states")
      local o = learners.options(l)
      assert(o.algorithm == alg and o.actions == actions and o.lambda == 0.5 and o.seed == 5ULL,
        alg .. " " .. actions .. ": options")
      l:run(2000)
      local q, visits = learners.q(l), learners.visits(l)
      assert(#q == l:n_states() and #q[1] == k and #visits == #q and #visits[1] == k)
      local seen = 0
      for s = 1, #q do
        for a = 1, k do
          seen = seen + visits[s][a]
          -- Q changes only where the learner has been (initial_q 0).
          if visits[s][a] == 0 then assert(q[s][a] == 0, alg .. " " .. actions .. ": unvisited Q changed") end
        end
      end
      assert(seen > 0, alg .. " " .. actions .. ": no visits")
      if actions == "macro" then
        local pairs_ = l:q()   -- the stable binding's pairs: the same table
        for s = 1, #q do assert(pairs_[s][1] == q[s][1] and pairs_[s][2] == q[s][2]) end
      end
    end
  end
  raises("ROVER_E_INVALID_ARGUMENT", learners.Learner, model, { algorithm = "sarsa", lambda = 2 })
end)

-- The greedy action of a primitive learner state (docs/learners.md): the
-- largest value, ties to the earlier of picture, spectrometer, leave, wait.
local function greedy(row)
  local best
  for _, a in ipairs({ 1, 2, 0, 3 }) do
    if best == nil or row[a + 1] > row[best + 1] then best = a end
  end
  return best
end

test("primitive policy: act is the greedy action of Q", function()
  local l = learners.Learner(model, { algorithm = "q", actions = "primitive", seed = 3 })
  l:run(20000)
  local q = learners.q(l)
  local p = l:policy()
  assert(p:kind() == tostring(learners.POLICY_TABULAR_PRIMITIVE), "kind " .. p:kind())
  raises("ROVER_E_INVALID_ARGUMENT", p.choose, p, rover.Simulator(model, 1))
  local abstraction = l:abstraction()
  local sim = rover.Simulator(model, 11)
  local checked = 0
  for episode = 0, 4 do
    sim:reset(11, episode)
    while not sim:done() do
      local obs = sim:observe()
      local x = (abstraction:index_sim(sim) * 3 + obs.pictures) * 2 + obs.spectrometer
      local a = learners.act(p, sim)
      assert(a == greedy(q[x + 1]), "state " .. x .. ": act " .. a .. ", greedy " .. greedy(q[x + 1]))
      checked = checked + 1
      sim:step(a)
    end
  end
  assert(checked > 10)
  -- All values equal (a learner that has not learned): ties go to picture.
  local fresh = learners.Learner(model, { algorithm = "q", actions = "primitive" }):policy()
  sim:reset(11, 0)
  assert(learners.act(fresh, sim) == greedy({ 0, 0, 0, 0 }) and greedy({ 0, 0, 0, 0 }) == rover.Action.PICTURE)
  local r = rover.evaluate(model, p, 2000, 1)
  assert(r.episodes == 2000 and r.mean == r.mean)
end)

test("warm start", function()
  local macro = learners.Learner(model, { algorithm = "q", seed = 1 })
  macro:run(20000)
  local prim = learners.Learner(model, { algorithm = "sarsa", actions = "primitive", seed = 2 })
  learners.warm_start(prim, macro)
  assert(prim:episodes() == 0)
  local m, w = learners.q(macro), learners.q(prim)
  for i = 0, #m - 1 do
    local L, I = m[i + 1][1], m[i + 1][2]
    local low = math.min(L, I) - 1
    for pictures = 0, 2 do
      for g = 0, 1 do
        local row = w[(i * 3 + pictures) * 2 + g + 1]
        assert(row[1] == L and row[4] == low, "leave and wait of state " .. i)
        assert(row[2] == (pictures < 2 and I or low), "picture of state " .. i)
        assert(row[3] == (g == 0 and I or low), "spectrometer of state " .. i)
      end
    end
  end
  for _, row in ipairs(learners.visits(prim)) do for a = 1, 4 do assert(row[a] == 0) end end
  -- Refusals, each with the library's message, the learner unchanged.
  raises("ROVER_E_INVALID_ARGUMENT", learners.warm_start, macro, macro)
  raises("ROVER_E_INVALID_ARGUMENT", learners.warm_start, prim, prim)
  prim:run(100)
  raises("ROVER_E_INVALID_ARGUMENT", learners.warm_start, prim, macro)
  local other = learners.Learner(model, { actions = "primitive", abstraction = rover.Abstraction(model, 4) })
  raises("ROVER_E_MISMATCH", learners.warm_start, other, macro)
  assert(learners.q(other)[1][1] == 0, "a refused warm start changed the learner")
end)

test("progress, cancellation, save and load of a primitive learner", function()
  local l = learners.Learner(model, { algorithm = "sarsa", actions = "primitive", seed = 9, lambda = 0.7 })
  local calls = 0
  local ok, err = pcall(l.run, l, 10000, { every = 1000, progress = function() calls = calls + 1; return calls >= 2 end })
  assert(not ok and rover.is_error(err, "ROVER_E_CANCELLED") and calls == 2, tostring(err))
  local done = l:episodes()
  assert(done >= 2000 and done < 10000, "episodes after the cancel: " .. done)
  local path = os.tmpname()
  l:save(path)
  local back = rover.Learner.load(path, model)
  os.remove(path)
  local o = learners.options(back)
  assert(o.algorithm == "sarsa" and o.actions == "primitive" and o.lambda == 0.7 and back:episodes() == done)
  local a, b = learners.q(l), learners.q(back)
  for s = 1, #a do for k = 1, 4 do assert(a[s][k] == b[s][k]) end end
  l:run(500)
  back:run(500)
  a, b = learners.q(l), learners.q(back)
  for s = 1, #a do for k = 1, 4 do assert(a[s][k] == b[s][k], "a loaded learner continues differently") end end
end)

print(passed .. " passed, " .. failed .. " failed")
os.exit(failed == 0 and 0 or 1)
