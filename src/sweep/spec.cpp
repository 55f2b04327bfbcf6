// The sweep file: parsing with positions, cell enumeration, spec hash
// (docs/sweep.md, "Sweep file format").
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sweep.hpp"

namespace rover_sweep {

namespace fs = std::filesystem;

namespace {

// One JSON pointer step (RFC 6901 escapes).
std::string step(const std::string &pointer, const std::string &key) {
    std::string k;
    for (char c : key) {
        if (c == '~') k += "~0";
        else if (c == '/') k += "~1";
        else k += c;
    }
    return pointer + "/" + k;
}

std::string step(const std::string &pointer, std::size_t i) { return pointer + "/" + std::to_string(i); }

[[noreturn]] void fail(const std::string &source, const std::string &pointer, const std::string &what) {
    throw SpecError(source + ": at " + (pointer.empty() ? std::string("/") : pointer) + ": " + what);
}

// The current spec's file name, for the messages of the policy parsers
// (which the registry calls with the value and its pointer only).
thread_local const std::string *g_source = nullptr;

[[noreturn]] void fail_here(const std::string &pointer, const std::string &what) {
    fail(g_source ? *g_source : std::string("sweep file"), pointer, what);
}

std::string type_name(const json &v) { return v.type_name(); }

std::uint64_t get_uint(const json &v, const std::string &pointer, std::uint64_t lo, std::uint64_t hi,
                       const char *what) {
    std::uint64_t x = 0;
    if (v.is_number_unsigned()) {
        x = v.get<std::uint64_t>();
    } else if (v.is_number_integer()) {
        fail_here(pointer, std::string("expected ") + what + ", a whole number >= " + std::to_string(lo) + ", got " +
                               v.dump());
    } else if (v.is_number_float()) {
        double d = v.get<double>();
        // 1e6 is written as a float in JSON; accept it when it is whole.
        if (!(d >= 0 && d <= 1.8e19 && std::floor(d) == d)) {
            fail_here(pointer, std::string("expected ") + what + ", a whole number, got " + v.dump());
        }
        x = static_cast<std::uint64_t>(d);
    } else {
        fail_here(pointer, std::string("expected ") + what + " (a whole number), got " + type_name(v));
    }
    if (x < lo || x > hi) {
        fail_here(pointer, std::string(what) + " " + std::to_string(x) + " is out of range [" + std::to_string(lo) +
                               ", " + std::to_string(hi) + "]");
    }
    return x;
}

double get_real(const json &v, const std::string &pointer, const char *what) {
    if (!v.is_number()) fail_here(pointer, std::string("expected ") + what + " (a number), got " + type_name(v));
    double d = v.get<double>();
    if (!std::isfinite(d)) fail_here(pointer, std::string("expected a finite ") + what);
    return d;
}

std::string resolve(const std::string &base_dir, const std::string &path) {
    fs::path p(path);
    if (p.is_absolute() || base_dir.empty()) return path;
    return (fs::path(base_dir) / p).lexically_normal().string();
}

std::string read_file(const std::string &path, bool *ok) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (ok) *ok = false;
        return {};
    }
    std::ostringstream s;
    s << in.rdbuf();
    if (ok) *ok = static_cast<bool>(in) || in.eof();
    return s.str();
}

void parse_threshold(const json &v, const std::string &pointer, PolicySpec &out) {
    out.threshold = static_cast<int>(get_uint(v, pointer, 0, 10, "a threshold"));
    out.label = "threshold:" + std::to_string(out.threshold);
}

void parse_file(const json &v, const std::string &pointer, PolicySpec &out) {
    if (!v.is_string() || v.get<std::string>().empty()) fail_here(pointer, "expected a policy file name");
    out.path = v.get<std::string>();
    out.label = out.path;
}

void parse_learn(const json &v, const std::string &pointer, PolicySpec &out) {
    if (!v.is_object()) fail_here(pointer, "expected an object of learner settings, got " + type_name(v));
    LearnSpec &l = out.learn;
    bool have_episodes = false;
    for (auto it = v.begin(); it != v.end(); ++it) {
        const std::string p = step(pointer, it.key());
        const std::string &k = it.key();
        if (k == "episodes") {
            l.episodes = get_uint(*it, p, 1, ROVER_MAX_EPISODES, "a number of learning episodes");
            have_episodes = true;
        } else if (k == "alpha") {
            l.alpha = get_real(*it, p, "learning rate");
        } else if (k == "epsilon") {
            l.epsilon = get_real(*it, p, "exploration probability");
        } else if (k == "initial_q") {
            l.initial_q = get_real(*it, p, "initial Q value");
        } else if (k == "time_bins") {
            l.time_bins = static_cast<std::uint32_t>(get_uint(*it, p, 1, ROVER_MAX_BINS, "a bin count"));
        } else if (k == "battery_bins") {
            l.battery_bins = static_cast<std::uint32_t>(get_uint(*it, p, 1, ROVER_MAX_BINS, "a bin count"));
        } else if (k == "storage_bins") {
            l.storage_bins = static_cast<std::uint32_t>(get_uint(*it, p, 1, ROVER_MAX_BINS, "a bin count"));
        } else if (k == "difficulty_bins") {
            l.difficulty_bins = static_cast<std::uint32_t>(get_uint(*it, p, 1, 3, "a bin count"));
        } else {
            fail_here(p, "unknown learner setting '" + k +
                             "' (known: episodes, alpha, epsilon, initial_q, time_bins, battery_bins, storage_bins, "
                             "difficulty_bins)");
        }
    }
    if (!have_episodes) fail_here(pointer, "the learner settings need \"episodes\"");
    out.label = "learn:" + v.dump();
}

