-- LuaJIT FFI binding of the solver (experimental tier, rover-mdp/solver.h;
-- docs/solver.md). A separate module so that the stable binding's
-- declarations stay those of the stable ABI:
--
--   local rover = require("rover_mdp")
--   local solver = require("rover_mdp_solver")
--   local s = solver.Solver(rover.Model(), { actions = "macro", time_step = 0.0625, battery_step = 0.2 })
--   -- or { actions = "macro", precision = "fine" }: a preset grid (a step given overrides it)
--   s:run()
--   print(s:upper(), s:lower(10000, 1).mean)
--   local policy = s:policy()   -- a rover_mdp.Policy
local ffi = require("ffi")
local rover = require("rover_mdp")
local C = rover.C

ffi.cdef [[
typedef struct rover_solver rover_solver;
typedef struct rover_solver_options {
    unsigned int version;
    int actions;
    double time_step;
    double battery_step;
    uint32_t threads;
    uint64_t memory_limit;
    uint32_t belief_runs;
} rover_solver_options;
typedef int (*rover_solver_progress_fn)(double fraction, void *user_data);
int rover_solver_options_init(rover_solver_options *opts, unsigned int version);
int rover_solver_options_preset(rover_solver_options *opts, int precision);
int rover_solver_create(rover_solver **out, const rover_model *model, const rover_solver_options *opts);
void rover_solver_destroy(rover_solver *solver);
int rover_solver_run(rover_solver *solver, rover_solver_progress_fn progress, void *user_data);
int rover_solver_upper(const rover_solver *solver, double *out);
int rover_solver_lower(rover_solver *solver, uint64_t episodes, uint64_t seed, uint32_t threads, rover_summary *out);
int rover_solver_policy(const rover_solver *solver, rover_policy **out);
int rover_solver_set_lookahead(rover_solver *solver, double time_step, double battery_step);
int rover_solver_lookahead_policy(rover_solver *solver, rover_policy **out);
int rover_solver_lookahead_stats(const rover_solver *solver, double *seconds, uint64_t *bytes, double steps[2]);
int rover_solver_grid(const rover_solver *solver, uint32_t dims[4]);
int rover_solver_value(const rover_solver *solver, double *out, size_t len);
int rover_solver_policy_table(const rover_solver *solver, uint8_t *out, size_t len);
int rover_policy_act(const rover_policy *policy, const rover_sim *sim, int *out);
]]

local M = {}
local OPTIONS_VERSION = 2
local ACTIONS = { macro = 0, primitive = 1 }
local PRECISIONS = { default = 0, fine = 1 }

local function check(status)
  if status ~= 0 then
    error(setmetatable({ status = status, name = ffi.string(C.rover_status_name(status)),
                         message = ffi.string(C.rover_last_error()) }, rover.RoverError), 3)
  end
end

local Solver = {}
Solver.__index = Solver
M.Solver = setmetatable({}, { __call = function(_, model, opts)
  opts = opts or {}
  local o = ffi.new("rover_solver_options")
  check(C.rover_solver_options_init(o, OPTIONS_VERSION))
  local actions = opts.actions or "primitive"
  if ACTIONS[actions] == nil then error("rover_mdp_solver: actions must be 'macro' or 'primitive'", 2) end
  o.actions = ACTIONS[actions]
  -- The preset's grid for the action set; a step given overrides it.
  local precision = opts.precision or "default"
  if PRECISIONS[precision] == nil then error("rover_mdp_solver: precision must be 'default' or 'fine'", 2) end
  check(C.rover_solver_options_preset(o, PRECISIONS[precision]))
  if opts.time_step then o.time_step = opts.time_step end
  if opts.battery_step then o.battery_step = opts.battery_step end
  if opts.threads then o.threads = opts.threads end
  if opts.memory_limit then o.memory_limit = opts.memory_limit end
  if opts.belief_runs then o.belief_runs = opts.belief_runs end
  local pp = ffi.new("rover_solver *[1]")
  check(C.rover_solver_create(pp, model:_h(), o))
  return setmetatable({ _p = ffi.gc(pp[0], C.rover_solver_destroy), actions = actions }, Solver)
end })

