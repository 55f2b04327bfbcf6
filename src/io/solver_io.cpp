#include "io/solver_io.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "util/json.hpp"
#include "util/error.hpp"
#include "model/params.hpp"
#include "sim/simulator.hpp"

namespace rover::io {

namespace {

// Version 1: the base model; version 2: a model variant, with its fields and
// the arrival values per site type (docs/solver.md, "The solver-policy file").
constexpr std::uint64_t kSolverVersion = 1;
constexpr std::uint64_t kSolverVariantVersion = 2;
// Time and battery cells of a file's grid, at most.
constexpr long long kMaxGridCells = 1LL << 30;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

std::uint64_t fnv1a(const char *p, std::size_t n) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i < n; ++i) {
        h ^= static_cast<unsigned char>(p[i]);
        h *= 0x100000001b3ull;
    }
    return h;
}

// Runs of equal bytes as (value, LEB128 length): the greedy table is made
// of large regions of one action, so this keeps files far under the limit.
std::string rle_encode(const PolicyTable &v) {
    std::string out;
    for (std::size_t i = 0; i < v.size();) {
        std::size_t j = i;
        while (j < v.size() && v[j] == v[i]) ++j;
        out.push_back(static_cast<char>(v[i]));
        std::uint64_t run = j - i;
        do {
            unsigned char b = run & 0x7f;
            run >>= 7;
            if (run) b |= 0x80;
            out.push_back(static_cast<char>(b));
        } while (run);
        i = j;
    }
    return out;
}

PolicyTable rle_decode(const char *p, std::size_t n, std::size_t expect, unsigned max_value,
                        const std::string &origin) {
    PolicyTable out;
    out.reserve(expect);
    std::size_t i = 0;
    while (i < n) {
        const unsigned char value = static_cast<unsigned char>(p[i++]);
        if (value > max_value) fail(ROVER_E_PARSE, origin + ": the policy payload holds the value " + std::to_string(value) + ", above " + std::to_string(max_value));
        std::uint64_t run = 0;
        int shift = 0;
        for (;;) {
            if (i >= n || shift > 56) fail(ROVER_E_PARSE, origin + ": the policy payload is truncated or malformed");
            const unsigned char b = static_cast<unsigned char>(p[i++]);
            run |= static_cast<std::uint64_t>(b & 0x7f) << shift;
            shift += 7;
            if (!(b & 0x80)) break;
        }
        if (run == 0 || run > expect - out.size()) fail(ROVER_E_PARSE, origin + ": the policy payload has more entries than the grid");
        out.insert(out.end(), run, value);
    }
    if (out.size() != expect) {
        fail(ROVER_E_PARSE, origin + ": the policy payload has " + std::to_string(out.size()) + " entries; the grid has " + std::to_string(expect));
    }
    return out;
}

std::string origin_of(const std::string &path) { return "'" + path + "'"; }

// The decoded policy table of a file is refused above this many entries
// (4 GiB): a few bytes of runs could otherwise ask for any amount of memory.
// The default primitive grid's table has 34,560,000; the saver refuses
// the same sizes, so no file the library writes is refused by its loader.
constexpr std::uint64_t kMaxPolicyEntries = std::uint64_t{1} << 32;

// a * b, or false when the product does not fit 64 bits.
bool mul(std::uint64_t a, std::uint64_t b, std::uint64_t &out) { return !__builtin_mul_overflow(a, b, &out); }

// The cells of [0, length) in steps of `step` (the solver's rule: the last
// cell may be partial), or -1 when they exceed `most` (checked in floating
// point before any conversion to an integer).
long long cells_of(double length, double step, long long most) {
    const double n = std::ceil(length / step);
    if (!(n <= static_cast<double>(most) + 1.0)) return -1;
    long long c = std::max(1LL, static_cast<long long>(n));
    if (static_cast<double>(c - 1) * step >= length) --c;
    return c <= most ? c : -1;
}

// Every arrival value (and type value) a file holds is finite: the learners'
// potential and the greedy choice of a candidate read them.
template <class T>
void check_finite(const T *v, std::size_t n, const char *what, const std::string &origin,
                  rover_status status = ROVER_E_PARSE, const char *tail = "") {
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(v[i])) {
            fail(status, origin + ": " + what + "[" + std::to_string(i) + "] is not a finite number (" +
                             format_double(static_cast<double>(v[i])) + ")" + tail);
        }
    }
}

}  // namespace

