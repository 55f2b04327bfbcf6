-- LuaJIT FFI binding of the benchmark protocol (experimental tier,
-- rover-mdp/benchmark.h; docs/benchmark.md): a policy of the default model
-- evaluated on the episodes reserved for evaluation.
--
--   local rover = require("rover_mdp")
--   local benchmark = require("rover_mdp_benchmark")
--   local r = benchmark.evaluate(rover.ThresholdPolicy(3), 100000)   -- {episodes, mean, sd, se, min, max}
--   benchmark.reserved(seed)     -- true for the reserved seeds, which `rover-mdp learn` refuses
--
-- The normalised score needs the reference file (JSON, which LuaJIT cannot
-- read without a library): `rover-mdp benchmark --format json` and
-- rover_mdp.benchmark in Python give it.
local ffi = require("ffi")
local rover = require("rover_mdp")
local C = rover.C

ffi.cdef [[
int rover_benchmark_seeds(uint64_t *first, uint32_t *count);
int rover_benchmark_reserved(uint64_t seed, int *out);
int rover_benchmark_evaluate(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                             uint32_t threads, rover_summary *out, double *returns, size_t returns_len);
]]

local M = {}

local function check(status)
  if status ~= 0 then
    error(setmetatable({ status = status, name = ffi.string(C.rover_status_name(status)),
                         message = ffi.string(C.rover_last_error()) }, rover.RoverError), 3)
  end
end

do
  local first, count = ffi.new("uint64_t[1]"), ffi.new("uint32_t[1]")
  check(C.rover_benchmark_seeds(first, count))
  M.SEED = first[0]                -- ROVER_BENCHMARK_SEED, a uint64_t cdata (above 2^53)
  M.STREAMS = tonumber(count[0])   -- ROVER_BENCHMARK_STREAMS
end

--- Whether seed (a number or a uint64_t cdata) is one of the reserved seeds.
function M.reserved(seed)
  local out = ffi.new("int[1]")
  check(C.rover_benchmark_reserved(ffi.cast("uint64_t", seed), out))
  return out[0] == 1
end

--- Evaluate a policy of the default model on `episodes` reserved episodes (a
-- multiple of STREAMS: episode k of stream i is episode (SEED + i, k)).
-- Returns {episodes, mean, sd, se, min, max} and, with want_returns, `returns`
-- (stream by stream, returns[i * E + k + 1]).
function M.evaluate(policy, episodes, threads, want_returns)
  local model = rover.Model()
  local out = ffi.new("rover_summary")
  local n = tonumber(episodes)
  local buf = want_returns and ffi.new("double[?]", n) or nil
  check(C.rover_benchmark_evaluate(model:_h(), policy:_h(), episodes, threads or 0, out, buf, buf and n or 0))
  local r = { episodes = tonumber(out.episodes), mean = out.mean, sd = out.sd, se = out.se, min = out.min, max = out.max }
  if buf then
    r.returns = {}
    for i = 1, n do r.returns[i] = buf[i - 1] end
  end
  model:close()
  return r
end

return M