--- Solve; progress(fraction) returning true cancels (ROVER_E_CANCELLED).
function Solver:run(progress)
  local cb = nil
  if progress then
    cb = ffi.cast("rover_solver_progress_fn", function(f) return progress(f) and 1 or 0 end)
  end
  local rc = C.rover_solver_run(self._p, cb, nil)
  if cb then cb:free() end
  check(rc)
end

function Solver:upper()
  local out = ffi.new("double[1]")
  check(C.rover_solver_upper(self._p, out))
  return out[0]
end

--- The lower bound: the lookahead policy (where it covers the model, else
--- the stored-choice policy) simulated: {episodes, mean, sd, se, min, max}.
--- Seed 2501 (the default) is reserved for the lower bounds of the docs.
function Solver:lower(episodes, seed, threads)
  local s = ffi.new("rover_summary")
  check(C.rover_solver_lower(self._p, episodes or 100000, seed or 2501, threads or 0, s))
  return { episodes = tonumber(s.episodes), mean = s.mean, sd = s.sd, se = s.se, min = s.min, max = s.max }
end

--- The greedy policy as a rover_mdp.Policy.
function Solver:policy()
  local pp = ffi.new("rover_policy *[1]")
  check(C.rover_solver_policy(self._p, pp))
  return rover.Policy._wrap(pp[0])
end

--- The lookahead's value pass's node spacing (0: the default).
function Solver:set_lookahead(time_step, battery_step)
  check(C.rover_solver_set_lookahead(self._p, time_step or 0, battery_step or 0))
end

--- The lookahead policy as a rover_mdp.Policy (not savable); runs the value pass if needed.
function Solver:lookahead_policy()
  local pp = ffi.new("rover_policy *[1]")
  check(C.rover_solver_lookahead_policy(self._p, pp))
  return rover.Policy._wrap(pp[0])
end

--- seconds of the value pass, bytes of its table, time step, battery step.
function Solver:lookahead_stats()
  local sec, mem, steps = ffi.new("double[1]"), ffi.new("uint64_t[1]"), ffi.new("double[2]")
  check(C.rover_solver_lookahead_stats(self._p, sec, mem, steps))
  return sec[0], tonumber(mem[0]), steps[0], steps[1]
end

--- time cells, battery cells, storage levels, local states per cell.
function Solver:grid()
  local d = ffi.new("uint32_t[4]")
  check(C.rover_solver_grid(self._p, d))
  return d[0], d[1], d[2], d[3]
end

--- The arrival values as a Lua table v[k][j][s] (1-based: time cell, battery cell, storage).
function Solver:value()
  local nt, nb, ns = self:grid()
  local n = nt * nb * ns
  local buf = ffi.new("double[?]", n)
  check(C.rover_solver_value(self._p, buf, n))
  local v = {}
  for k = 1, nt do
    local row = {}
    for j = 1, nb do
      local cell = {}
      for s = 1, ns do cell[s] = buf[((k - 1) * nb + (j - 1)) * ns + (s - 1)] end
      row[j] = cell
    end
    v[k] = row
  end
  return v
end

--- The policy table as a flat uint8_t cdata array and its length (docs/solver.md gives the order).
function Solver:policy_table()
  local nt, nb, ns, nl = self:grid()
  local n = nt * nb * ns * nl
  local buf = ffi.new("uint8_t[?]", n)
  check(C.rover_solver_policy_table(self._p, buf, n))
  return buf, n
end

--- The primitive action a policy takes in a simulator's state.
function M.act(policy, sim)
  local out = ffi.new("int[1]")
  check(C.rover_policy_act(policy:_h(), sim:_h(), out))
  return out[0]
end

return M
