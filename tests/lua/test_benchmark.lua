-- Tests of the LuaJIT binding of the benchmark protocol (bindings/lua/rover_mdp_benchmark.lua;
-- experimental tier, rover-mdp/benchmark.h, docs/benchmark.md).
-- Prints "N passed, M failed" and exits non-zero on any failure.
local ffi = require("ffi")
local rover = require("rover_mdp")
local benchmark = require("rover_mdp_benchmark")

local passed, failed = 0, 0
local function test(name, fn)
  local ok, err = xpcall(fn, debug.traceback)
  if ok then passed = passed + 1 else
    failed = failed + 1
    io.stderr:write("FAIL ", name, ": ", tostring(err), "\n")
  end
end

test("the reserved seeds come from the library", function()
  assert(benchmark.SEED == 0x62656e6368000000ULL and benchmark.STREAMS == 100)
  assert(benchmark.reserved(benchmark.SEED) and benchmark.reserved(benchmark.SEED + 99))
  assert(not benchmark.reserved(benchmark.SEED + 100) and not benchmark.reserved(1))
end)

test("the benchmark's episodes are the reserved streams", function()
  local p = rover.ThresholdPolicy(3)
  local r = benchmark.evaluate(p, 300, 1, true)
  assert(r.episodes == 300 and #r.returns == 300)
  for _, i in ipairs({ 0, 42, 99 }) do
    local e = rover.evaluate(rover.Model(), p, 3, benchmark.SEED + i, 1, true)
    for k = 1, 3 do assert(e.returns[k] == r.returns[3 * i + k]) end
  end
  local again = benchmark.evaluate(p, 300, 2)
  assert(again.mean == r.mean and again.se == r.se and again.returns == nil)
  local ok, err = pcall(benchmark.evaluate, p, 150)
  assert(not ok and rover.is_error(err, "ROVER_E_INVALID_ARGUMENT") and err.message:find("multiple", 1, true))
end)

print(string.format("%d passed, %d failed", passed, failed))
os.exit(failed == 0 and 0 or 1)
