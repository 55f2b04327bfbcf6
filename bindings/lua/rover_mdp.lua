--- LuaJIT FFI binding of rover-mdp (librover-mdp.so.1, ABI 1).
--
--   local rover = require("rover_mdp")
--   local model = rover.Model()
--   local r = rover.evaluate(model, rover.ThresholdPolicy(3), 10000, 1)
--   print(r.mean, r.se)
--
-- The library is loaded from the path in ROVER_MDP_LIBRARY when that is set,
-- else with ffi.load("rover-mdp"), else ffi.load("librover-mdp.so.1"); its
-- ABI version is checked. Errors of the library are raised with error() as a
-- table {status = -2, name = "ROVER_E_PARSE", message = "..."} whose
-- tostring() is "ROVER_E_PARSE: message". Handles are released by the garbage
-- collector (ffi.gc) or at once by :close(); :close() twice is safe, and using
-- a closed object raises an error. See docs/lua.md.

-- The FFI is LuaJIT's: under another Lua say so, instead of "module 'ffi'
-- not found".
local have_ffi, ffi = pcall(require, "ffi")
if not have_ffi or type(jit) ~= "table" then
  error("rover_mdp: this module needs LuaJIT (it binds the C library through LuaJIT's FFI, which "
    .. tostring(_VERSION) .. " does not have); run it with luajit", 0)
end
local bit = require("bit")

