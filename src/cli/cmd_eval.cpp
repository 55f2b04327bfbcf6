// thresholds, evaluate, compare: Monte Carlo evaluation of policies.
#include <cmath>
#include <memory>

#include "commands.hpp"

namespace rover_cli {

namespace {

std::string params_label(const std::string &params) { return params.empty() ? "built-in defaults" : quoted(params); }

// --- thresholds -------------------------------------------------------------

struct ThresholdsOptions {
    std::string params;
    std::uint64_t seed = kDefaultSeed;
    std::uint64_t episodes = kDefaultEpisodes;
    std::uint32_t threads = 0;
    std::string format = "table";
};

int run_thresholds(const ThresholdsOptions &o) {
    const std::uint64_t seed = o.seed, episodes = o.episodes;
    const std::uint32_t threads = o.threads;
    const std::string &format = o.format;
    Model model = load_model(o.params);

    std::vector<rover_summary> results;
    int best = 0;
    ProgressMeter meter(strf("evaluating the thresholds 0..9 (%llu episodes each)", static_cast<unsigned long long>(episodes)),
                        10.0 * static_cast<double>(episodes), "episodes");
    for (int k = 0; k <= 9; ++k) {
        meter.update(static_cast<double>(k) * static_cast<double>(episodes));
        Policy p = make_threshold_policy(k);
        results.push_back(evaluate(model.get(), p.get(), episodes, seed + static_cast<std::uint64_t>(k), threads, &meter,
                                   static_cast<double>(k) * static_cast<double>(episodes)));
        if (results.back().mean > results[static_cast<std::size_t>(best)].mean) best = k;
    }
    meter.finish();

    Table table({{"threshold", "", "%9d"},
                 {"seed", "", "", kCsv | kJson},
                 {"episodes", "", "", kCsv},
                 {"mean", "", "%10.2f"},
                 {"sd", "", "%9.2f"},
                 {"se", "", "%8.3f"}});
    for (int k = 0; k <= 9; ++k) {
        const rover_summary &s = results[static_cast<std::size_t>(k)];
        table.row({k, seed + static_cast<std::uint64_t>(k), episodes, s.mean, s.sd, s.se}, k == best ? "  <- best" : "");
    }
    if (format == "json") {
        Record r;
        r.add("episodes", episodes)
            .add("seed", seed)
            .add("params", o.params.empty() ? Cell() : Cell(name(o.params)))
            .add("model_fingerprint", model_fingerprint_hex(model.get()))
            .add_json("results", table.json())
            .add("best_threshold", best);
        out_json(r.json());
    } else if (format == "csv") {
        out(table.csv());
    } else {
        outf("Threshold policies on the %s (fingerprint %s)\n", params_label(o.params).c_str(),
             model_fingerprint_hex(model.get()).c_str());
        outf("%llu episodes each; threshold k uses seed %llu + k\n\n", static_cast<unsigned long long>(episodes),
             static_cast<unsigned long long>(seed));
        out(table.text());
        outf("\nbest threshold: %d\n", best);
    }
    return kExitOk;
}

// --- evaluate ---------------------------------------------------------------

struct EvaluateOptions {
    std::string params;
    std::string policy;
    int threshold = -1;  // -1: not given
    std::uint64_t seed = kDefaultSeed;
    std::uint64_t episodes = kDefaultEpisodes;
    std::uint32_t threads = 0;
    std::string format = "table";
    bool allow_mismatch = false;
};

int run_evaluate(const EvaluateOptions &o) {
    const std::uint64_t seed = o.seed, episodes = o.episodes;
    const std::uint32_t threads = o.threads;
    const std::string &format = o.format;
    if (o.policy.empty() == (o.threshold < 0)) {
        throw UsageError("give exactly one of --policy FILE and --threshold K");
    }
    PolicySpec spec;
    if (o.threshold >= 0) {
        spec.is_threshold = true;
        spec.threshold = o.threshold;
        spec.text = "threshold:" + std::to_string(spec.threshold);
    } else if (o.policy.rfind("lookahead:", 0) == 0) {
        spec = parse_policy_spec("--policy", o.policy);
    } else {
        refuse_policy_spec_as_file("--policy", o.policy, "--threshold");
        spec.path = o.policy;
        spec.text = name(o.policy);
    }
    Model model = load_model(o.params);
    Policy policy = make_policy(model.get(), spec, o.allow_mismatch);
    rover_summary s{};
    {
        ProgressMeter meter("evaluating " + spec.text, static_cast<double>(episodes), "episodes");
        meter.update(0.0);
        s = evaluate(model.get(), policy.get(), episodes, seed, threads, &meter);
    }

    Record r;
    r.add("policy", spec.text)
        .add("episodes", episodes)
        .add("seed", seed)
        .add("mean", s.mean)
        .add("sd", s.sd)
        .add("se", s.se)
        .add("min", s.min)
        .add("max", s.max);
    if (format == "json") {
        out_json(r.json());
    } else if (format == "csv") {
        out(r.csv());
    } else {
        outf("policy:   %s\n", spec.text.c_str());
        outf("episodes: %llu (seed %llu, episodes 0..%llu)\n", static_cast<unsigned long long>(episodes),
             static_cast<unsigned long long>(seed), static_cast<unsigned long long>(episodes - 1));
        outf("mean:     %.3f\n", s.mean);
        outf("sd:       %.3f\n", s.sd);
        outf("se:       %.4f\n", s.se);
        outf("min/max:  %.3f / %.3f\n", s.min, s.max);
        if (episodes >= 2) {
            double lo = 0.0, hi = 0.0;
            check(rover_mean_ci(&s, 0.95, &lo, &hi), "cannot compute the confidence interval");
            outf("95%% CI:   [%.3f, %.3f]\n", lo, hi);
        }
    }
    return kExitOk;
}

// --- compare ----------------------------------------------------------------

struct CompareOptions {
    std::string params;
    std::string a;
    std::string b;
    std::uint64_t seed = kDefaultSeed;
    std::uint64_t episodes = 500;  // the paper's protocol
    std::uint32_t threads = 0;
    std::string format = "table";
    double confidence = library_compare_defaults().confidence;
    bool welch = false;
    bool paired = false;
    bool allow_mismatch = false;
};

int run_compare(const CompareOptions &o) {
    const std::uint64_t seed = o.seed, episodes = o.episodes;
    const std::uint32_t threads = o.threads;
    const std::string &format = o.format;
    PolicySpec sa = parse_policy_spec("--a", o.a), sb = parse_policy_spec("--b", o.b);
    Model model = load_model(o.params);
    Policy pa = make_policy(model.get(), sa, o.allow_mismatch);
    Policy pb = make_policy(model.get(), sb, o.allow_mismatch);
    if (o.welch && o.paired) throw UsageError("--welch and --paired are different tests: give one of them");
    rover_compare_options copts = library_compare_defaults();
    copts.kind = o.paired ? ROVER_TTEST_PAIRED : o.welch ? ROVER_TTEST_WELCH : ROVER_TTEST_STUDENT;
    copts.confidence = o.confidence;
    copts.seed = seed;
    copts.threads = threads;
    const char *test = o.paired ? "paired" : o.welch ? "welch" : "student";
    const char *test_name = o.paired ? "Paired" : o.welch ? "Welch" : "Student";
    // Paired: both policies on the same episodes (common random numbers).
    const std::uint64_t seed_b = o.paired ? seed : seed + 1;
    progress_line(strf("comparing (%llu episodes each)", static_cast<unsigned long long>(episodes)));
    // Student and Welch: A on seed, B on seed + 1, evaluated and tested in
    // steps so that a degenerate test still prints the summaries. Paired:
    // rover_compare_ext on common random numbers; if every difference is the
    // same, the summaries of those episodes are reported as degenerate.
    bool degenerate = false;
    rover_ttest_result r{};
    if (o.paired && rover_compare_ext(model.get(), pa.get(), pb.get(), episodes, &copts, &r) != ROVER_OK) {
        const std::string why = rover_last_error();
        if (why.find("every paired difference is the same") == std::string::npos) {
            throw RuntimeError("comparison failed: " + why);
        }
        degenerate = true;
        r = rover_ttest_result{};
        r.a = evaluate(model.get(), pa.get(), episodes, seed, threads);
        r.b = evaluate(model.get(), pb.get(), episodes, seed_b, threads);
        r.difference = r.a.mean - r.b.mean;
        r.t = std::nan("");
        r.df = static_cast<double>(episodes) - 1.0;
        r.p_value = r.difference == 0.0 ? 1.0 : 0.0;
        r.ci_low = r.ci_high = r.difference;
        r.confidence = copts.confidence;
    } else if (!o.paired) {
        const rover_summary ea = evaluate(model.get(), pa.get(), episodes, seed, threads);
        const rover_summary eb = evaluate(model.get(), pb.get(), episodes, seed_b, threads);
        r = ttest(ea, eb, copts.kind, copts.confidence, degenerate);
    }
    progress_done();

    if (format == "json") {
        auto side = [&](const PolicySpec &spec, const rover_summary &s, std::uint64_t sd) {
            return Record()
                .add("policy", spec.text)
                .add("seed", sd)
                .add("n", s.episodes)
                .add("mean", s.mean)
                .add("sd", s.sd)
                .add("se", s.se)
                .json();
        };
        Record j;
        j.add("episodes", episodes)
            .add("seed", seed)
            .add("test", test)
            .add_json("a", side(sa, r.a, seed))
            .add_json("b", side(sb, r.b, seed_b))
            .add("difference", r.difference)
            .add("t", r.t)
            .add("df", r.df)
            .add("p_value", r.p_value)
            .add_json("ci", Record().add("confidence", r.confidence).add("low", r.ci_low).add("high", r.ci_high).json());
        if (degenerate) j.add("note", kDegenerateNote);
        out_json(j.json());
    } else if (format == "csv") {
        out(Record()
                .add("a", sa.text)
                .add("b", sb.text)
                .add("test", test)
                .add("n_a", r.a.episodes)
                .add("mean_a", r.a.mean)
                .add("sd_a", r.a.sd)
                .add("n_b", r.b.episodes)
                .add("mean_b", r.b.mean)
                .add("sd_b", r.b.sd)
                .add("difference", r.difference)
                .add("t", r.t)
                .add("df", r.df)
                .add("p_value", r.p_value)
                .add("ci_low", r.ci_low)
                .add("ci_high", r.ci_high)
                .csv());
    } else {
        outf("A: %-28s mean %9.3f  sd %8.3f  n %llu  (seed %llu)\n", sa.text.c_str(), r.a.mean, r.a.sd,
             static_cast<unsigned long long>(r.a.episodes), static_cast<unsigned long long>(seed));
        outf("B: %-28s mean %9.3f  sd %8.3f  n %llu  (seed %llu)\n", sb.text.c_str(), r.b.mean, r.b.sd,
             static_cast<unsigned long long>(r.b.episodes), static_cast<unsigned long long>(seed_b));
        outf("difference A - B: %+.3f, %.0f%% CI [%+.3f, %+.3f]\n", r.difference, r.confidence * 100.0, r.ci_low,
             r.ci_high);
        outf("%s t = %.4f, df = %.1f, two-sided p = %.4g\n", test_name, r.t, r.df, r.p_value);
        if (degenerate) outf("note: %s\n", kDegenerateNote);
    }
    return kExitOk;
}

}  // namespace

void register_thresholds(CLI::App &app, Action &action) {
    auto o = std::make_shared<ThresholdsOptions>();
    CLI::App *sub = app.add_subcommand("thresholds", "Evaluate every threshold policy 0..9 (Table 2 of the paper)");
    add_params_option(sub, o->params);
    add_episodes_option(sub, o->episodes, "Episodes per threshold, 1 to " + std::to_string(ROVER_MAX_EPISODES));
    add_seed_option(sub, o->seed, "; threshold k uses seed + k");
    add_threads_option(sub, o->threads);
    add_format_option(sub, o->format, {"table", "csv", "json"});
    sub->callback([o, &action] { action = [o] { return run_thresholds(*o); }; });
}

void register_evaluate(CLI::App &app, Action &action) {
    auto o = std::make_shared<EvaluateOptions>();
    CLI::App *sub = app.add_subcommand("evaluate", "Evaluate one policy by Monte Carlo simulation");
    sub->add_option("--policy", o->policy, "Policy or learner file to evaluate, or lookahead:macro|primitive (the solver's lookahead policy)")->type_name("FILE")->check(NonEmptyFile);
    sub->add_option("--threshold", o->threshold, "Evaluate the threshold policy K (0..10) instead")
        ->type_name("K")
        ->transform(WholeNumber(0, 10));
    add_params_option(sub, o->params);
    add_episodes_option(sub, o->episodes, "Episodes, 1 to " + std::to_string(ROVER_MAX_EPISODES));
    add_seed_option(sub, o->seed, "; episode i uses the stream (seed, i)");
    add_threads_option(sub, o->threads);
    add_format_option(sub, o->format, {"table", "csv", "json"});
    add_allow_mismatch_flag(sub, o->allow_mismatch);
    sub->callback([o, &action] { action = [o] { return run_evaluate(*o); }; });
}

void register_compare(CLI::App &app, Action &action) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App *sub = app.add_subcommand("compare", "Compare two policies with a two-sample t-test");
    sub->add_option("--a", o->a, "Policy A: a policy or learner file, threshold:K or lookahead:macro|primitive")->type_name("POLICY")->required();
    sub->add_option("--b", o->b, "Policy B: a policy or learner file, threshold:K or lookahead:macro|primitive")->type_name("POLICY")->required();
    add_params_option(sub, o->params);
    add_episodes_option(sub, o->episodes,
                        "Episodes per policy, 2 to " + std::to_string(ROVER_MAX_EPISODES) + "; 500 is the paper's protocol",
                        2);
    add_seed_option(sub, o->seed, "; A uses seed, B uses seed + 1 (independent samples), or seed too with --paired");
    add_threads_option(sub, o->threads);
    sub->add_flag("--welch", o->welch, "Welch's unequal-variance t-test instead of Student's pooled test");
    sub->add_flag("--paired", o->paired,
                  "Both policies on the same episodes (common random numbers) and a paired t-test of the "
                  "per-episode differences");
    sub->add_option("--confidence", o->confidence,
                    "Confidence level of the interval of the difference, in (0, 1) (default: " + shown(o->confidence) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0, true, true));
    add_format_option(sub, o->format, {"table", "csv", "json"});
    add_allow_mismatch_flag(sub, o->allow_mismatch);
    sub->callback([o, &action] { action = [o] { return run_compare(*o); }; });
}

}  // namespace rover_cli
