-- Tests of the LuaJIT binding (bindings/lua/rover_mdp.lua).
--   ROVER_MDP_LIBRARY=build-py/src/librover-mdp.so.1 LUA_PATH='bindings/lua/?.lua;;' luajit tests/lua/test_rover_mdp.lua
-- Prints "N passed, M failed" and exits non-zero on any failure.

local rover = require("rover_mdp")
local ffi = require("ffi")

local passed, failed = 0, 0
local function test(name, fn)
  local ok, err = xpcall(fn, debug.traceback)
  if ok then
    passed = passed + 1
  else
    failed = failed + 1
    io.stderr:write("FAIL ", name, ": ", tostring(err), "\n")
  end
end

local function raises(name, fn, ...)
  local ok, err = pcall(fn, ...)
  assert(not ok, "expected " .. name .. ", got success")
  assert(rover.is_error(err, name), "expected " .. name .. ", got " .. tostring(err))
  assert(tostring(err):sub(1, #name + 2) == name .. ": ", tostring(err))
  assert(#err.message > 0)
  return err
end

local function tmpname()
  local p = os.tmpname()
  os.remove(p)
  return p .. ".json"
end

test("library and versions", function()
  assert(rover.abi_version() == 1)
  local major, minor, patch = rover.version():match("^(%d+)%.(%d+)%.(%d+)$")
  assert(rover.version_number() == tonumber(major) * 10000 + tonumber(minor) * 100 + tonumber(patch))
  local env = os.getenv("ROVER_MDP_LIBRARY")
  if env then assert(rover.library == env) end
end)

test("model parameters", function()
  local m = rover.Model()
  local ps = rover.params()
  assert(#ps == tonumber(rover.C.rover_model_param_count()) and #ps > 0)
  for _, p in ipairs(ps) do
    local v = m:get(p.name)
    assert(v >= p.min and v <= p.max, p.name)
    assert(m[p.name] == v)
  end
  local day = m.day_length
  m.day_length = day + 1
  assert(m:get("day_length") == day + 1)
  m:set("day_length", day)
  assert(m.day_length == day)
  local e = raises("ROVER_E_INVALID_ARGUMENT", function() m:set("day_length", -1) end)
  assert(e.message:find("day_length"), e.message)
  assert(m.day_length == day)
  raises("ROVER_E_INVALID_ARGUMENT", function() m:set("no_such_parameter", 1) end)
  assert(not pcall(function() m.no_such_parameter = 1 end))
  local m2 = rover.Model { battery_capacity = m.battery_capacity / 2, battery_initial = m.battery_capacity / 2 }
  assert(m2.battery_capacity == m.battery_capacity / 2)
end)

test("model json and files", function()
  local m = rover.Model()
  m.day_length = 10 / 3
  local text = m:to_json()
  assert(text:find('"format"'))
  local again = rover.Model.from_json(text)
  assert(again.day_length == 10 / 3)
  assert(again:fingerprint() == m:fingerprint())
  assert(#m:fingerprint_hex() == 16)
  assert(rover.Model():fingerprint() ~= m:fingerprint())
  local path = tmpname()
  m:save(path)
  local loaded = rover.Model.from_file(path)
  assert(loaded:fingerprint() == m:fingerprint())
  os.remove(path)
  raises("ROVER_E_PARSE", rover.Model.from_json, "{ nope")
  raises("ROVER_E_IO", rover.Model.from_file, "/nonexistent/dir/params.json")
  local c = m:copy()
  c.day_length = 5
  assert(m.day_length == 10 / 3)
end)

test("simulator seeding and steps", function()
  local m = rover.Model()
  local function trace(sim, n)
    local t = {}
    local x = 7
    while not sim:done() and #t < n do
      x = (x * 1103515245 + 12345) % 2147483648
      local a = x % 4
      local r, d = sim:step(a)
      local o = sim:observe()
      t[#t + 1] = table.concat({ a, r, tostring(d), o.time, o.battery, o.storage, o.importance }, ",")
    end
    return table.concat(t, ";")
  end
  local a, b = rover.Simulator(m, 5), rover.Simulator(m, 9)
  b:reset(5, 0)
  assert(trace(a, 10000) == trace(b, 10000))
  a:reset(5, 3); b:reset(5, 2); b:reset_next()
  assert(trace(a, 10000) == trace(b, 10000))
  a:reset(6, 0); b:reset(7, 0)
  assert(trace(a, 10000) ~= trace(b, 10000))
  local s = rover.Simulator(m, 1)
  local o = s:observe()
  assert(o.time == m.day_length and o.battery == m.battery_initial and o.pictures == 0)
  local total, steps = 0, 0
  while not s:done() do
    local r = s:step(rover.Action.WAIT)
    total = total + r
    steps = steps + 1
  end
  assert(s:step_count() == steps and math.abs(s:total_reward() - total) < 1e-9)
  raises("ROVER_E_STATE", function() s:step(0) end)
  s:reset_next()
  raises("ROVER_E_INVALID_ARGUMENT", function() s:step(4) end)
  assert(not pcall(s.step, s, 2 ^ 32 + 1)) -- would wrap to 1
  assert(not pcall(s.decide, s, 0.5))
  assert(s:step_count() == 0)
  local r, done, n = s:investigate()
  assert(n >= 1 and s:step_count() == n)
end)

local function returns_by_hand(m, choose, episodes, seed)
  local sim = rover.Simulator(m, seed)
  local out = {}
  for i = 0, episodes - 1 do
    sim:reset(seed, i)
    local total = 0
    while not sim:done() do
      local r = sim:decide(choose(sim))
      total = total + r
    end
    out[i + 1] = total
  end
  sim:close()
  return out
end

test("threshold evaluation equals stepping by hand", function()
  local m = rover.Model()
  local res = rover.evaluate(m, rover.ThresholdPolicy(3), 300, 17, 2, true)
  local by_hand = returns_by_hand(m, function(sim) return sim:observe().importance >= 3 and 1 or 0 end, 300, 17)
  assert(#res.returns == 300 and res.episodes == 300)
  local sum = 0
  for i = 1, 300 do
    assert(res.returns[i] == by_hand[i], "episode " .. (i - 1))
    sum = sum + by_hand[i]
  end
  assert(math.abs(res.mean - sum / 300) < 1e-9)
  local r1 = rover.evaluate(m, rover.ThresholdPolicy(3), 2000, 3, 1)
  local r4 = rover.evaluate(m, rover.ThresholdPolicy(3), 2000, 3, 4)
  assert(r1.mean == r4.mean and r1.sd == r4.sd and r1.returns == nil)
  raises("ROVER_E_INVALID_ARGUMENT", rover.evaluate, m, rover.ThresholdPolicy(3), 0, 1)
  raises("ROVER_E_INVALID_ARGUMENT", rover.ThresholdPolicy, 11)
end)

test("tabular policy, save and load", function()
  local m = rover.Model()
  local ab = rover.Abstraction(m)
  assert(ab:n_states() == 60)
  local bins = ab:bins()
  assert(bins[1] == 6 and bins[2] == 1 and bins[3] == 1 and bins[4] == 1)
  local choices = {}
  for s = 1, 60 do choices[s] = (s * 7) % 3 == 0 and 1 or 0 end
  local p = rover.TabularPolicy(ab, choices)
  assert(p:kind() == "tabular" and p:n_states() == 60)
  local t = p:table()
  for s = 1, 60 do assert(t[s] == choices[s]) end
  local by_hand = returns_by_hand(m, function(sim) return choices[ab:index_sim(sim) + 1] end, 100, 4)
  local res = rover.evaluate(m, p, 100, 4, 0, true)
  for i = 1, 100 do assert(res.returns[i] == by_hand[i]) end
  local path = tmpname()
  p:save(path, m)
  local q, warning = rover.load_policy(path, m)
  assert(warning == nil)
  local t2 = q:table()
  for s = 1, 60 do assert(t2[s] == choices[s]) end
  local other = rover.Model { wait_time = m.wait_time * 2 }
  raises("ROVER_E_MISMATCH", rover.load_policy, path, other)
  local q2, w2 = rover.load_policy(path, other, true)
  assert(q2:kind() == "tabular" and type(w2) == "string" and #w2 > 0)
  os.remove(path)
  raises("ROVER_E_INVALID_ARGUMENT", rover.TabularPolicy, ab, { 1, 0 })
  local th = rover.ThresholdPolicy(4)
  assert(th:kind() == "threshold" and th:thresholds()[1] == 4)
  local sim = rover.Simulator(m, 2)
  assert(th:choose(sim) == (sim:observe().importance >= 4 and 1 or 0))
  raises("ROVER_E_LIMIT", rover.Abstraction, m, 1024, 1024, 1, 1)
end)

test("learner: runs, progress, cancel, errors in callbacks", function()
  local m = rover.Model()
  local a, b = rover.Learner(m, nil, 5), rover.Learner(m, nil, 5)
  assert(a:get("alpha") == 0.01 and a:get("epsilon") == 0.3)
  a:run(2000)
  b:run(500)
  b:run(1500)
  local qa, qb = a:q(), b:q()
  for s = 1, 60 do assert(qa[s][1] == qb[s][1] and qa[s][2] == qb[s][2]) end
  assert(a:episodes() == 2000 and a:n_states() == 60)
  local reports = {}
  a:run(1000, { every = 250, eval_episodes = 100, progress = function(done, total, mean, eval)
    reports[#reports + 1] = { done, total, mean, eval }
  end })
  assert(#reports == 4 and reports[4][1] == 3000 and reports[4][2] == 3000)
  assert(reports[1][4] == reports[1][4]) -- not NaN: evaluations were asked for
  local pol = a:policy()
  local ev = rover.evaluate(m, pol, 100, 5 + 1, 1)
  assert(math.abs(reports[4][4] - ev.mean) < 1e-9)
  -- cancel
  local c = rover.Learner(m, nil, 1)
  local e = raises("ROVER_E_CANCELLED", function()
    c:run(1000, { every = 100, progress = function(done) return done >= 300 end })
  end)
  assert(c:episodes() == 300, e.message)
  c:run(10)
  assert(c:episodes() == 310)
  -- an error inside the callback comes back unchanged
  local ok, err = pcall(function()
    c:run(1000, { every = 100, progress = function(done) if done >= 500 then error({ mine = true }) end end })
  end)
  assert(not ok and type(err) == "table" and err.mine, tostring(err))
  assert(c:episodes() == 500, c:episodes())
  -- visits, greedy policy, save and load
  local v, q = a:visits(), a:q()
  local tab = pol:table()
  for s = 1, 60 do
    assert(tab[s] == ((q[s][2] >= q[s][1]) and 1 or 0))
    assert(v[s][1] >= 0 and v[s][2] >= 0)
  end
  local path = tmpname()
  a:save(path)
  local back, warning = rover.Learner.load(path, m)
  assert(warning == nil and back:episodes() == 3000)
  local qback = back:q()
  for s = 1, 60 do assert(qback[s][1] == q[s][1] and qback[s][2] == q[s][2]) end
  local fromfile = rover.load_policy(path, m)
  local t2 = fromfile:table()
  for s = 1, 60 do assert(t2[s] == tab[s]) end
  os.remove(path)
  raises("ROVER_E_INVALID_ARGUMENT", function() a:set("alpha", 2) end)
end)

test("learner: seed and abstraction", function()
  local m = rover.Model()
  local l = rover.Learner(m, nil, 5)
  assert(l:seed() == 5ULL and ffi.istype("uint64_t", l:seed()))
  assert(rover.Learner(m):seed() == 0ULL)
  assert(rover.Learner(m, nil, 0xFFFFFFFFFFFFFFFFULL):seed() == 0xFFFFFFFFFFFFFFFFULL)
  local d = l:abstraction():bins()
  assert(d[1] == 6 and d[2] == 1 and d[3] == 1 and d[4] == 1)
  local ab = rover.Abstraction(m, 3, 1, 1, 3)
  local l2 = rover.Learner(m, ab, 7)
  l2:run(100)
  local copy = l2:abstraction()
  local b = copy:bins()
  assert(b[1] == 3 and b[4] == 3 and copy:n_states() == 90)
  local path = tmpname()
  l2:save(path)
  local back = rover.Learner.load(path, m)
  os.remove(path)
  assert(back:seed() == 7ULL and back:abstraction():n_states() == 90)
  -- the copy outlives the learner
  l2:close()
  local sim = rover.Simulator(m, 1)
  assert(copy:index_sim(sim) == ab:index_sim(sim))
  raises("ROVER_CLOSED", function() return l2:seed() end)
  raises("ROVER_CLOSED", function() return l2:abstraction() end)
end)

test("t-test and compare", function()
  local m = rover.Model()
  local r = rover.compare(m, rover.ThresholdPolicy(3), rover.ThresholdPolicy(6), 1000, 40)
  local ea = rover.evaluate(m, rover.ThresholdPolicy(3), 1000, 40, 0, true)
  local eb = rover.evaluate(m, rover.ThresholdPolicy(6), 1000, 41, 0, true)
  assert(r.a.mean == ea.mean and r.b.mean == eb.mean)
  local t = rover.ttest(ea.returns, eb.returns)
  assert(math.abs(t.t - r.t) < 1e-9 * math.max(1, math.abs(r.t)) and t.df == 1998)
  local w = rover.ttest(ea.returns, eb.returns, true)
  assert(w.df ~= t.df and w.ci_low < w.difference and w.difference < w.ci_high)
  raises("ROVER_E_INVALID_ARGUMENT", rover.ttest, { 1 }, { 1, 2 })
end)

test("options tables (the ROVER_MDP_1.2 calls)", function()
  local m = rover.Model()
  local p3, p6 = rover.ThresholdPolicy(3), rover.ThresholdPolicy(6)
  -- evaluate: the options table gives the positional call's result; first_episode shifts the range.
  local pos = rover.evaluate(m, p3, 500, 9, 1, true)
  local opt = rover.evaluate(m, p3, 500, { seed = 9, threads = 2, returns = true })
  assert(pos.mean == opt.mean and pos.sd == opt.sd)
  local tail = rover.evaluate(m, p3, 499, { seed = 9, first_episode = 1, returns = true })
  for i = 1, 499 do assert(tail.returns[i] == pos.returns[i + 1]) end
  raises("ROVER_E_INVALID_ARGUMENT", rover.evaluate, m, p3, 10, { first_episode = 0xFFFFFFFFFFFFFFFFULL })
  -- compare: positional and table forms agree; paired runs both on the same episodes.
  local c1 = rover.compare(m, p3, p6, 800, 4, 1, true)
  local c2 = rover.compare(m, p3, p6, 800, { seed = 4, kind = "welch" })
  assert(c1.t == c2.t and c1.df == c2.df)
  local pr = rover.compare(m, p3, p6, 800, { seed = 4, kind = "paired", confidence = 0.9 })
  local ea = rover.evaluate(m, p3, 800, 4)
  assert(pr.a.mean == ea.mean and pr.df == 799 and pr.confidence == 0.9)
  assert(math.abs(pr.difference - (pr.a.mean - pr.b.mean)) < 1e-9)
  raises("ROVER_E_INVALID_ARGUMENT", rover.compare, m, p3, p3, 100, { kind = "paired" })
  raises("ROVER_E_INVALID_ARGUMENT", rover.compare, m, p3, p6, 100, { kind = "bayes" })
  -- Learner options: the defaults are the paper's learner.
  local a, b = rover.Learner(m, nil, 5), rover.Learner(m, { seed = 5 })
  a:run(300)
  b:run(300)
  local qa, qb = a:q(), b:q()
  for s = 1, #qa do assert(qa[s][1] == qb[s][1] and qa[s][2] == qb[s][2]) end
  local fine = rover.Learner(m, { abstraction = rover.Abstraction(m, 12, 2), alpha = 0.1, initial_q = 1.5 })
  assert(fine:n_states() == 240 and fine:get("alpha") == 0.1 and fine:get("initial_q") == 1.5)
  raises("ROVER_E_INVALID_ARGUMENT", rover.Learner, m, { actions = "diagonal" })
  local ql = rover.Learner(m, { algorithm = "q", seed = 5 })
  ql:run(300)
  assert(ql:n_states() == 60 and ql:q()[1][1] ~= nil)
  local hl = rover.Learner(m, { algorithm = "hierarchical", seed = 5 })
  hl:run(300)
  assert(hl:n_states() == 60 and hl:q()[1][1] ~= nil)
  raises("ROVER_E_INVALID_ARGUMENT", rover.Learner, m, { algorithm = "td" })
  raises("ROVER_E_INVALID_ARGUMENT", rover.Learner, m, { epsilon = 2 })
  -- Loaders: the mismatch message comes from the load report.
  local path = tmpname()
  a:save(path)
  local other = rover.Model { wait_recharge_rate = 0.2 }
  local _, none = rover.load_policy(path, m)
  assert(none == nil)
  local pol, warning = rover.load_policy(path, other, true)
  assert(pol and warning:find("fingerprint"), tostring(warning))
  local l2, w2 = rover.Learner.load(path, other, true)
  assert(l2:episodes() == 300 and w2:find("fingerprint"))
  raises("ROVER_E_MISMATCH", rover.load_policy, path, other)
  os.remove(path)
end)

test("close, close twice, use after close", function()
  local m = rover.Model()
  local objs = { m, rover.Simulator(m, 1), rover.Abstraction(m), rover.ThresholdPolicy(2), rover.Learner(m) }
  for _, o in ipairs(objs) do
    assert(not o:closed())
    o:close()
    o:close()
    assert(o:closed())
  end
  raises("ROVER_CLOSED", function() return m:get("day_length") end)
  raises("ROVER_CLOSED", function() return objs[2]:step(0) end)
  raises("ROVER_CLOSED", function() return rover.Simulator(m, 0) end)
end)

test("no growth across 10000 create/destroy cycles", function()
  local m = rover.Model()
  local ab = rover.Abstraction(m)
  local function cycle(explicit)
    local mm = rover.Model()
    local s = rover.Simulator(mm, 1)
    s:decide(1)
    local p = rover.ThresholdPolicy(3)
    local l = rover.Learner(mm, ab, 1)
    l:run(1)
    local lp = l:policy()
    if explicit then
      for _, o in ipairs({ lp, l, p, s, mm }) do o:close() end
    end
  end
  local function rss()
    local f = io.open("/proc/self/statm")
    local pages = tonumber(f:read("*l"):match("^%d+ (%d+)"))
    f:close()
    return pages * 4096
  end
  for _, explicit in ipairs({ true, false }) do
    for _ = 1, 500 do cycle(explicit) end
    collectgarbage("collect")
    local before = rss()
    for _ = 1, 10000 do cycle(explicit) end
    collectgarbage("collect")
    collectgarbage("collect")
    local growth = rss() - before
    assert(growth < 8 * 1024 * 1024, "RSS grew by " .. growth .. " bytes")
  end
end)

print(string.format("%d passed, %d failed", passed, failed))
os.exit(failed == 0 and 0 or 1)
