// benchmark: a policy scored on the reserved evaluation episodes
// (rover-mdp/benchmark.h) and normalised between the reference file's
// zero (the best threshold policy) and the optimum's certified bracket
// (docs/benchmark.md).
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <memory>

#include "commands.hpp"

namespace rover_cli {

namespace {

struct BenchmarkOptions {
    std::string policy;
    std::uint64_t episodes = 100000;
    std::uint32_t threads = 0;
    std::string reference;
    bool raw = false;
    std::string format = "table";
    bool allow_mismatch = false;
};

// The reference figures of one action set, read from the reference file.
struct Reference {
    std::string file;
    ojson doc;
    double zero = 0.0, lower = 0.0, upper = 0.0;
};

// --reference, else $ROVER_MDP_BENCHMARK_REFERENCE (a build tree's test
// runs set it), else the installed copy.
std::string reference_path(const std::string &given) {
    if (!given.empty()) return given;
    const char *env = std::getenv("ROVER_MDP_BENCHMARK_REFERENCE");
    if (env && *env) return env;
    return ROVER_CLI_BENCHMARK_REFERENCE;
}

double number_at(const ojson &doc, const ojson::json_pointer &where, const std::string &file) {
    if (!doc.contains(where) || !doc.at(where).is_number()) {
        throw RuntimeError("the benchmark reference " + quoted(file) + " has no number at " + where.to_string() +
                           "; regenerate it with scripts/benchmark_reference.sh");
    }
    return doc.at(where).get<double>();
}

Reference load_reference(const std::string &path, const char *action_set, const std::string &fingerprint) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw RuntimeError("cannot read the benchmark reference " + quoted(path) +
                           ": give --reference FILE, set ROVER_MDP_BENCHMARK_REFERENCE, or --raw for no normalised score");
    }
    Reference r;
    r.file = path;
    r.doc = ojson::parse(in, nullptr, false);
    if (r.doc.is_discarded() || !r.doc.is_object() || r.doc.value("format", "") != "rover-mdp-benchmark-reference") {
        throw RuntimeError("the benchmark reference " + quoted(path) + " is not a rover-mdp-benchmark-reference JSON file");
    }
    if (r.doc.value("version", 0) != 1) {
        throw RuntimeError("the benchmark reference " + quoted(path) + " has a version this command does not read (it reads 1)");
    }
    if (r.doc.value("model_fingerprint", "") != fingerprint) {
        throw RuntimeError("the benchmark reference " + quoted(path) + " was made for another model (fingerprint " +
                           sanitized(r.doc.value("model_fingerprint", "?")) + ", the default model's is " + fingerprint + ")");
    }
    const std::string set = action_set;
    r.zero = number_at(r.doc, ojson::json_pointer("/zero/mean"), path);
    r.lower = number_at(r.doc, ojson::json_pointer("/optimum/" + set + "/lower"), path);
    r.upper = number_at(r.doc, ojson::json_pointer("/optimum/" + set + "/upper"), path);
    if (!(r.zero < r.lower && r.lower <= r.upper)) {
        throw RuntimeError("the benchmark reference " + quoted(path) + " does not have zero < lower <= upper for " + set);
    }
    return r;
}

// 100 (mean - zero) / (V* - zero) over V* in [lower, upper]: the interval
// of the normalised score that the optimum's bracket leaves open.
std::pair<double, double> score_interval(double mean, const Reference &r) {
    const double a = 100.0 * (mean - r.zero) / (r.upper - r.zero);
    const double b = 100.0 * (mean - r.zero) / (r.lower - r.zero);
    return {std::min(a, b), std::max(a, b)};
}

