-- rover-mdp from LuaJIT: a model, a simulated day, threshold policies,
-- learning with a progress callback, and a t-test.
--   LUA_PATH='bindings/lua/?.lua;;' ROVER_MDP_LIBRARY=build/src/librover-mdp.so.1 luajit examples/lua/quickstart.lua

local rover = require("rover_mdp")

local quick = arg and arg[1] == "--quick"
local learn_episodes = quick and 20000 or 200000
local eval_episodes = quick and 2000 or 20000

print(string.format("rover-mdp %s (%s)", rover.version(), rover.library))

local model = rover.Model()
print(string.format("day length %g h, battery %g Ah, %d parameters", model.day_length, model.battery_capacity,
  #rover.params()))

-- One day by hand: investigate sites of importance >= 3.
local sim = rover.Simulator(model, 1)
local sites = 0
while not sim:done() do
  local choice = sim:observe().importance >= 3 and rover.Choice.INVESTIGATE or rover.Choice.LEAVE
  sim:decide(choice)
  sites = sites + 1
end
print(string.format("one day: %d sites, return %g, %d primitive steps", sites, sim:total_reward(), sim:step_count()))
sim:close()

-- Threshold policies (the paper's Table 2), evaluated in C.
local best, best_mean = nil, -math.huge
for threshold = 0, 9 do
  local r = rover.evaluate(model, rover.ThresholdPolicy(threshold), eval_episodes, 2001)
  print(string.format("threshold %d: mean %7.2f  sd %6.2f", threshold, r.mean, r.sd))
  if r.mean > best_mean then best, best_mean = threshold, r.mean end
end

-- Monte Carlo control with the paper's settings, reporting 5 times.
local learner = rover.Learner(model, rover.Abstraction(model, 6), 7)
learner:run(learn_episodes, {
  every = learn_episodes / 5,
  eval_episodes = 1000,
  progress = function(done, total, mean_return, eval_mean)
    print(string.format("  %7d / %d episodes: learning mean %.2f, greedy policy %.2f", done, total, mean_return,
      eval_mean))
  end,
})
local policy = learner:policy()
print("learned thresholds per time bin: " .. table.concat(policy:thresholds(), " "))

local base = os.tmpname() -- creates the file: use a name beside it
os.remove(base)
local path = base .. ".json"
policy:save(path, model)
local loaded = rover.load_policy(path, model)
os.remove(path)

local t = rover.compare(model, loaded, rover.ThresholdPolicy(best), eval_episodes, 99)
print(string.format("learned %.2f vs threshold %d %.2f: difference %+.2f, p = %.3g", t.a.mean, best, t.b.mean,
  t.difference, t.p_value))