void check_solution_fits(std::uint64_t cells, bool typed) {
    const std::uint64_t least = cells * (sizeof(double) + (typed ? 30 * sizeof(float) : 0));
    if (least > kMaxFileBytes) {
        fail(ROVER_E_LIMIT, "the policy file of this grid would take at least " + std::to_string(least / 1000000) +
                                " MB (" + std::to_string(least) + " bytes of values for " + std::to_string(cells) +
                                " cells), over the file size limit of " + std::to_string(kMaxFileBytes) +
                                " bytes: take coarser steps to save it");
    }
}

void save_solution(const Solution &s, const Model &m, const std::string &path) {
    static_assert(sizeof(double) == 8 && sizeof(float) == 4, "the payload stores IEEE doubles and floats");
    // A base model's file stays version 1, byte for byte.
    const bool variant = s.candidates != 1 || s.hidden || s.importance_correlation != 0.0;
    // Never a file that the loader refuses: finite values, a table within its limit.
    const std::string what = "the solver policy";
    if (!std::isfinite(s.upper)) fail(ROVER_E_INVALID_ARGUMENT, what + "'s upper bound is not finite; nothing was written");
    check_finite(s.arrival_value.data(), s.arrival_value.size(), "arrival_values", what, ROVER_E_INVALID_ARGUMENT,
                 "; nothing was written");
    check_finite(s.type_value.data(), s.type_value.size(), "type_values", what, ROVER_E_INVALID_ARGUMENT,
                 "; nothing was written");
    if (s.policy.size() > kMaxPolicyEntries) {
        fail(ROVER_E_LIMIT, what + "'s table has " + std::to_string(s.policy.size()) + " entries, over the limit of " +
                                std::to_string(kMaxPolicyEntries) + " that the loader accepts; nothing was written");
    }
    const std::string rle = rle_encode(s.policy);
    std::string values(s.arrival_value.size() * sizeof(double), '\0');
    // Little-endian on every platform this library is built for (x86-64, aarch64).
    std::memcpy(values.data(), s.arrival_value.data(), values.size());
    std::string types(s.type_value.size() * sizeof(float), '\0');
    if (!types.empty()) std::memcpy(types.data(), s.type_value.data(), types.size());
    const std::string payload = rle + values + types;
    ojson doc;
    doc["format"] = kSolverPolicyFormat;
    doc["version"] = variant ? kSolverVariantVersion : kSolverVersion;
    doc["model_fingerprint"] = fingerprint_hex(m.params.fingerprint());
    doc["actions"] = s.actions == ActionSet::primitive ? "primitive" : "macro";
    doc["grid"] = {{"time_step", s.grid.time_step},         {"battery_step", s.grid.battery_step},
                   {"time_cells", s.grid.time_cells},       {"battery_cells", s.grid.battery_cells},
                   {"storage_levels", s.grid.storage_levels}, {"locals", s.grid.locals}};
    if (variant) {
        doc["variant"] = {{"candidate_sites", s.candidates},
                          {"candidate_importance_correlation", s.importance_correlation},
                          {"hidden_difficulty", s.hidden ? 1 : 0},
                          {"difficulty_indication_accuracy", s.indication_accuracy},
                          {"belief_runs", s.belief_runs},
                          {"beliefs", s.beliefs}};
    }
    doc["upper"] = s.upper;
    doc["payload"] = {{"policy_rle_bytes", rle.size()},
                      {"arrival_values", s.arrival_value.size()}};
    if (variant) doc["payload"]["type_values"] = s.type_value.size();
    doc["payload"]["fnv1a64"] = fingerprint_hex(fnv1a(payload.data(), payload.size()));
    write_atomic(path, doc.dump() + "\n" + payload);
}

bool is_solution_file(const std::string &path) {
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    char buf[64] = {0};
    std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    const std::string head(buf, n), want = std::string("{\"format\":\"") + kSolverPolicyFormat + "\"";
    return head.compare(0, want.size(), want) == 0;
}