void parse_policy(const json &v, const std::string &pointer, PolicySpec &out) {
    out.given = v;
    if (v.is_string()) {
        const std::string s = v.get<std::string>();
        const std::string prefix = "threshold:";
        if (s.compare(0, prefix.size(), prefix) == 0) {
            out.kind = "threshold";
            const std::string k = s.substr(prefix.size());
            if (k.empty() || k.size() > 2 || k.find_first_not_of("0123456789") != std::string::npos || std::stoi(k) > 10) {
                fail_here(pointer, "expected threshold:K with K in 0..10, got '" + s + "'");
            }
            out.threshold = std::stoi(k);
            out.label = s;
            return;
        }
        out.kind = "file";
        parse_file(v, pointer, out);
        return;
    }
    if (!v.is_object()) {
        fail_here(pointer, "expected a policy: \"threshold:K\", a file name or an object {\"<kind>\": ...}, got " +
                               type_name(v));
    }
    if (v.size() != 1) {
        fail_here(pointer, "a policy object has exactly one member, its kind (got " + std::to_string(v.size()) + ")");
    }
    const std::string kind = v.begin().key();
    auto &kinds = policy_kinds();
    auto found = kinds.find(kind);
    if (found == kinds.end()) {
        std::string known;
        for (const auto &k : kinds) known += (known.empty() ? "" : ", ") + k.first;
        fail_here(step(pointer, kind), "unknown policy kind '" + kind + "' (known: " + known + ")");
    }
    out.kind = kind;
    found->second(v.begin().value(), step(pointer, kind), out);
}

const char *const kTopKeys[] = {"format", "version", "name", "model", "params", "policies", "seeds", "episodes"};

