-- LuaJIT FFI binding of the learners beyond the paper (experimental tier,
-- rover-mdp/learners.h; docs/learners.md). A separate module so that the
-- stable binding's declarations stay those of the stable ABI:
--
--   local rover = require("rover_mdp")
--   local learners = require("rover_mdp_learners")
--   local model = rover.Model()
--   local macro = learners.Learner(model, { algorithm = "q", seed = 1 })
--   macro:run(100000)
--   local prim = learners.Learner(model, { algorithm = "sarsa", actions = "primitive", lambda = 0.5, seed = 2 })
--   learners.warm_start(prim, macro)   -- the constrained-to-relaxed transfer
--   prim:run(100000)
--   local q = learners.q(prim)          -- q[s + 1][a + 1], a a rover.Action value
--   local policy = prim:policy()        -- kind ROVER_POLICY_TABULAR_PRIMITIVE
--   print(rover.evaluate(model, policy, 10000, 1).mean, learners.act(policy, rover.Simulator(model, 1)))
--
-- Learners are rover_mdp.Learner objects: run (with its progress callback
-- and cancellation), save, load and policy are the stable binding's.
local ffi = require("ffi")
local rover = require("rover_mdp")
local C = rover.C

-- Function declarations may repeat those of other modules (LuaJIT accepts
-- an identical redeclaration of a function; not of a type).
ffi.cdef [[
int rover_learner_action_count(const rover_learner *learner, size_t *out);
int rover_learner_algorithm_name(int algorithm, const char **out);
int rover_learner_algorithm_parse(const char *name, int *out);
int rover_learner_warm_start(rover_learner *learner, const rover_learner *from);
int rover_learner_options_get(const rover_learner *learner, rover_learner_options *opts);
int rover_policy_act(const rover_policy *policy, const rover_sim *sim, int *out);
]]

local M = {}
local LEARNER_OPTIONS_VERSION = 1

--- rover_learner_algorithm values, by name.
M.Algorithm = { MC = 0, MC_EVERY = 1, Q = 2, SARSA = 3, HIERARCHICAL = 4 }
--- rover_action_set values, by name.
M.ActionSet = { MACRO = 0, PRIMITIVE = 1 }
--- rover_policy_kind_get() of a primitive-action learner's greedy policy (Policy:kind() returns "4").
M.POLICY_TABULAR_PRIMITIVE = 4

local function check(status)
  if status ~= 0 then
    error(setmetatable({ status = status, name = ffi.string(C.rover_status_name(status)),
                         message = ffi.string(C.rover_last_error()) }, rover.RoverError), 3)
  end
end

--- The name of an algorithm value ("mc", "mc-every", "q", "sarsa", "hierarchical").
function M.algorithm_name(value)
  if type(value) ~= "number" or value ~= math.floor(value) or value < -2147483648 or value > 2147483647 then
    error("rover_mdp_learners: algorithm = " .. tostring(value) .. " is not an integer in the range of a C int", 2)
  end
  local out = ffi.new("const char *[1]")
  check(C.rover_learner_algorithm_name(value, out))
  return ffi.string(out[0])
end

--- The algorithm value of a name (the inverse of algorithm_name).
function M.algorithm_parse(name)
  if type(name) ~= "string" then error("rover_mdp_learners: an algorithm name must be a string", 2) end
  local out = ffi.new("int[1]")
  check(C.rover_learner_algorithm_parse(name, out))
  return out[0]
end

--- A rover_mdp.Learner from options: {algorithm = "mc" | "mc-every" | "q" |
-- "sarsa" | "hierarchical", actions = "macro" | "primitive", abstraction =, seed =, alpha =,
-- epsilon =, initial_q =, lambda =} (each optional: the paper's settings;
-- lambda, SARSA's trace decay, is the learner setting "lambda").
function M.Learner(model, opts)
  opts = opts or {}
  local rest = {}
  for k, v in pairs(opts) do if k ~= "lambda" then rest[k] = v end end
  local learner = rover.Learner(model, rest)
  if opts.lambda ~= nil then learner:set("lambda", opts.lambda) end
  return learner
end

--- Columns of the learner's Q table: 2 (macro: rover.Choice) or 4 (primitive: rover.Action).
function M.action_count(learner)
  local out = ffi.new("size_t[1]")
  check(C.rover_learner_action_count(learner:_h(), out))
  return tonumber(out[0])
end

local ALGORITHM_NAMES = { [0] = "mc", "mc-every", "q", "sarsa", "hierarchical" }
local ACTION_SET_NAMES = { [0] = "macro", "primitive" }

--- The learner's settings: {algorithm, actions, seed (uint64 cdata), alpha, epsilon, initial_q, lambda}.
function M.options(learner)
  local o = ffi.new("rover_learner_options")
  check(C.rover_learner_options_init(o, LEARNER_OPTIONS_VERSION))
  check(C.rover_learner_options_get(learner:_h(), o))
  return { algorithm = ALGORITHM_NAMES[o.algorithm] or tostring(o.algorithm),
           actions = ACTION_SET_NAMES[o.actions] or tostring(o.actions),
           seed = o.seed, alpha = o.alpha, epsilon = o.epsilon, initial_q = o.initial_q,
           lambda = learner:get("lambda") }
end

--- Warm start: set the Q table of a primitive-action learner that has not
-- learned yet from a macro-action learner (docs/learners.md, "Warm start").
function M.warm_start(learner, from)
  check(C.rover_learner_warm_start(learner:_h(), from:_h()))
end

local function rows(n, k, buf, convert)
  local t = {}
  for s = 1, n do
    local row = {}
    for a = 1, k do row[a] = convert(buf[(s - 1) * k + (a - 1)]) end
    t[s] = row
  end
  return t
end

local function identity(x) return x end

--- Q for either action set: q[s + 1][a + 1], a a rover.Choice (macro) or a
-- rover.Action (primitive; s as in rover-mdp/learners.h).
function M.q(learner)
  local n, k = learner:n_states(), M.action_count(learner)
  local buf = ffi.new("double[?]", math.max(n * k, 1))
  check(C.rover_learner_q(learner:_h(), buf, n * k))
  return rows(n, k, buf, identity)
end

--- Visit counts, same layout as q().
function M.visits(learner)
  local n, k = learner:n_states(), M.action_count(learner)
  local buf = ffi.new("uint64_t[?]", math.max(n * k, 1))
  check(C.rover_learner_visits(learner:_h(), buf, n * k))
  return rows(n, k, buf, tonumber)
end

--- The primitive action (a rover.Action value) a policy takes in a
-- simulator's state: a primitive-action learner's greedy policy answers this
-- (Policy:choose refuses it); a macro policy answers with the action its
-- choice starts.
function M.act(policy, sim)
  local out = ffi.new("int[1]")
  check(C.rover_policy_act(policy:_h(), sim:_h(), out))
  return out[0]
end

return M