-- The subset of include/rover-mdp/*.h this binding uses, declared exactly as
-- there (ROVER_API expands to nothing for the FFI).
ffi.cdef [[
typedef enum rover_status {
    ROVER_OK = 0,
    ROVER_E_INVALID_ARGUMENT = -1,
    ROVER_E_PARSE = -2,
    ROVER_E_IO = -3,
    ROVER_E_NO_MEMORY = -4,
    ROVER_E_MISMATCH = -5,
    ROVER_E_STATE = -6,
    ROVER_E_CANCELLED = -7,
    ROVER_E_CALLBACK = -8,
    ROVER_E_LIMIT = -9,
    ROVER_E_INTERNAL = -100
} rover_status;
const char *rover_last_error(void);
void rover_clear_error(void);
const char *rover_status_name(int status);
uint32_t rover_version_number(void);
const char *rover_version_string(void);
uint32_t rover_abi_version(void);
int rover_check_version(uint32_t abi_version, uint32_t version_number);

typedef struct rover_model rover_model;
int rover_model_create(rover_model **out);
int rover_model_create_from_json(rover_model **out, const char *json, size_t len);
int rover_model_create_from_file(rover_model **out, const char *path);
int rover_model_clone(rover_model **out, const rover_model *model);
void rover_model_destroy(rover_model *model);
int rover_model_set(rover_model *model, const char *name, double value);
int rover_model_get(const rover_model *model, const char *name, double *out);
size_t rover_model_param_count(void);
int rover_model_param_info(size_t index, const char **name, const char **unit,
                           double *min, double *max, int *is_integer);
int rover_model_to_json(const rover_model *model, char *buf, size_t cap, size_t *needed);
int rover_model_save(const rover_model *model, const char *path);
int rover_model_fingerprint(const rover_model *model, uint64_t *out);

typedef enum rover_action {
    ROVER_ACTION_LEAVE = 0,
    ROVER_ACTION_PICTURE = 1,
    ROVER_ACTION_SPECTROMETER = 2,
    ROVER_ACTION_WAIT = 3
} rover_action;
typedef enum rover_choice {
    ROVER_CHOICE_LEAVE = 0,
    ROVER_CHOICE_INVESTIGATE = 1
} rover_choice;
typedef struct rover_sim rover_sim;
int rover_sim_create(rover_sim **out, const rover_model *model, uint64_t seed);
void rover_sim_destroy(rover_sim *sim);
int rover_sim_reset(rover_sim *sim, uint64_t seed, uint64_t episode);
int rover_sim_reset_next(rover_sim *sim);
int rover_sim_step(rover_sim *sim, int action, double *reward, int *done);
int rover_sim_investigate(rover_sim *sim, double *reward, int *done, uint32_t *steps);
int rover_sim_decide(rover_sim *sim, int choice, double *reward, int *done);
int rover_sim_observe(const rover_sim *sim, double *out, size_t len);
int rover_sim_is_done(const rover_sim *sim, int *out);
int rover_sim_total_reward(const rover_sim *sim, double *out);
int rover_sim_step_count(const rover_sim *sim, uint64_t *out);

typedef struct rover_abstraction rover_abstraction;
int rover_abstraction_create(rover_abstraction **out, const rover_model *model,
                             uint32_t time_bins, uint32_t battery_bins,
                             uint32_t storage_bins, uint32_t difficulty_bins);
void rover_abstraction_destroy(rover_abstraction *abstraction);
int rover_abstraction_state_count(const rover_abstraction *abstraction, size_t *out);
int rover_abstraction_bins(const rover_abstraction *abstraction, uint32_t bins[4]);
int rover_abstraction_index_sim(const rover_abstraction *abstraction, const rover_sim *sim,
                                size_t *out);

typedef struct rover_policy rover_policy;
int rover_policy_create_threshold(rover_policy **out, int threshold);
int rover_policy_create_tabular(rover_policy **out, const rover_abstraction *abstraction,
                                const int32_t *choices, size_t len);
void rover_policy_destroy(rover_policy *policy);
int rover_policy_kind_get(const rover_policy *policy, int *out);
int rover_policy_choose(const rover_policy *policy, const rover_sim *sim, int *out);
int rover_policy_state_count(const rover_policy *policy, size_t *out);
int rover_policy_table(const rover_policy *policy, int32_t *out, size_t len);
int rover_policy_thresholds(const rover_policy *policy, int32_t *out, size_t len,
                            size_t *time_bins);
int rover_policy_save(const rover_policy *policy, const rover_model *model, const char *path);
int rover_policy_load(rover_policy **out, const rover_model *model, const char *path,
                      uint32_t flags);

typedef struct rover_summary {
    uint64_t episodes;
    double mean;
    double sd;
    double se;
    double min;
    double max;
} rover_summary;
int rover_evaluate(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                   uint64_t seed, uint32_t threads, rover_summary *out, double *returns,
                   size_t returns_len);

typedef struct rover_ttest_result {
    rover_summary a;
    rover_summary b;
    double difference;
    double t;
    double df;
    double p_value;
    double ci_low;
    double ci_high;
    double confidence;
} rover_ttest_result;
int rover_ttest(const double *a, size_t na, const double *b, size_t nb, int kind,
                double confidence, rover_ttest_result *out);
int rover_compare(const rover_model *model, const rover_policy *a, const rover_policy *b,
                  uint64_t episodes, uint64_t seed, uint32_t threads, int kind,
                  rover_ttest_result *out);

typedef struct rover_learner rover_learner;
typedef int (*rover_progress_fn)(uint64_t episodes_done, uint64_t episodes_total, double mean_return,
                                 double eval_mean, void *user_data);
int rover_learner_create(rover_learner **out, const rover_model *model,
                         const rover_abstraction *abstraction, uint64_t seed);
void rover_learner_destroy(rover_learner *learner);
int rover_learner_set(rover_learner *learner, const char *name, double value);
int rover_learner_get(const rover_learner *learner, const char *name, double *out);
int rover_learner_set_progress(rover_learner *learner, rover_progress_fn fn, uint64_t every,
                               uint64_t eval_episodes, void *user_data);
int rover_learner_run(rover_learner *learner, uint64_t episodes);
int rover_learner_episodes(const rover_learner *learner, uint64_t *out);
int rover_learner_state_count(const rover_learner *learner, size_t *out);
int rover_learner_abstraction(const rover_learner *learner, rover_abstraction **out);
int rover_learner_seed(const rover_learner *learner, uint64_t *out);
int rover_learner_q(const rover_learner *learner, double *out, size_t len);
int rover_learner_visits(const rover_learner *learner, uint64_t *out, size_t len);
int rover_learner_policy(const rover_learner *learner, rover_policy **out);
int rover_learner_save(const rover_learner *learner, const char *path);
int rover_learner_load(rover_learner **out, const rover_model *model, const char *path,
                       uint32_t flags);

typedef struct rover_evaluate_options {
    unsigned int version;
    uint64_t seed;
    uint32_t threads;
    double *returns;
    size_t returns_len;
    uint64_t first_episode;
} rover_evaluate_options;
int rover_evaluate_ext(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                       const rover_evaluate_options *opts, rover_summary *out);
typedef struct rover_compare_options {
    unsigned int version;
    int kind;
    double confidence;
    uint64_t seed;
    uint32_t threads;
} rover_compare_options;
int rover_compare_ext(const rover_model *model, const rover_policy *a, const rover_policy *b,
                      uint64_t episodes, const rover_compare_options *opts, rover_ttest_result *out);
typedef struct rover_learner_options {
    unsigned int version;
    int algorithm;
    int actions;
    const rover_abstraction *abstraction;
    uint64_t seed;
    double alpha;
    double epsilon;
    double initial_q;
} rover_learner_options;
int rover_learner_options_init(rover_learner_options *opts, unsigned int version);
int rover_learner_create_ext(rover_learner **out, const rover_model *model,
                             const rover_learner_options *opts);
typedef struct rover_load_report {
    unsigned int version;
    int model_mismatch;
    uint64_t file_fingerprint;
    uint64_t model_fingerprint;
    char message[512];
} rover_load_report;
int rover_policy_load_ext(rover_policy **out, const rover_model *model, const char *path, uint32_t flags,
                          rover_load_report *report);
int rover_learner_load_ext(rover_learner **out, const rover_model *model, const char *path, uint32_t flags,
                           rover_load_report *report);
]]

local ABI_VERSION = 1
local HEADER_VERSION_NUMBER = 10200 -- 1.2.0: uses functions of ROVER_MDP_1.2
-- Versions of the option structs declared above (include/rover-mdp/*.h).
local EVALUATE_OPTIONS_VERSION = 1
local COMPARE_OPTIONS_VERSION = 1
local LEARNER_OPTIONS_VERSION = 1
local LOAD_REPORT_VERSION = 1
local OBS_SIZE = 7
local LOAD_ALLOW_MODEL_MISMATCH = 1

local M = {}

---------------------------------------------------------------------- loading

local function load_library()
  local tried = {}
  local env = os.getenv("ROVER_MDP_LIBRARY")
  local names = (env and env ~= "") and { env } or { "rover-mdp", "librover-mdp.so.1" }
  for _, name in ipairs(names) do
    local ok, lib = pcall(ffi.load, name)
    if ok then
      local abi = lib.rover_abi_version()
      if abi ~= ABI_VERSION then
        tried[#tried + 1] = name .. ": ABI " .. tostring(abi) .. ", this binding needs " .. ABI_VERSION
      elseif lib.rover_check_version(ABI_VERSION, HEADER_VERSION_NUMBER) ~= 0 then
        tried[#tried + 1] = name .. ": " .. ffi.string(lib.rover_last_error())
      else
        return lib, name
      end
    else
      tried[#tried + 1] = name .. ": " .. tostring(lib)
    end
  end
  error("rover_mdp: cannot load librover-mdp (ABI " .. ABI_VERSION .. "); set ROVER_MDP_LIBRARY. Tried:\n  "
    .. table.concat(tried, "\n  "), 0)
end

local C, library_name = load_library()
M.C = C -- the raw FFI namespace, for functions this module does not wrap
M.library = library_name

----------------------------------------------------------------------- errors

local RoverError = {}
RoverError.__index = RoverError
RoverError.__tostring = function(e) return e.name .. ": " .. e.message end
M.RoverError = RoverError

--- Build the error object of a failed call (status < 0).
local function make_error(status, message)
  return setmetatable({
    status = status,
    name = ffi.string(C.rover_status_name(status)),
    message = message or ffi.string(C.rover_last_error()),
  }, RoverError)
end

local function check(status)
  if status ~= 0 then error(make_error(status), 3) end
end

--- True if e is an error raised by this module (optionally of one status name).
function M.is_error(e, name)
  return getmetatable(e) == RoverError and (name == nil or e.name == name)
end

local function closed_error(what)
  error(setmetatable({ status = 0, name = "ROVER_CLOSED", message = what .. " is closed" }, RoverError), 3)
end

local function u64(v, what)
  if type(v) == "number" then
    if v < 0 or v ~= math.floor(v) or v >= 2 ^ 64 then
      error("rover_mdp: " .. what .. " = " .. tostring(v) .. " is not an integer in [0, 2^64)", 3)
    end
  elseif type(v) ~= "cdata" then
    error("rover_mdp: " .. what .. " must be a number or a uint64_t", 3)
  end
  return v
end

--- An int argument: a Lua number that is an integer within int32 (the FFI
-- would silently wrap others into a valid value).
local function int(v, what)
  if type(v) ~= "number" or v ~= math.floor(v) or v < -2147483648 or v > 2147483647 then
    error("rover_mdp: " .. what .. " = " .. tostring(v) .. " is not an integer in the range of a C int", 3)
  end
  return v
end

------------------------------------------------------------------------ misc

function M.version() return ffi.string(C.rover_version_string()) end
function M.version_number() return tonumber(C.rover_version_number()) end
function M.abi_version() return tonumber(C.rover_abi_version()) end

M.Action = { LEAVE = 0, PICTURE = 1, SPECTROMETER = 2, WAIT = 3 }
M.Choice = { LEAVE = 0, INVESTIGATE = 1 }
M.OBS_NAMES = { "time", "battery", "storage", "difficulty", "importance", "pictures", "spectrometer" }

local out_ptr = ffi.typeof("void *[1]")
local double1 = ffi.typeof("double[1]")
local int1 = ffi.typeof("int[1]")
local size1 = ffi.typeof("size_t[1]")
local u64_1 = ffi.typeof("uint64_t[1]")

--- Shared machinery of the handle classes.
local function handle_class(name, ctype, destroy)
  local cls = { __name = name }
  cls.__index = cls
  local ptr_t = ffi.typeof(ctype .. " *")
  local pptr_t = ffi.typeof(ctype .. " *[1]")
  cls._pptr = pptr_t
  function cls._wrap(p, fields)
    local self = fields or {}
    self._p = ffi.gc(ffi.cast(ptr_t, p), C[destroy])
    return setmetatable(self, cls)
  end
  function cls:_h()
    local p = rawget(self, "_p")
    if p == nil then closed_error(name) end
    return p
  end
  function cls:close()
    local p = rawget(self, "_p")
    if p ~= nil then
      self._p = nil
      ffi.gc(p, nil)
      C[destroy](p)
    end
  end
  function cls:closed() return rawget(self, "_p") == nil end
  cls.__tostring = function(self) return "rover_mdp." .. name .. (self:closed() and " (closed)" or "") end
  return cls
end

------------------------------------------------------------------------ Model

local params, param_index = {}, {}
do
  local n = tonumber(C.rover_model_param_count())
  local name, unit = ffi.new("const char *[1]"), ffi.new("const char *[1]")
  local lo, hi, integer = double1(), double1(), int1()
  for i = 0, n - 1 do
    check(C.rover_model_param_info(i, name, unit, lo, hi, integer))
    local p = { name = ffi.string(name[0]), unit = ffi.string(unit[0]), min = lo[0], max = hi[0],
                is_integer = integer[0] ~= 0 }
    params[#params + 1] = p
    param_index[p.name] = p
  end
end

--- Every parameter: an array of {name, unit, min, max, is_integer}.
function M.params()
  local out = {}
  for i, p in ipairs(params) do
    out[i] = { name = p.name, unit = p.unit, min = p.min, max = p.max, is_integer = p.is_integer }
  end
  return out
end

local Model = handle_class("Model", "rover_model", "rover_model_destroy")
M.Model = Model
local model_methods = {}
for k, v in pairs(Model) do model_methods[k] = v end

local function json_number(v)
  if type(v) ~= "number" or v ~= v or v == math.huge or v == -math.huge then
    error("rover_mdp: parameter values must be finite numbers", 4)
  end
  return string.format("%.17g", v)
end

function Model.from_json(text)
  local pp = Model._pptr()
  check(C.rover_model_create_from_json(pp, text, #text))
  return Model._wrap(pp[0])
end

function Model.from_file(path)
  local pp = Model._pptr()
  check(C.rover_model_create_from_file(pp, path))
  return Model._wrap(pp[0])
end

--- rover_mdp.Model() has the library defaults; Model{day_length = 10, ...}
-- changes some, validated together.
setmetatable(Model, {
  __call = function(_, values)
    if values and next(values) then
      local parts = {}
      for k, v in pairs(values) do
        if type(k) ~= "string" or not k:match("^[%w_]+$") then
          error("rover_mdp: parameter names must be identifiers", 2)
        end
        parts[#parts + 1] = string.format("%q: %s", k, json_number(v))
      end
      return Model.from_json("{" .. table.concat(parts, ", ") .. "}")
    end
    local pp = Model._pptr()
    check(C.rover_model_create(pp))
    return Model._wrap(pp[0])
  end,
})

function Model:get(name)
  local out = double1()
  check(C.rover_model_get(self:_h(), name, out))
  return out[0]
end

function Model:set(name, value)
  check(C.rover_model_set(self:_h(), name, value))
end

function Model:copy()
  local pp = Model._pptr()
  check(C.rover_model_clone(pp, self:_h()))
  return Model._wrap(pp[0])
end

function Model:to_json()
  local h = self:_h()
  local need = size1()
  check(C.rover_model_to_json(h, nil, 0, need))
  local buf = ffi.new("char[?]", need[0])
  check(C.rover_model_to_json(h, buf, need[0], need))
  return ffi.string(buf)
end

function Model:save(path) check(C.rover_model_save(self:_h(), path)) end

--- The fingerprint as a uint64_t cdata.
function Model:fingerprint()
  local out = u64_1()
  check(C.rover_model_fingerprint(self:_h(), out))
  return out[0]
end

--- The fingerprint as 16 hexadecimal digits.
function Model:fingerprint_hex() return bit.tohex(self:fingerprint(), 16) end

--- All parameters as a table name -> value.
function Model:to_table()
  local t = {}
  for _, p in ipairs(params) do t[p.name] = self:get(p.name) end
  return t
end

-- Parameters are also fields: model.day_length, model.day_length = 10.
Model.__index = function(self, k)
  local m = Model[k]
  if m ~= nil then return m end
  if param_index[k] then return Model.get(self, k) end
  return nil
end
Model.__newindex = function(self, k, v)
  if param_index[k] then return Model.set(self, k, v) end
  if k == "_p" then return rawset(self, k, v) end
  error("rover_mdp: '" .. tostring(k) .. "' is not a parameter of the rover model", 2)
end

-------------------------------------------------------------------- Simulator

local Simulator = handle_class("Simulator", "rover_sim", "rover_sim_destroy")
M.Simulator = Simulator

setmetatable(Simulator, {
  __call = function(_, model, seed)
    local pp = Simulator._pptr()
    check(C.rover_sim_create(pp, model:_h(), u64(seed or 0, "seed")))
    return Simulator._wrap(pp[0], { _r = double1(), _d = int1(), _n = ffi.new("uint32_t[1]"),
                                    _obs = ffi.new("double[7]") })
  end,
})

function Simulator:reset(seed, episode)
  check(C.rover_sim_reset(self:_h(), u64(seed, "seed"), u64(episode or 0, "episode")))
end

function Simulator:reset_next() check(C.rover_sim_reset_next(self:_h())) end

--- Apply a primitive action; returns reward, done.
function Simulator:step(action)
  check(C.rover_sim_step(self:_h(), int(action, "action"), self._r, self._d))
  return self._r[0], self._d[0] ~= 0
end

--- Run the investigate macro; returns reward, done, primitive steps.
function Simulator:investigate()
  check(C.rover_sim_investigate(self:_h(), self._r, self._d, self._n))
  return self._r[0], self._d[0] ~= 0, tonumber(self._n[0])
end

--- Take one decision of the two-action view; returns reward, done.
function Simulator:decide(choice)
  check(C.rover_sim_decide(self:_h(), int(choice, "choice"), self._r, self._d))
  return self._r[0], self._d[0] ~= 0
end

--- The state as a table {time=, battery=, storage=, difficulty=, importance=, pictures=, spectrometer=}.
function Simulator:observe()
  local o = self._obs
  check(C.rover_sim_observe(self:_h(), o, OBS_SIZE))
  local t = {}
  for i, name in ipairs(M.OBS_NAMES) do t[name] = o[i - 1] end
  return t
end

function Simulator:done()
  local out = int1()
  check(C.rover_sim_is_done(self:_h(), out))
  return out[0] ~= 0
end

function Simulator:total_reward()
  local out = double1()
  check(C.rover_sim_total_reward(self:_h(), out))
  return out[0]
end

function Simulator:step_count()
  local out = u64_1()
  check(C.rover_sim_step_count(self:_h(), out))
  return tonumber(out[0])
end

------------------------------------------------------------------ Abstraction

local Abstraction = handle_class("Abstraction", "rover_abstraction", "rover_abstraction_destroy")
M.Abstraction = Abstraction

setmetatable(Abstraction, {
  __call = function(_, model, time_bins, battery_bins, storage_bins, difficulty_bins)
    local pp = Abstraction._pptr()
    check(C.rover_abstraction_create(pp, model:_h(), time_bins or 6, battery_bins or 1, storage_bins or 1,
      difficulty_bins or 1))
    return Abstraction._wrap(pp[0])
  end,
})

function Abstraction:n_states()
  local out = size1()
  check(C.rover_abstraction_state_count(self:_h(), out))
  return tonumber(out[0])
end

function Abstraction:bins()
  local b = ffi.new("uint32_t[4]")
  check(C.rover_abstraction_bins(self:_h(), b))
  return { tonumber(b[0]), tonumber(b[1]), tonumber(b[2]), tonumber(b[3]) }
end

function Abstraction:index_sim(sim)
  local out = size1()
  check(C.rover_abstraction_index_sim(self:_h(), sim:_h(), out))
  return tonumber(out[0])
end

--------------------------------------------------------------------- policies

local Policy = handle_class("Policy", "rover_policy", "rover_policy_destroy")
M.Policy = Policy
local KINDS = { [0] = "threshold", [1] = "tabular", [2] = "callback" }

function M.ThresholdPolicy(threshold)
  local pp = Policy._pptr()
  check(C.rover_policy_create_threshold(pp, int(threshold, "threshold")))
  return Policy._wrap(pp[0])
end

--- choices: a Lua array (1-based) of 0/1 (or booleans), one per abstract state.
function M.TabularPolicy(abstraction, choices)
  local n = #choices
  local buf = ffi.new("int32_t[?]", n)
  for i = 1, n do
    local c = choices[i]
    if c == true then c = 1 elseif c == false then c = 0 end
    buf[i - 1] = int(c, "choices[" .. i .. "]")
  end
  local pp = Policy._pptr()
  check(C.rover_policy_create_tabular(pp, abstraction:_h(), buf, n))
  return Policy._wrap(pp[0])
end

function Policy:kind()
  local out = int1()
  check(C.rover_policy_kind_get(self:_h(), out))
  return KINDS[out[0]] or tostring(out[0])
end

function Policy:n_states()
  local out = size1()
  check(C.rover_policy_state_count(self:_h(), out))
  return tonumber(out[0])
end

function Policy:choose(sim)
  local out = int1()
  check(C.rover_policy_choose(self:_h(), sim:_h(), out))
  return out[0]
end

--- Lowest importance investigated per time bin (a Lua array).
function Policy:thresholds()
  local n = math.max(math.floor(self:n_states() / 10), 1)
  local buf = ffi.new("int32_t[?]", n)
  local written = size1()
  check(C.rover_policy_thresholds(self:_h(), buf, n, written))
  local t = {}
  for i = 1, tonumber(written[0]) do t[i] = buf[i - 1] end
  return t
end

--- The table of a tabular policy (a Lua array of 0/1, state s at index s + 1).
function Policy:table()
  local n = self:n_states()
  local buf = ffi.new("int32_t[?]", math.max(n, 1))
  check(C.rover_policy_table(self:_h(), buf, n))
  local t = {}
  for i = 1, n do t[i] = buf[i - 1] end
  return t
end

function Policy:save(path, model)
  check(C.rover_policy_save(self:_h(), model:_h(), path))
end

local function new_report()
  local r = ffi.new("rover_load_report")
  r.version = LOAD_REPORT_VERSION
  return r
end

local function report_warning(r)
  return r.model_mismatch ~= 0 and ffi.string(r.message) or nil
end

--- Load a policy file; returns the policy and, when allow_model_mismatch let
-- a file made for another model through, the load report's message (else nil).
function M.load_policy(path, model, allow_model_mismatch)
  local pp = Policy._pptr()
  local r = new_report()
  check(C.rover_policy_load_ext(pp, model:_h(), path, allow_model_mismatch and LOAD_ALLOW_MODEL_MISMATCH or 0, r))
  return Policy._wrap(pp[0]), report_warning(r)
end

------------------------------------------------------------------- evaluation

local function summary_table(s)
  return { episodes = tonumber(s.episodes), mean = s.mean, sd = s.sd, se = s.se, min = s.min, max = s.max }
end

--- Evaluate a policy. Either positional, evaluate(model, policy, episodes,
-- seed, threads, want_returns), or with an options table as the fourth
-- argument: evaluate(model, policy, episodes, {seed =, threads =, returns =
-- true, first_episode =}). Returns a table {episodes, mean, sd, se, min, max,
-- returns}; returns (a Lua array) only when asked for.
function M.evaluate(model, policy, episodes, seed, threads, want_returns)
  local o = ffi.new("rover_evaluate_options")
  o.version = EVALUATE_OPTIONS_VERSION
  if type(seed) == "table" then
    local opts = seed
    o.seed = u64(opts.seed or 0, "seed")
    o.threads = opts.threads or 0
    o.first_episode = u64(opts.first_episode or 0, "first_episode")
    want_returns = opts.returns
  else
    o.seed = u64(seed or 0, "seed")
    o.threads = threads or 0
  end
  local out = ffi.new("rover_summary")
  local buf, n = nil, 0
  episodes = u64(episodes, "episodes")
  if want_returns then
    n = tonumber(episodes)
    buf = ffi.new("double[?]", n)
    o.returns = buf
    o.returns_len = n
  end
  check(C.rover_evaluate_ext(model:_h(), policy:_h(), episodes, o, out))
  local r = summary_table(out)
  if buf then
    local t = {}
    for i = 1, n do t[i] = buf[i - 1] end
    r.returns = t
  end
  return r
end

local function ttest_table(r)
  return { a = summary_table(r.a), b = summary_table(r.b), difference = r.difference, t = r.t, df = r.df,
           p_value = r.p_value, ci_low = r.ci_low, ci_high = r.ci_high, confidence = r.confidence }
end

local function doubles(t)
  local buf = ffi.new("double[?]", #t)
  for i = 1, #t do buf[i - 1] = t[i] end
  return buf, #t
end

--- Two-sample t-test of two Lua arrays (Student's; Welch's if welch).
function M.ttest(a, b, welch, confidence)
  local ba, na = doubles(a)
  local bb, nb = doubles(b)
  local out = ffi.new("rover_ttest_result")
  check(C.rover_ttest(ba, na, bb, nb, welch and 1 or 0, confidence or 0.95, out))
  return ttest_table(out)
end

local TTEST_KINDS = { student = 0, welch = 1, paired = 2 }

--- Compare two policies. Positional, compare(model, a, b, episodes, seed,
-- threads, welch): A on (seed, i), B on (seed + 1, i), Student's or Welch's
-- test. Or with an options table as the fifth argument: {seed =, threads =,
-- kind = "student" | "welch" | "paired", confidence =}; "paired" runs both on
-- (seed, i) and tests the per-episode differences.
function M.compare(model, a, b, episodes, seed, threads, welch)
  local o = ffi.new("rover_compare_options")
  o.version = COMPARE_OPTIONS_VERSION
  o.confidence = 0.95
  if type(seed) == "table" then
    local opts = seed
    local kind = TTEST_KINDS[opts.kind or "student"]
    if kind == nil then
      error(make_error(C.ROVER_E_INVALID_ARGUMENT, "kind = " .. tostring(opts.kind) .. ": use student, welch or paired"))
    end
    o.kind = kind
    o.seed = u64(opts.seed or 0, "seed")
    o.threads = opts.threads or 0
    o.confidence = opts.confidence or 0.95
  else
    o.kind = welch and 1 or 0
    o.seed = u64(seed or 0, "seed")
    o.threads = threads or 0
  end
  local out = ffi.new("rover_ttest_result")
  check(C.rover_compare_ext(model:_h(), a:_h(), b:_h(), u64(episodes, "episodes"), o, out))
  return ttest_table(out)
end

---------------------------------------------------------------------- Learner

local Learner = handle_class("Learner", "rover_learner", "rover_learner_destroy")
M.Learner = Learner

local ALGORITHMS = { mc = 0, ["mc-every"] = 1, q = 2, sarsa = 3, hierarchical = 4 } -- 1..4: rover-mdp/learners.h (experimental)
local ACTION_SETS = { macro = 0, primitive = 1 }

local function learner_from_options(model, opts)
  local o = ffi.new("rover_learner_options")
  check(C.rover_learner_options_init(o, LEARNER_OPTIONS_VERSION))
  local function enum(map, v, what)
    if v == nil then return nil end
    local x = map[v]
    if x == nil then error(make_error(C.ROVER_E_INVALID_ARGUMENT, what .. " = " .. tostring(v) .. " is not known")) end
    return x
  end
  o.algorithm = enum(ALGORITHMS, opts.algorithm, "algorithm") or o.algorithm
  o.actions = enum(ACTION_SETS, opts.actions, "actions") or o.actions
  if opts.abstraction ~= nil then o.abstraction = opts.abstraction:_h() end
  if opts.seed ~= nil then o.seed = u64(opts.seed, "seed") end
  if opts.alpha ~= nil then o.alpha = opts.alpha end
  if opts.epsilon ~= nil then o.epsilon = opts.epsilon end
  if opts.initial_q ~= nil then o.initial_q = opts.initial_q end
  local pp = Learner._pptr()
  check(C.rover_learner_create_ext(pp, model:_h(), o))
  return Learner._wrap(pp[0])
end

setmetatable(Learner, {
  -- Learner(model, abstraction, seed), or Learner(model, {abstraction =,
  -- seed =, alpha =, epsilon =, initial_q =, algorithm = "mc", actions =
  -- "macro"}) (every field optional: the paper's settings).
  __call = function(_, model, abstraction, seed)
    if type(abstraction) == "table" and getmetatable(abstraction) ~= Abstraction then
      return learner_from_options(model, abstraction)
    end
    local own = abstraction == nil
    if own then abstraction = Abstraction(model) end
    local pp = Learner._pptr()
    local rc = C.rover_learner_create(pp, model:_h(), abstraction:_h(), u64(seed or 0, "seed"))
    if own then abstraction:close() end
    check(rc)
    return Learner._wrap(pp[0])
  end,
})

--- Load a learner file; returns the learner and the mismatch message (or nil).
function Learner.load(path, model, allow_model_mismatch)
  local pp = Learner._pptr()
  local r = new_report()
  check(C.rover_learner_load_ext(pp, model:_h(), path, allow_model_mismatch and LOAD_ALLOW_MODEL_MISMATCH or 0, r))
  return Learner._wrap(pp[0]), report_warning(r)
end

function Learner:set(name, value) check(C.rover_learner_set(self:_h(), name, value)) end

function Learner:get(name)
  local out = double1()
  check(C.rover_learner_get(self:_h(), name, out))
  return out[0]
end

function Learner:episodes()
  local out = u64_1()
  check(C.rover_learner_episodes(self:_h(), out))
  return tonumber(out[0])
end

function Learner:n_states()
  local out = size1()
  check(C.rover_learner_state_count(self:_h(), out))
  return tonumber(out[0])
end

--- Seed of the learning episodes (the creation seed, or the loaded file's), as
-- a uint64_t cdata: seeds go up to 2^64 - 1, beyond what a Lua number holds.
function Learner:seed()
  local out = u64_1()
  check(C.rover_learner_seed(self:_h(), out))
  return out[0]
end

--- A copy of the learner's abstraction, owned by the caller.
function Learner:abstraction()
  local pp = Abstraction._pptr()
  check(C.rover_learner_abstraction(self:_h(), pp))
  return Abstraction._wrap(pp[0])
end

local function run_c(h, episodes) return C.rover_learner_run(h, episodes) end
-- The C function calls back into Lua: it must not be called from JIT-compiled code.
jit.off(run_c)

--- Run more learning episodes.
-- opts.progress(done, total, mean_return, eval_mean) is called every
-- opts.every episodes (default episodes / 100) with opts.eval_episodes
-- evaluation episodes per report (default 0: eval_mean is NaN); returning
-- true stops the run. A stopped run raises the ROVER_E_CANCELLED error (Q
-- keeps every completed episode); an error raised inside progress stops the
-- run and is re-raised as it was. The FFI callback is freed before run returns.
function Learner:run(episodes, opts)
  local h = self:_h()
  episodes = u64(episodes, "episodes")
  opts = opts or {}
  if not opts.progress then
    check(run_c(h, episodes))
    return
  end
  local fn = opts.progress
  local failure
  local cb = ffi.cast("rover_progress_fn", function(done, total, mean_return, eval_mean, _)
    local ok, stop = pcall(fn, tonumber(done), tonumber(total), mean_return, eval_mean)
    if not ok then
      failure = stop
      return 1
    end
    return stop and 1 or 0
  end)
  local every = opts.every or math.max(1, math.floor(tonumber(episodes) / 100))
  local rc = C.rover_learner_set_progress(h, cb, every, opts.eval_episodes or 0, nil)
  if rc == 0 then
    rc = run_c(h, episodes)
    C.rover_learner_set_progress(h, nil, 0, 0, nil)
  end
  local err = rc ~= 0 and make_error(rc) or nil
  cb:free()
  if failure ~= nil then error(failure, 0) end
  if err then error(err, 2) end
end

--- Q as a Lua array: q[s + 1] = {leave, investigate}.
function Learner:q()
  local n = self:n_states()
  local buf = ffi.new("double[?]", 2 * n)
  check(C.rover_learner_q(self:_h(), buf, 2 * n))
  local t = {}
  for s = 1, n do t[s] = { buf[2 * s - 2], buf[2 * s - 1] } end
  return t
end

--- First visits per Q value, same layout as q().
function Learner:visits()
  local n = self:n_states()
  local buf = ffi.new("uint64_t[?]", 2 * n)
  check(C.rover_learner_visits(self:_h(), buf, 2 * n))
  local t = {}
  for s = 1, n do t[s] = { tonumber(buf[2 * s - 2]), tonumber(buf[2 * s - 1]) } end
  return t
end

--- The greedy (tabular) policy of the current Q.
function Learner:policy()
  local pp = Policy._pptr()
  check(C.rover_learner_policy(self:_h(), pp))
  return Policy._wrap(pp[0])
end

function Learner:save(path) check(C.rover_learner_save(self:_h(), path)) end

return M