std::uint64_t fnv1a(std::uint64_t h, const std::string &bytes) {
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace

std::map<std::string, PolicyParser> &policy_kinds() {
    static std::map<std::string, PolicyParser> kinds = {
        {"threshold", parse_threshold},
        {"file", parse_file},
        {"learn", parse_learn},
    };
    return kinds;
}

Spec load_spec(const std::string &path, bool validate) {
    bool ok = true;
    std::string text = read_file(path, &ok);
    if (!ok) throw SpecError(path + ": cannot read the sweep file");
    std::string base = fs::path(path).parent_path().string();
    return parse_spec(text, path, base, validate);
}

Spec parse_spec(const std::string &text, const std::string &source, const std::string &base_dir, bool validate) {
    Spec spec;
    spec.source = source;
    spec.base_dir = base_dir;
    spec.text = text;
    g_source = &spec.source;
    struct Reset {
        ~Reset() { g_source = nullptr; }
    } reset;
    try {
        spec.doc = json::parse(text);
    } catch (const json::parse_error &e) {
        std::string what = e.what();
        // "[json.exception.parse_error.101] parse error at line 2, column 3: ..." -> from "line".
        auto at = what.find("at line");
        throw SpecError(source + ": not valid JSON at byte " + std::to_string(e.byte) +
                        (at == std::string::npos ? ": " + what : " (" + what.substr(at + 3) + ")"));
    }
    const json &d = spec.doc;
    if (!d.is_object()) fail(source, "", "expected a JSON object, got " + type_name(d));
    for (auto it = d.begin(); it != d.end(); ++it) {
        if (std::find(std::begin(kTopKeys), std::end(kTopKeys), it.key()) == std::end(kTopKeys)) {
            fail(source, step("", it.key()),
                 "unknown member '" + it.key() + "' (known: format, version, name, model, params, policies, seeds, episodes)");
        }
    }
    if (!d.contains("format") || d["format"] != "rover-mdp/sweep") {
        fail(source, "/format", "expected \"format\": \"rover-mdp/sweep\"");
    }
    if (!d.contains("version")) fail(source, "/version", "\"version\" is missing (this program reads version 1)");
    if (get_uint(d["version"], "/version", 0, UINT64_MAX, "a version") != 1) {
        fail(source, "/version", "version " + d["version"].dump() + " is not supported (this program reads version 1)");
    }
    if (d.contains("name")) {
        if (!d["name"].is_string()) fail(source, "/name", "expected a string, got " + type_name(d["name"]));
        spec.name = d["name"].get<std::string>();
    }
    if (d.contains("model")) {
        if (!d["model"].is_string() || d["model"].get<std::string>().empty()) {
            fail(source, "/model", "expected the name of a model parameter file");
        }
        spec.model_path = resolve(base_dir, d["model"].get<std::string>());
    }

    // params: known names, non-empty lists of distinct finite numbers.
    if (d.contains("params")) {
        const json &p = d["params"];
        if (!p.is_object()) fail(source, "/params", "expected an object of parameter names to lists, got " + type_name(p));
        std::set<std::string> known;
        for (std::size_t i = 0; i < rover_model_param_count(); ++i) {
            const char *name = nullptr;
            if (rover_model_param_info(i, &name, nullptr, nullptr, nullptr, nullptr) == ROVER_OK) known.insert(name);
        }
        for (auto it = p.begin(); it != p.end(); ++it) {
            const std::string ptr = step("/params", it.key());
            if (!known.count(it.key())) fail(source, ptr, "unknown model parameter '" + it.key() + "' (see 'rover-mdp params show')");
            if (!it->is_array() || it->empty()) fail(source, ptr, "expected a non-empty list of values");
            Param param;
            param.name = it.key();
            for (std::size_t i = 0; i < it->size(); ++i) {
                double v = get_real((*it)[i], step(ptr, i), "parameter value");
                for (std::size_t j = 0; j < param.values.size(); ++j) {
                    if (param.values[j] == v) fail(source, step(ptr, i), "value repeats " + step(ptr, j));
                }
                param.values.push_back(v);
                param.given.push_back((*it)[i]);
            }
            spec.params.push_back(std::move(param));
        }
    }

    if (!d.contains("policies")) fail(source, "/policies", "\"policies\" is missing");
    const json &pol = d["policies"];
    if (!pol.is_array() || pol.empty()) fail(source, "/policies", "expected a non-empty list of policies");
    for (std::size_t i = 0; i < pol.size(); ++i) {
        PolicySpec ps;
        parse_policy(pol[i], step("/policies", i), ps);
        if (ps.kind == "file") ps.path = resolve(base_dir, ps.path);
        spec.policies.push_back(std::move(ps));
    }

    if (!d.contains("seeds")) fail(source, "/seeds", "\"seeds\" is missing");
    const json &seeds = d["seeds"];
    if (!seeds.is_array() || seeds.empty()) fail(source, "/seeds", "expected a non-empty list of seeds");
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        std::uint64_t s = get_uint(seeds[i], step("/seeds", i), 0, UINT64_MAX, "a seed");
        for (std::size_t j = 0; j < spec.seeds.size(); ++j) {
            if (spec.seeds[j] == s) fail(source, step("/seeds", i), "seed repeats " + step("/seeds", j));
        }
        spec.seeds.push_back(s);
    }

    if (!d.contains("episodes")) fail(source, "/episodes", "\"episodes\" is missing");
    spec.episodes = get_uint(d["episodes"], "/episodes", 1, ROVER_MAX_EPISODES, "a number of episodes");

    // The product must fit the cell index.
    long double cells = static_cast<long double>(spec.policies.size()) * spec.seeds.size();
    for (const Param &p : spec.params) cells *= p.values.size();
    if (cells > static_cast<long double>(1ull << 53)) fail(source, "", "the grid has more than 2^53 cells");

    if (validate) {
        Model base = base_model(spec);
        // Every value alone on the base model: the position of a bad one.
        for (std::size_t k = 0; k < spec.params.size(); ++k) {
            const Param &p = spec.params[k];
            for (std::size_t i = 0; i < p.values.size(); ++i) {
                rover_model *m = nullptr;
                if (rover_model_clone(&m, base.get()) != ROVER_OK) throw SweepError(rover_last_error());
                Model mm(m);
                if (rover_model_set(m, p.name.c_str(), p.values[i]) != ROVER_OK) {
                    fail(source, step(step("/params", p.name), i), rover_last_error());
                }
            }
        }
        // Every combination (cheap: setting parameters only), up to a bound.
        if (spec.combo_count() <= 100000) {
            for (std::uint64_t c = 0; c < spec.combo_count(); ++c) {
                Cell cell = spec.cell(c * spec.policies.size() * spec.seeds.size());
                rover_model *m = nullptr;
                if (rover_model_clone(&m, base.get()) != ROVER_OK) throw SweepError(rover_last_error());
                Model mm(m);
                for (std::size_t k = 0; k < spec.params.size(); ++k) {
                    const Param &p = spec.params[k];
                    if (rover_model_set(m, p.name.c_str(), p.values[cell.value_index[k]]) != ROVER_OK) {
                        fail(source, "/params", "the combination " + spec.cell_identity(cell)["params"].dump() +
                                                    " is refused: " + rover_last_error());
                    }
                }
            }
        }
        for (std::size_t i = 0; i < spec.policies.size(); ++i) {
            const PolicySpec &ps = spec.policies[i];
            const std::string ptr = step("/policies", i);
            if (ps.kind == "file") {
                rover_policy *p = nullptr;
                rover_load_report report = ROVER_LOAD_REPORT_INIT;
                if (rover_policy_load_ext(&p, base.get(), ps.path.c_str(), ROVER_LOAD_ALLOW_MODEL_MISMATCH, &report) !=
                    ROVER_OK) {
                    fail(source, ptr, rover_last_error());
                }
                rover_policy_destroy(p);
            } else if (ps.kind == "learn") {
                rover_learner_options o = ROVER_LEARNER_OPTIONS_INIT;
                o.alpha = ps.learn.alpha;
                o.epsilon = ps.learn.epsilon;
                o.initial_q = ps.learn.initial_q;
                rover_abstraction *a = nullptr;
                if (rover_abstraction_create(&a, base.get(), ps.learn.time_bins, ps.learn.battery_bins,
                                             ps.learn.storage_bins, ps.learn.difficulty_bins) != ROVER_OK) {
                    fail(source, step(ptr, "learn"), rover_last_error());
                }
                o.abstraction = a;
                rover_learner *l = nullptr;
                int rc = rover_learner_create_ext(&l, base.get(), &o);
                std::string msg = rc == ROVER_OK ? "" : rover_last_error();
                rover_learner_destroy(l);
                rover_abstraction_destroy(a);
                if (rc != ROVER_OK) fail(source, step(ptr, "learn"), msg);
            }
        }
    }
    return spec;
}