SolutionPtr load_solution(const Model &m, const std::string &path, LoadOptions opt, LoadReport &report) {
    const std::string origin = origin_of(path);
    const std::string text = read_file(path);
    const std::size_t nl = text.find('\n');
    if (nl == std::string::npos) fail(ROVER_E_PARSE, origin + ": no header line");
    Document parsed = parse(std::string_view(text).substr(0, nl), origin);
    const json &doc = parsed.root();
    if (!doc.is_object()) fail(ROVER_E_PARSE, origin + ": the header must be a JSON object");
    if (get_member(doc, "format", json::value_t::string, origin).get<std::string>() != kSolverPolicyFormat) {
        fail(ROVER_E_PARSE, origin + ": field \"format\" is not \"" + kSolverPolicyFormat + "\"");
    }
    const std::uint64_t v = get_uint(doc, "version", origin);
    if (v != kSolverVersion && v != kSolverVariantVersion) {
        fail(ROVER_E_PARSE, origin + ": format version " + std::to_string(v) + " is not supported (this library reads versions " +
                                std::to_string(kSolverVersion) + " and " + std::to_string(kSolverVariantVersion) + ")");
    }
    const bool variant = v == kSolverVariantVersion;
    const std::string actions = get_member(doc, "actions", json::value_t::string, origin).get<std::string>();
    if (actions != "primitive" && actions != "macro") fail(ROVER_E_PARSE, origin + ": \"actions\" must be \"primitive\" or \"macro\"");
    const bool prim = actions == "primitive";
    const json &g = get_member(doc, "grid", json::value_t::object, origin);
    auto solution = std::make_shared<Solution>();
    Solution &s = *solution;
    s.actions = prim ? ActionSet::primitive : ActionSet::macro;
    s.grid.time_step = get_number(g, "time_step", origin);
    s.grid.battery_step = get_number(g, "battery_step", origin);
    auto dim = [&](const char *key, std::uint64_t hi) {
        std::uint64_t x = get_uint(g, key, origin);
        if (x < 1 || x > hi) fail(ROVER_E_PARSE, origin + ": grid." + key + " = " + std::to_string(x) + " is outside [1, " + std::to_string(hi) + "]");
        return static_cast<int>(x);
    };
    s.grid.time_cells = dim("time_cells", kMaxGridCells);
    s.grid.battery_cells = dim("battery_cells", kMaxGridCells);
    s.grid.storage_levels = dim("storage_levels", 65);
    if (variant) {
        const json &w = get_member(doc, "variant", json::value_t::object, origin);
        auto whole = [&](const char *key, std::uint64_t lo, std::uint64_t hi) {
            const std::uint64_t x = get_uint(w, key, origin);
            if (x < lo || x > hi) {
                fail(ROVER_E_PARSE, origin + ": variant." + key + " = " + std::to_string(x) + " is outside [" + std::to_string(lo) +
                                        ", " + std::to_string(hi) + "]");
            }
            return static_cast<int>(x);
        };
        auto unit = [&](const char *key) {
            const double x = get_number(w, key, origin);
            if (!(x >= 0.0 && x <= 1.0)) fail(ROVER_E_PARSE, origin + ": variant." + key + " must be in [0, 1]");
            return x;
        };
        s.candidates = whole("candidate_sites", 1, kMaxCandidates);
        s.importance_correlation = unit("candidate_importance_correlation");
        s.hidden = whole("hidden_difficulty", 0, 1) == 1;
        s.indication_accuracy = unit("difficulty_indication_accuracy");
        s.belief_runs = whole("belief_runs", 0, 64);
        s.beliefs = whole("beliefs", 3, 3 * 64 + 3);
        if (s.hidden ? (s.belief_runs < 1 || s.beliefs != 3 * s.belief_runs + 3) : (s.belief_runs != 0 || s.beliefs != 3)) {
            fail(ROVER_E_PARSE, origin + ": variant.belief_runs and variant.beliefs do not match hidden_difficulty");
        }
        if (s.candidates == 1 && !s.hidden && s.importance_correlation == 0.0) {
            fail(ROVER_E_PARSE, origin + ": a version 2 file holds a model variant, and this one is the base model");
        }
    }
    // Local states per cell: primitive 60 per belief state; macro 10 per
    // arrival choice (3 difficulties or indications, and hidden 3 more with
    // the difficulty known).
    const int locals = prim ? 60 * s.beliefs : (s.hidden ? 60 : 30);
    s.grid.locals = dim("locals", 60 * (3 * 64 + 3));
    if (s.grid.locals != locals) fail(ROVER_E_PARSE, origin + ": grid.locals does not match the action set");
    if (!(std::isfinite(s.grid.time_step) && s.grid.time_step > 0 && std::isfinite(s.grid.battery_step) && s.grid.battery_step > 0)) {
        fail(ROVER_E_PARSE, origin + ": the grid steps must be positive and finite");
    }
    // The grid must be the one these steps give for this model (a step so
    // small that the count exceeds the limit fits no file).
    const double h = s.grid.time_step, a = s.grid.battery_step;
    const long long tc = cells_of(m.day_length, h, kMaxGridCells);
    const long long bc = cells_of(m.battery_capacity, a, kMaxGridCells);
    if (s.grid.time_cells != tc || s.grid.battery_cells != bc || s.grid.storage_levels != m.storage_capacity + 1) {
        fail(ROVER_E_MISMATCH, origin + ": the file's grid (" + std::to_string(s.grid.time_cells) + " x " +
                                   std::to_string(s.grid.battery_cells) + " x " + std::to_string(s.grid.storage_levels) +
                                   " cells) does not fit this model's day length, battery capacity and storage");
    }
    s.upper = get_number(doc, "upper", origin);
    const json &p = get_member(doc, "payload", json::value_t::object, origin);
    const std::uint64_t rle_bytes = get_uint(p, "policy_rle_bytes", origin);
    const std::uint64_t nvalues = get_uint(p, "arrival_values", origin);
    const std::uint64_t ntypes = variant ? get_uint(p, "type_values", origin) : 0;
    const std::string sum = get_member(p, "fnv1a64", json::value_t::string, origin).get<std::string>();
    const std::size_t payload = text.size() - nl - 1;
    // Every size from the header in checked arithmetic: a product that wraps
    // would otherwise pass the comparison with the payload's size.
    std::uint64_t cells = 0, entries = 0, type_cells = 0, value_bytes = 0, type_bytes = 0;
    const bool sized = mul(static_cast<std::uint64_t>(s.grid.time_cells), static_cast<std::uint64_t>(s.grid.battery_cells), cells) &&
                       mul(cells, static_cast<std::uint64_t>(s.grid.storage_levels), cells) &&
                       mul(cells, static_cast<std::uint64_t>(s.grid.locals), entries) && mul(cells, 30, type_cells) &&
                       mul(nvalues, sizeof(double), value_bytes) && mul(ntypes, sizeof(float), type_bytes);
    // The arrival values per type exist when the departure chooses among
    // candidates or depends on the site left (K > 1 or rho > 0).
    const bool typed = s.candidates > 1 || s.importance_correlation > 0.0;
    if (!sized || nvalues != cells || ntypes != (typed ? type_cells : 0) || rle_bytes > payload ||
        value_bytes > payload - rle_bytes || payload - rle_bytes - value_bytes != type_bytes) {
        fail(ROVER_E_PARSE, origin + ": the payload's size does not match its header");
    }
    if (entries > kMaxPolicyEntries) {
        fail(ROVER_E_LIMIT, origin + ": the policy table would have " + std::to_string(entries) + " entries, over the limit of " +
                                std::to_string(kMaxPolicyEntries));
    }
    const char *body = text.data() + nl + 1;
    if (fingerprint_hex(fnv1a(body, payload)) != sum) fail(ROVER_E_PARSE, origin + ": the payload's checksum does not match (the file is damaged)");
    s.arrival_value.resize(cells);
    std::memcpy(s.arrival_value.data(), body + rle_bytes, value_bytes);
    check_finite(s.arrival_value.data(), s.arrival_value.size(), "arrival_values", origin);
    s.type_value.resize(static_cast<std::size_t>(ntypes));
    if (ntypes) std::memcpy(s.type_value.data(), body + rle_bytes + value_bytes, type_bytes);
    check_finite(s.type_value.data(), s.type_value.size(), "type_values", origin);
    s.policy = rle_decode(body, rle_bytes, entries, prim ? 3u : 1u, origin);
    const std::string fp = get_member(doc, "model_fingerprint", json::value_t::string, origin).get<std::string>();
    const std::string mine = fingerprint_hex(m.params.fingerprint());
    std::uint64_t fpv = 0;
    std::sscanf(fp.c_str(), "%" SCNx64, &fpv);
    s.model_fingerprint = fpv;
    if (fp != mine) {
        std::string msg = origin + ": made for the model with fingerprint " + fp + ", but this model's is " + mine;
        if (!opt.allow_model_mismatch) fail(ROVER_E_MISMATCH, msg + " (allow it explicitly to load anyway)");
        report.warning = "warning: " + msg;
    }
    return solution;
}

}  // namespace rover::io
