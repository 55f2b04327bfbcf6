-- Tests of the LuaJIT binding of the model variants (bindings/lua/rover_mdp_variants.lua;
-- experimental tier, rover-mdp/variants.h, docs/model.md "Variants").
-- Prints "N passed, M failed" and exits non-zero on any failure.
local rover = require("rover_mdp")
local variants = require("rover_mdp_variants")

local passed, failed = 0, 0
local function test(name, fn)
  local ok, err = xpcall(fn, debug.traceback)
  if ok then passed = passed + 1 else
    failed = failed + 1
    io.stderr:write("FAIL ", name, ": ", tostring(err), "\n")
  end
end

local function raises(name, fn, ...)
  local ok, err = pcall(fn, ...)
  assert(not ok, "expected " .. name .. ", got success")
  assert(rover.is_error(err, name), "expected " .. name .. ", got " .. tostring(err))
  assert(type(err.message) == "string" and #err.message > 0, "no message")
  assert(tostring(err) == name .. ": " .. err.message, tostring(err))
  return err
end

local LEAVE, SPECTROMETER = rover.Action.LEAVE, rover.Action.SPECTROMETER

test("the base model refuses the variants' calls", function()
  local sim = rover.Simulator(rover.Model(), 1)
  raises("ROVER_E_INVALID_ARGUMENT", variants.depart, sim)
  raises("ROVER_E_INVALID_ARGUMENT", variants.belief, sim)
  raises("ROVER_E_INVALID_ARGUMENT", variants.spectrometer_runs, sim)
  assert(variants.choosing(sim) == false)
  raises("ROVER_E_STATE", variants.candidates, sim)
  raises("ROVER_E_STATE", variants.leave_to, sim, 0)
  local e = raises("ROVER_E_INVALID_ARGUMENT", rover.Model, { candidate_sites = variants.MAX_CANDIDATES + 1 })
  assert(e.message:find("candidate_sites", 1, true), e.message)
end)

test("candidate sites: depart, candidates, leave_to", function()
  local model = rover.Model{ candidate_sites = 3 }
  local lo, hi = model.traverse_time_min, model.traverse_time_max
  local sim = rover.Simulator(model, 4)
  local departures = 0
  for episode = 0, 9 do
    sim:reset(4, episode)
    while not sim:done() do
      local departed, reward, done = variants.depart(sim)
      if departed then
        departures = departures + 1
        assert(reward == 0 and not done and variants.choosing(sim))
        raises("ROVER_E_STATE", variants.depart, sim)
        local cands = variants.candidates(sim)
        assert(#cands == 3)
        for _, c in ipairs(cands) do
          assert(c.importance >= 0 and c.importance <= 9 and c.importance == math.floor(c.importance))
          assert(c.difficulty == 0 or c.difficulty == 1 or c.difficulty == 2)
          assert(c.traverse_time >= lo and c.traverse_time <= hi, "traverse time " .. c.traverse_time)
        end
        raises("ROVER_E_INVALID_ARGUMENT", variants.leave_to, sim, 3)
        assert(not pcall(variants.leave_to, sim, -1) and not pcall(variants.leave_to, sim, 0.5))
        local pick = episode % 3
        local t0 = sim:observe().time
        local _, done2 = variants.leave_to(sim, pick)
        assert(not variants.choosing(sim))
        if not done2 then
          local obs = sim:observe()
          assert(obs.importance == cands[pick + 1].importance and obs.difficulty == cands[pick + 1].difficulty,
            "arrived elsewhere than at the chosen candidate")
          assert(math.abs((t0 - obs.time) - cands[pick + 1].traverse_time) < 1e-9, "drive time")
        end
      end
    end
  end
  assert(departures > 10, "departures " .. departures)
end)

test("a leave drives to the default candidate: the most important, the lowest index among equals", function()
  local model = rover.Model{ candidate_sites = 4 }
  local a, b = rover.Simulator(model, 8), rover.Simulator(model, 8)
  for episode = 0, 4 do
    a:reset(8, episode)
    b:reset(8, episode)
    while not a:done() do
      local departed = variants.depart(a)
      if departed then
        local best = 1
        for c, cand in ipairs(variants.candidates(a)) do
          if cand.importance > variants.candidates(a)[best].importance then best = c end
        end
        variants.leave_to(a, best - 1)
      end
      b:step(LEAVE)
      local oa, ob = a:observe(), b:observe()
      for _, name in ipairs(rover.OBS_NAMES) do assert(oa[name] == ob[name], name .. " differs") end
      assert(a:done() == b:done())
    end
  end
end)

-- docs/model.md, "Hidden difficulty": the belief to the letter.
local function belief(model, x, nf, ns)
  local q = model.difficulty_indication_accuracy
  local o = (1 - q) / 2
  local s = { model.spectrometer_success_easy, model.spectrometer_success_medium, model.spectrometer_success_hard }
  local w = {}
  local function normalise()
    local t = (w[1] + w[2]) + w[3]
    for d = 1, 3 do w[d] = w[d] / t end
  end
  for d = 1, 3 do w[d] = (d - 1 == x) and q or o end
  normalise()
  for _ = 1, nf do
    for d = 1, 3 do w[d] = w[d] * (1 - s[d]) end
    normalise()
  end
  for _ = 1, ns do
    for d = 1, 3 do w[d] = w[d] * s[d] end
    normalise()
  end
  return w
end

test("hidden difficulty: belief and spectrometer runs", function()
  local model = rover.Model{ hidden_difficulty = 1, candidate_sites = 2 }
  local sim = rover.Simulator(model, 2)
  local e, m, h = variants.belief(sim)
  local start = model.start_difficulty
  assert(({ e, m, h })[start + 1] == 1 and e + m + h == 1, "the start site's belief is certain")
  local checked = 0
  for episode = 0, 19 do
    sim:reset(2, episode)
    local arrived = false  -- the start site's belief is certain, not the indication's
    while not sim:done() do
      local departed = variants.depart(sim)
      if departed then
        for _, c in ipairs(variants.candidates(sim)) do assert(c.difficulty == -1, "a hidden difficulty shown") end
        variants.leave_to(sim, 0)
        arrived = true
      end
      -- At each site: up to three spectrometer runs, the belief checked after each.
      for _ = 1, 3 do
        if sim:done() or not arrived then break end
        local nf, ns = variants.spectrometer_runs(sim)
        local want = belief(model, sim:observe().difficulty, nf, ns)
        local got = { variants.belief(sim) }
        for d = 1, 3 do assert(got[d] == want[d], "belief " .. d .. ": " .. got[d] .. " vs " .. want[d]) end
        checked = checked + 1
        sim:step(SPECTROMETER)
      end
    end
  end
  assert(checked > 50, "checked " .. checked)
  local nf, ns = variants.spectrometer_runs(sim)
  assert(nf >= 0 and ns >= 0)
end)

test("policy_candidate: the default candidate, or the solver policy's choice", function()
  local solver_mod = require("rover_mdp_solver")
  local model = rover.Model{ candidate_sites = 3 }
  local threshold = rover.ThresholdPolicy(3)
  local solver = solver_mod.Solver(model, { actions = "macro", time_step = 0.1, battery_step = 0.4 })
  solver:run()
  local solved = solver:policy()
  local sim = rover.Simulator(model, 9)
  raises("ROVER_E_STATE", variants.policy_candidate, threshold, sim)
  local choices, differ = 0, 0
  for episode = 0, 19 do
    sim:reset(9, episode)
    while not sim:done() do
      local departed = variants.depart(sim)
      if departed then
        local cands = variants.candidates(sim)
        local default = 0
        for c = 2, #cands do
          if cands[c].importance > cands[default + 1].importance then default = c - 1 end
        end
        assert(variants.policy_candidate(threshold, sim) == default, "a threshold policy drives to the default candidate")
        local chosen = variants.policy_candidate(solved, sim)
        assert(chosen >= 0 and chosen < #cands, "candidate " .. chosen)
        assert(variants.choosing(sim), "policy_candidate changed the simulator")
        choices = choices + 1
        if chosen ~= default then differ = differ + 1 end
        variants.leave_to(sim, chosen)
        -- a spectrometer run before the next leave, while the day lasts
        if not sim:done() then sim:step(SPECTROMETER) end
      end
    end
  end
  assert(choices > 20, "departures: " .. choices)
  -- the solver weighs traversal time and difficulty too, so it does not always take the most important
  assert(differ > 0, "the solver policy always drove to the default candidate")
  -- a solver policy of another variant
  local other = solver_mod.Solver(rover.Model{ candidate_sites = 2 }, { actions = "macro", time_step = 0.1, battery_step = 0.4 })
  other:run()
  sim:reset(9, 0)
  assert(variants.depart(sim), "the first leave of a day is affordable")
  raises("ROVER_E_MISMATCH", variants.policy_candidate, other:policy(), sim)
end)

print(passed .. " passed, " .. failed .. " failed")
os.exit(failed == 0 and 0 or 1)