int run_benchmark(const BenchmarkOptions &o) {
    if (o.raw && !o.reference.empty()) throw UsageError("--raw reads no reference: drop --reference or --raw");
    if (o.episodes % ROVER_BENCHMARK_STREAMS != 0) {
        throw UsageError("--episodes: " + std::to_string(o.episodes) + " is not a multiple of " +
                         std::to_string(ROVER_BENCHMARK_STREAMS) + " (every reserved stream runs as many episodes); try " +
                         std::to_string((o.episodes / ROVER_BENCHMARK_STREAMS + 1) * ROVER_BENCHMARK_STREAMS));
    }
    const PolicySpec spec = parse_policy_spec("--policy", o.policy);
    Model model = load_model("");
    Policy policy = make_policy(model.get(), spec, o.allow_mismatch);
    int set = ROVER_SOLVER_MACRO;
    check(rover_policy_action_set(policy.get(), &set), "cannot read the policy's action set");
    const char *action_set = set == ROVER_SOLVER_PRIMITIVE ? "primitive" : "macro";
    const std::string fingerprint = model_fingerprint_hex(model.get());
    std::unique_ptr<Reference> ref;
    if (!o.raw) ref = std::make_unique<Reference>(load_reference(reference_path(o.reference), action_set, fingerprint));

    progress_line(strf("benchmarking %s (%llu episodes)", spec.text.c_str(), static_cast<unsigned long long>(o.episodes)));
    rover_summary s{};
    check(rover_benchmark_evaluate(model.get(), policy.get(), o.episodes, o.threads, &s, nullptr, 0),
          "benchmark evaluation failed");
    progress_done();
    double lo = s.mean, hi = s.mean;
    if (s.episodes >= 2) check(rover_mean_ci(&s, 0.95, &lo, &hi), "cannot compute the confidence interval");

    Record r;
    r.add("policy", spec.text)
        .add("action_set", action_set)
        .add("episodes", o.episodes)
        .add("first_seed", static_cast<unsigned long long>(ROVER_BENCHMARK_SEED))
        .add("streams", ROVER_BENCHMARK_STREAMS)
        .add("mean", s.mean)
        .add("sd", s.sd)
        .add("se", s.se)
        .add("ci95_low", lo)
        .add("ci95_high", hi);
    std::pair<double, double> score{0.0, 0.0};
    if (ref) {
        score = score_interval(s.mean, *ref);
        r.add("score_low", score.first)
            .add("score_high", score.second)
            .add("zero", ref->zero)
            .add("optimum_lower", ref->lower)
            .add("optimum_upper", ref->upper)
            .add("reference", name(ref->file));
    }
    if (o.format == "json") {
        out_json(r.json());
    } else if (o.format == "csv") {
        out(r.csv());
    } else {
        outf("policy:     %s (%s actions)\n", spec.text.c_str(), action_set);
        outf("episodes:   %llu on the reserved seeds %llu + 0..%u (docs/benchmark.md)\n",
             static_cast<unsigned long long>(o.episodes), static_cast<unsigned long long>(ROVER_BENCHMARK_SEED),
             ROVER_BENCHMARK_STREAMS - 1);
        outf("mean:       %.3f (se %.4f, sd %.3f)\n", s.mean, s.se, s.sd);
        outf("95%% CI:     [%.3f, %.3f]\n", lo, hi);
        if (ref) {
            outf("score:      %.1f to %.1f (0 = best threshold policy, %.3f; 100 = the optimum, in [%.3f, %.3f])\n",
                 score.first, score.second, ref->zero, ref->lower, ref->upper);
            outf("reference:  %s\n", name(ref->file).c_str());
        }
    }
    return kExitOk;
}

}  // namespace

void register_benchmark(CLI::App &app, Action &action) {
    auto o = std::make_shared<BenchmarkOptions>();
    CLI::App *sub = app.add_subcommand(
        "benchmark", "Score a policy on the reserved evaluation episodes, normalised between the best threshold policy and the optimum");
    sub->add_option("--policy", o->policy, "The policy: threshold:K, or a policy, learner or solver-policy file")
        ->type_name("POLICY")
        ->required();
    add_episodes_option(sub, o->episodes,
                        "Episodes, a multiple of " + std::to_string(ROVER_BENCHMARK_STREAMS));
    add_threads_option(sub, o->threads);
    sub->add_option("--reference", o->reference,
                    "The reference figures (default: $ROVER_MDP_BENCHMARK_REFERENCE, else the installed " +
                        std::string(ROVER_CLI_BENCHMARK_REFERENCE) + ")")
        ->type_name("FILE");
    sub->add_flag("--raw", o->raw, "No normalised score: read no reference file (scripts/benchmark_reference.sh uses it)");
    add_format_option(sub, o->format, {"table", "csv", "json"});
    add_allow_mismatch_flag(sub, o->allow_mismatch);
    sub->callback([o, &action] { action = [o] { return run_benchmark(*o); }; });
}

}  // namespace rover_cli
