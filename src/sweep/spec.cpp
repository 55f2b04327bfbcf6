// The sweep file: parsing with positions, cell enumeration, spec hash
// (docs/sweep.md, "Sweep file format").
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cerrno>

#include "sweep.hpp"

#include "../util/json_reader.hpp"
#include "kinds.hpp"
#include "parse.hpp"

namespace rover_sweep {

namespace fs = std::filesystem;
using namespace parse;

namespace parse {

std::string resolve(const std::string &base_dir, const std::string &path) {
    fs::path p(path);
    if (p.is_absolute() || base_dir.empty()) return path;
    return (fs::path(base_dir) / p).lexically_normal().string();
}

}  // namespace parse

namespace {

// FNV-1a 64 of a file's bytes, read in blocks (a policy file may be large);
// an unreadable file, or one past 4 GiB (a device), hashes as a marker.
std::uint64_t fnv1a(std::uint64_t h, const std::string &bytes);

std::uint64_t hash_file(std::uint64_t h, const std::string &path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    struct stat st;
    if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        if (fd >= 0) ::close(fd);
        return fnv1a(h, "<unreadable>");
    }
    std::string buf(65536, '\0');
    std::uint64_t total = 0;
    for (;;) {
        ssize_t n = ::read(fd, &buf[0], buf.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        total += static_cast<std::uint64_t>(n);
        if (total > (4ull << 30)) {
            h = fnv1a(h, "<too large>");
            break;
        }
        h = fnv1a(h, buf.substr(0, static_cast<std::size_t>(n)));
    }
    ::close(fd);
    return h;
}

const char *const kTopKeys[] = {"format", "version", "name", "model", "params", "policies", "seeds", "episodes"};

}  // namespace

const json &Spec::root() const { return doc->root(); }

namespace {

std::uint64_t fnv1a(std::uint64_t h, const std::string &bytes) {
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace

Spec load_spec(const std::string &path, bool validate) {
    std::string text;
    try {
        text = rover::util::read_json_file(path, kMaxSpecBytes, "the sweep file");
    } catch (const rover::util::JsonError &e) {
        throw SpecError(e.what());
    }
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
    // The one reader of the project (depth, duplicate keys, size and shape
    // limits), so that a hostile file costs no more here than anywhere else.
    try {
        spec.doc = std::make_shared<rover::util::JsonDocument<json>>(
            rover::util::read_json<json>(text, source, kMaxSpecBytes));
    } catch (const rover::util::JsonError &e) {
        if (e.problem != rover::util::JsonProblem::invalid) throw SpecError(e.what());
        // "parse error at line 2, column 3: ..." -> from "line".
        const std::string &what = e.detail;
        auto at = what.find("at line");
        throw SpecError(source + ": not valid JSON at byte " + std::to_string(e.byte) +
                        (at == std::string::npos ? ": " + what : " (" + what.substr(at + 3) + ")"));
    }
    const json &d = spec.root();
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
            std::map<double, std::size_t> first;  // value -> its first index (0 and -0 are one value)
            for (std::size_t i = 0; i < it->size(); ++i) {
                double v = get_real((*it)[i], step(ptr, i), "parameter value");
                auto [at, fresh] = first.emplace(v == 0 ? 0.0 : v, i);
                if (!fresh) fail(source, step(ptr, i), "value repeats " + step(ptr, at->second));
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
        resolve_paths(ps, base_dir);
        spec.policies.push_back(std::move(ps));
    }

    if (!d.contains("seeds")) fail(source, "/seeds", "\"seeds\" is missing");
    const json &seeds = d["seeds"];
    if (!seeds.is_array() || seeds.empty()) fail(source, "/seeds", "expected a non-empty list of seeds");
    std::map<std::uint64_t, std::size_t> first_seed;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        std::uint64_t s = get_uint(seeds[i], step("/seeds", i), 0, UINT64_MAX, "a seed");
        auto [at, fresh] = first_seed.emplace(s, i);
        if (!fresh) fail(source, step("/seeds", i), "seed repeats " + step("/seeds", at->second));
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
            validate_policy(spec.policies[i], base.get(), source, step("/policies", i));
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
    double cost = static_cast<double>(episodes);
    if (p.kind == "learn") {
        cost += static_cast<double>(p.learn.episodes);
        if (!p.learn.warm_start_policy.empty()) cost += static_cast<double>(p.learn.warm_start_episodes);
        if (p.learn.shaping_solver) cost += kSolveCost;
    } else if (p.kind == "solve") {
        cost += kSolveCost;
    }
    return cost;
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
    h = fnv1a(h, spec.root().dump());
    std::vector<std::string> files;
    if (!spec.model_path.empty()) files.push_back(spec.model_path);
    for (const PolicySpec &p : spec.policies) {
        if (p.kind == "file") files.push_back(p.path);
        const LearnSpec &l = p.learn;
        for (const std::string *f : {&l.warm_start, &l.warm_start_policy, &l.potential}) {
            if (!f->empty() && f->compare(0, 10, "threshold:") != 0) files.push_back(*f);
        }
    }
    for (const std::string &f : files) {
        h = fnv1a(h, std::string(1, '\0') + f + std::string(1, '\0'));
        h = hash_file(h, f);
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