std::uint64_t Spec::combo_count() const {
    std::uint64_t n = 1;
    for (const Param &p : params) n *= p.values.size();
    return n;
}

std::uint64_t Spec::cell_count() const { return combo_count() * policies.size() * seeds.size(); }

Cell Spec::cell(std::uint64_t index) const {
    Cell c;
    c.index = index;
    c.seed_index = static_cast<std::size_t>(index % seeds.size());
    std::uint64_t rest = index / seeds.size();
    c.policy = static_cast<std::size_t>(rest % policies.size());
    c.combo = rest / policies.size();
    c.seed = seeds[c.seed_index];
    c.value_index.assign(params.size(), 0);
    std::uint64_t combo = c.combo;
    for (std::size_t k = params.size(); k-- > 0;) {
        c.value_index[k] = static_cast<std::size_t>(combo % params[k].values.size());
        combo /= params[k].values.size();
    }
    return c;
}

double Spec::cost(const Cell &c) const {
    const PolicySpec &p = policies[c.policy];
    return static_cast<double>(episodes) + (p.kind == "learn" ? static_cast<double>(p.learn.episodes) : 0.0);
}

json Spec::cell_identity(const Cell &c) const {
    json j;
    j["cell"] = c.index;
    json ps = json::object();
    for (std::size_t k = 0; k < params.size(); ++k) ps[params[k].name] = params[k].given[c.value_index[k]];
    j["params"] = ps;
    j["policy"] = policies[c.policy].given;
    j["policy_index"] = c.policy;
    j["seed"] = c.seed;
    j["episodes"] = episodes;
    return j;
}

std::string spec_hash(const Spec &spec) {
    std::uint64_t h = 14695981039346656037ull;
    h = fnv1a(h, spec.doc.dump());
    std::vector<std::string> files;
    if (!spec.model_path.empty()) files.push_back(spec.model_path);
    for (const PolicySpec &p : spec.policies) {
        if (p.kind == "file") files.push_back(p.path);
    }
    for (const std::string &f : files) {
        bool ok = true;
        std::string bytes = read_file(f, &ok);
        h = fnv1a(h, std::string(1, '\0') + f + std::string(1, '\0') + (ok ? bytes : std::string("<unreadable>")));
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
    return buf;
}

std::uint64_t learn_seed(std::uint64_t s) {
    // An odd constant (2^64 / golden ratio): learning and evaluation streams
    // of one cell never coincide, and distinct cell seeds stay distinct.
    return s + 0x9E3779B97F4A7C15ull;
}

}  // namespace rover_sweep
