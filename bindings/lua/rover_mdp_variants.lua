-- LuaJIT FFI binding of the model variants (experimental tier,
-- rover-mdp/variants.h; docs/model.md, "Variants"; docs/variants.md):
-- several candidate next sites and a hidden difficulty.
--
-- The variants are model parameters (candidate_sites,
-- candidate_importance_correlation, hidden_difficulty,
-- difficulty_indication_accuracy), so every rover_mdp Simulator, policy and
-- evaluation runs them; the functions here give the choice of the candidate
-- and the belief over the difficulty:
--
--   local rover = require("rover_mdp")
--   local variants = require("rover_mdp_variants")
--   local sim = rover.Simulator(rover.Model{candidate_sites = 3, hidden_difficulty = 1}, 1)
--   local departed = variants.depart(sim)      -- true: the candidates are drawn
--   local cands = variants.candidates(sim)     -- cands[c + 1] = {importance =, difficulty = (-1: hidden), traverse_time =}
--   local reward, done = variants.leave_to(sim, 2)   -- candidate 2 (0-based, as in C): cands[3]
--   local easy, medium, hard = variants.belief(sim)
--   local c = variants.policy_candidate(policy, sim)   -- where `policy` would drive
--
-- Candidate indices are the C library's (0-based); Lua arrays hold candidate
-- c at index c + 1, as the stable binding holds state s at s + 1.
local ffi = require("ffi")
local rover = require("rover_mdp")
local C = rover.C

ffi.cdef [[
int rover_sim_depart(rover_sim *sim, int *departed, double *reward, int *done);
int rover_sim_choosing(const rover_sim *sim, int *out);
int rover_sim_candidates(const rover_sim *sim, double *out, size_t len, size_t *count);
int rover_sim_leave_to(rover_sim *sim, size_t candidate, double *reward, int *done);
int rover_sim_belief(const rover_sim *sim, double *out, size_t len);
int rover_sim_spectrometer_runs(const rover_sim *sim, uint32_t *failed, uint32_t *satisfactory);
int rover_policy_candidate(const rover_policy *policy, const rover_sim *sim, size_t *out);
]]

local M = {}
M.MAX_CANDIDATES = 8   -- ROVER_MAX_CANDIDATES: the largest candidate_sites
M.CANDIDATE_SIZE = 3   -- ROVER_CANDIDATE_SIZE: values per candidate
M.BELIEF_SIZE = 3      -- ROVER_BELIEF_SIZE: easy, medium, hard

local function check(status)
  if status ~= 0 then
    error(setmetatable({ status = status, name = ffi.string(C.rover_status_name(status)),
                         message = ffi.string(C.rover_last_error()) }, rover.RoverError), 3)
  end
end

local int1 = ffi.typeof("int[1]")
local double1 = ffi.typeof("double[1]")

--- Start a leave: draws the candidates and leaves the rover choosing.
-- Returns departed (false: the battery could not pay the drive and the rover
-- waited one step instead), reward (of that wait, else 0), done.
function M.depart(sim)
  local departed, reward, done = int1(), double1(), int1()
  check(C.rover_sim_depart(sim:_h(), departed, reward, done))
  return departed[0] == 1, reward[0], done[0] ~= 0
end

--- Whether the rover is choosing among candidates (after depart, before leave_to).
function M.choosing(sim)
  local out = int1()
  check(C.rover_sim_choosing(sim:_h(), out))
  return out[0] ~= 0
end

--- The candidates the rover is choosing among: a Lua array, candidate c at
-- index c + 1, each {importance =, difficulty = (a rover difficulty, or -1
-- when hidden), traverse_time = (hours)}.
function M.candidates(sim)
  local n = M.MAX_CANDIDATES * M.CANDIDATE_SIZE
  local buf = ffi.new("double[?]", n)
  local count = ffi.new("size_t[1]")
  check(C.rover_sim_candidates(sim:_h(), buf, n, count))
  local t = {}
  for c = 1, tonumber(count[0]) do
    local base = (c - 1) * M.CANDIDATE_SIZE
    t[c] = { importance = buf[base], difficulty = buf[base + 1], traverse_time = buf[base + 2] }
  end
  return t
end

--- Drive to candidate `candidate` (0-based, below candidate_sites); returns reward, done.
function M.leave_to(sim, candidate)
  if type(candidate) ~= "number" or candidate ~= math.floor(candidate) or candidate < 0 or candidate >= 2 ^ 53 then
    error("rover_mdp_variants: candidate = " .. tostring(candidate) .. " is not a non-negative integer", 2)
  end
  local reward, done = double1(), int1()
  check(C.rover_sim_leave_to(sim:_h(), candidate, reward, done))
  return reward[0], done[0] ~= 0
end

--- The candidate (0-based) that `policy` drives to while the rover is
-- choosing: a solver policy of a model with several candidates chooses by
-- its bound (docs/solver.md), every other policy the default candidate (the
-- most important, the lowest index among equals). Stepping a policy by
-- hand, a leave is depart(sim) then leave_to(sim, policy_candidate(policy, sim)).
function M.policy_candidate(policy, sim)
  local out = ffi.new("size_t[1]")
  check(C.rover_policy_candidate(policy:_h(), sim:_h(), out))
  return tonumber(out[0])
end

--- The posterior over the current site's difficulty: p_easy, p_medium, p_hard
-- (hidden_difficulty models only).
function M.belief(sim)
  local buf = ffi.new("double[3]")
  check(C.rover_sim_belief(sim:_h(), buf, M.BELIEF_SIZE))
  return buf[0], buf[1], buf[2]
end

--- The completed spectrometer runs at the current site: failed, satisfactory
-- (hidden_difficulty models only).
function M.spectrometer_runs(sim)
  local f, g = ffi.new("uint32_t[1]"), ffi.new("uint32_t[1]")
  check(C.rover_sim_spectrometer_runs(sim:_h(), f, g))
  return tonumber(f[0]), tonumber(g[0])
end

return M
