// reproduce: the paper's experiments end to end, each figure beside the paper's.
//
// Seed plan (S = --seed, j = 0 .. N-1 the learning-seed index), so that every
// sample that enters a t-test is independent of the others:
//   threshold k, 500 episodes (paper protocol):  seed S + 1000 + k
//   threshold k, 100000 episodes (precise):      seed S + 2000 + k
//   learning run j (1,000,000 episodes):         seed S + j
//   learned policy j, 500 episodes:              seed S + 3000 + j
//   learned policy j, 100000 episodes:           seed S + 4000 + j
//   macro solver's greedy policy, 100000 ep.:    seed S + 5000
//   primitive solver's greedy policy, 100000 ep.: seed S + 6000
// N is at most 1000, so these streams never overlap (seeds wrap modulo 2^64).
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "commands.hpp"
#include "solver_handle.hpp"

namespace rover_cli {

namespace {

// --- the paper's figures (Bernstein et al. 2001, Table 2 and "Experimental Results") ---
constexpr double kPaperMean[10] = {132.8, 138.5, 143.3, 144.8, 144.5, 141.7, 130.4, 116.0, 99.8, 63.7};
constexpr double kPaperSd[10] = {31.8, 27.1, 29.0, 29.1, 26.2, 27.2, 27.3, 27.3, 29.1, 33.4};
constexpr int kPaperBestThreshold = 3;
constexpr double kPaperLearnedMean = 148.4;
constexpr double kPaperLearnedSd = 27.3;
constexpr double kPaperPValue = 0.023;
constexpr std::uint64_t kPaperEpisodes = 500;
constexpr std::uint64_t kPaperLearningEpisodes = 1000000;
constexpr double kPaperAlpha = 0.01;
constexpr double kPaperEpsilon = 0.3;
constexpr std::uint32_t kPaperTimeBins = 6;

// --- this command's protocol ---
constexpr std::uint64_t kPreciseEpisodes = 100000;
constexpr std::uint64_t kThreshold500Offset = 1000;
constexpr std::uint64_t kThresholdPreciseOffset = 2000;
constexpr std::uint64_t kLearned500Offset = 3000;
constexpr std::uint64_t kLearnedPreciseOffset = 4000;
constexpr std::uint64_t kMacroOffset = 5000;
constexpr std::uint64_t kPrimitiveOffset = 6000;
constexpr std::uint64_t kMaxLearningSeeds = 1000;
constexpr double kSignificance = 0.05;

struct ReproduceOptions {
    std::string params;
    std::uint64_t seed = kDefaultSeed;
    std::uint32_t threads = 0;
    std::string format = "table";
    std::uint64_t learning_seeds = 1;
    double alpha = library_learner_defaults().alpha;
    double epsilon = library_learner_defaults().epsilon;
};

struct SeedResult {
    std::uint64_t seed = 0;
    rover_summary paper{};    // 500 episodes
    rover_summary precise{};  // 100000 episodes
    rover_ttest_result test500{};      // Student, learned (500) vs best threshold of the 500 column (500)
    rover_ttest_result test_precise{}; // Welch, learned (100k) vs best threshold of the 100k column (100k)
    double difference = 0.0;           // precise learned mean - precise best threshold mean
    std::vector<int> thresholds;
};

// One action set solved at the solver's default grid, and its lower-bound
// policy (rover_solver_lower: the lookahead) simulated: the bracket
// [lower.mean, upper] on that set's optimum.
struct Optimum {
    const char *actions = "";
    double upper = 0.0;
    rover_summary lower{};
    std::uint64_t seed = 0;
    double seconds = 0.0;
};

// Against the optimum: both action sets at the library's default grid.
// A model the solver refuses (rover_solver_create) is reported, not fatal,
// so that the paper's part of the run is not lost.
struct OptimumSection {
    bool available = false;
    std::string why;  // when not available
    double time_step = 0.0, battery_step = 0.0;
    Optimum macro, primitive;
};

OptimumSection solve_optimum(const rover_model *model, std::uint64_t seed, std::uint32_t threads) {
    OptimumSection sec;
    rover_solver_options opts;
    check(rover_solver_options_init(&opts, ROVER_SOLVER_OPTIONS_VERSION), "cannot initialise the solver options");
    opts.threads = threads;
    sec.time_step = opts.time_step;
    sec.battery_step = opts.battery_step;
    const struct { Optimum *o; int actions; const char *name; std::uint64_t offset; } sets[2] = {
        {&sec.macro, ROVER_SOLVER_MACRO, "macro", kMacroOffset},
        {&sec.primitive, ROVER_SOLVER_PRIMITIVE, "primitive", kPrimitiveOffset}};
    for (const auto &set : sets) {
        opts.actions = set.actions;
        rover_solver *raw = nullptr;
        const int rc = rover_solver_create(&raw, model, &opts);
        if (rc == ROVER_E_INVALID_ARGUMENT || rc == ROVER_E_LIMIT) {
            sec.why = strf("the solver refuses this model (%s set): %s", set.name, rover_last_error());
            return sec;
        }
        check(rc, strf("cannot create the %s solver", set.name));
        Solver solver(raw);
        {
            ProgressMeter meter(strf("Against the optimum: solving the %s set", set.name), 1.0);
            check(rover_solver_run(solver.get(), progress_enabled() ? solver_progress : nullptr, &meter),
                  strf("the %s solve failed", set.name));
        }
        progress_line(strf("Against the optimum: the %s lookahead's value pass and its policy", set.name));
        Optimum &o = *set.o;
        o.actions = set.name;
        o.seed = seed + set.offset;
        check(rover_solver_upper(solver.get(), &o.upper), "cannot read the upper bound");
        check(rover_solver_stats(solver.get(), &o.seconds, nullptr), "cannot read the solver");
        check(rover_solver_lower(solver.get(), kPreciseEpisodes, o.seed, threads, &o.lower),
              "cannot simulate the solver's policy");
    }
    progress_done();
    sec.available = true;
    return sec;
}

// A share of the primitive upper bound; NaN (null, "n/a") when the bound is
// not positive (a reward-free model).
double share(double value, double upper) { return upper > 0 ? value / upper : std::nan(""); }

// Where a mean lies as a share of the (primitive) optimum, which lies in
// [lower mean, upper]: from value / upper to value / lower (the latter
// capped at 1 for the macro optimum, which is never above the primitive
// one); NaN when either end is not positive.
struct Interval {
    double lo, hi;
};
Interval share_of_optimum(double value, double upper, double lower, bool cap) {
    if (!(upper > 0) || !(lower > 0)) return {std::nan(""), std::nan("")};
    double hi = value / lower;
    if (cap && hi > 1.0) hi = 1.0;
    return {value / upper, hi};
}

int argmax_mean(const std::vector<rover_summary> &v) {
    int best = 0;
    for (std::size_t k = 1; k < v.size(); ++k) {
        if (v[k].mean > v[static_cast<std::size_t>(best)].mean) best = static_cast<int>(k);
    }
    return best;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string verdict_text(const std::vector<SeedResult> &seeds, int best_precise) {
    const std::string best = "best threshold " + std::to_string(best_precise);
    if (seeds.size() == 1) {
        const SeedResult &r = seeds.front();
        const bool significant = r.test_precise.p_value < kSignificance;
        if (r.difference > 0 && significant) {
            return strf("learned policy beats every threshold policy by %+.1f (%s)", r.difference, best.c_str());
        }
        if (r.difference < 0 && significant) {
            return strf("learned policy does not beat the threshold policies: %+.1f against the %s", r.difference,
                        best.c_str());
        }
        return strf("learned policy does not beat the threshold policies significantly: %+.1f against the %s "
                    "(p = %.2g at %llu episodes)",
                    r.difference, best.c_str(), r.test_precise.p_value,
                    static_cast<unsigned long long>(kPreciseEpisodes));
    }
    std::vector<double> d;
    std::size_t wins = 0;
    for (const SeedResult &r : seeds) {
        d.push_back(r.difference);
        if (r.difference > 0 && r.test_precise.p_value < kSignificance) ++wins;
    }
    const double med = median(d), mn = *std::min_element(d.begin(), d.end());
    const std::size_t n = seeds.size();
    if (wins == n) {
        return strf("learned policy beats every threshold policy by %+.1f (%s; median over %zu learning seeds, min %+.1f)",
                    med, best.c_str(), n, mn);
    }
    if (med > 0 && wins > 0) {
        return strf("learned policy beats every threshold policy in only %zu of %zu learning seeds: median %+.1f, "
                    "min %+.1f (%s)",
                    wins, n, med, mn, best.c_str());
    }
    return strf("learned policy does not beat the threshold policies: median %+.1f over %zu learning seeds, "
                "%zu of %zu significantly better (%s)",
                med, n, wins, n, best.c_str());
}

int run_reproduce(const ReproduceOptions &o) {
    const std::uint64_t seed = o.seed, nseeds = o.learning_seeds;
    const std::uint32_t threads = o.threads;
    const std::string &format = o.format;
    LearnSettings ls;
    ls.episodes = kPaperLearningEpisodes;
    ls.alpha = o.alpha;
    ls.epsilon = o.epsilon;
    ls.time_bins = kPaperTimeBins;
    ls.initial_q = 0.0;
    Model model = load_model(o.params);
    const double day_length = model_param(model.get(), "day_length");

    // Table 2, both columns.
    std::vector<rover_summary> t500, tprecise;
    ProgressMeter thresholds_meter("Table 2: evaluating the thresholds", 10.0, "thresholds");
    for (int k = 0; k <= 9; ++k) {
        thresholds_meter.update(k);
        Policy p = make_threshold_policy(k);
        const std::uint64_t uk = static_cast<std::uint64_t>(k);
        t500.push_back(evaluate(model.get(), p.get(), kPaperEpisodes, seed + kThreshold500Offset + uk, threads));
        tprecise.push_back(evaluate(model.get(), p.get(), kPreciseEpisodes, seed + kThresholdPreciseOffset + uk, threads));
    }
    thresholds_meter.finish();
    const int best500 = argmax_mean(t500), best_precise = argmax_mean(tprecise);

    // Learning, one run per seed.
    std::vector<std::uint64_t> learn_seeds_list;
    for (std::uint64_t j = 0; j < nseeds; ++j) learn_seeds_list.push_back(seed + j);
    std::vector<Learner> learners =
        learn_seeds(model.get(), ls, learn_seeds_list, worker_count(threads),
                    nseeds == 1 ? std::string("learning") : strf("learning (%llu seeds)", static_cast<unsigned long long>(nseeds)));

    std::vector<SeedResult> results;
    bool degenerate = false;
    ProgressMeter evaluating("evaluating the learned policies", static_cast<double>(nseeds), "seeds");
    for (std::uint64_t j = 0; j < nseeds; ++j) {
        evaluating.update(static_cast<double>(j));
        rover_policy *raw = nullptr;
        check(rover_learner_policy(learners[j].get(), &raw), "cannot extract the learned policy");
        Policy policy(raw);
        SeedResult r;
        r.seed = seed + j;
        r.paper = evaluate(model.get(), policy.get(), kPaperEpisodes, seed + kLearned500Offset + j, threads);
        r.precise = evaluate(model.get(), policy.get(), kPreciseEpisodes, seed + kLearnedPreciseOffset + j, threads);
        bool d500 = false, dprecise = false;
        r.test500 = ttest(r.paper, t500[static_cast<std::size_t>(best500)], ROVER_TTEST_STUDENT, 0.95, d500);
        r.test_precise = ttest(r.precise, tprecise[static_cast<std::size_t>(best_precise)], ROVER_TTEST_WELCH, 0.95,
                               dprecise);
        degenerate = degenerate || d500 || dprecise;
        r.difference = r.precise.mean - tprecise[static_cast<std::size_t>(best_precise)].mean;
        r.thresholds = policy_thresholds(policy.get());
        results.push_back(std::move(r));
    }
    progress_done();
    const SeedResult &first = results.front();
    const std::string verdict = verdict_text(results, best_precise);
    const OptimumSection optimum = solve_optimum(model.get(), seed, threads);
    const rover_summary &best_summary = tprecise[static_cast<std::size_t>(best_precise)];

    std::vector<double> diffs;
    std::size_t p_below = 0, p_below_better = 0;
    for (const SeedResult &r : results) {
        diffs.push_back(r.difference);
        if (r.test500.p_value < kSignificance) {
            ++p_below;
            if (r.test500.difference > 0) ++p_below_better;
        }
    }

    if (format == "json") {
        ojson j;
        j["library_version"] = rover_version_string();
        j["params"] = o.params.empty() ? ojson(nullptr) : ojson(name(o.params));
        j["model_fingerprint"] = model_fingerprint_hex(model.get());
        j["seed"] = seed;
        j["seed_plan"] = {{"threshold_paper_protocol", strf("seed + %llu + k", static_cast<unsigned long long>(kThreshold500Offset))},
                          {"threshold_precise", strf("seed + %llu + k", static_cast<unsigned long long>(kThresholdPreciseOffset))},
                          {"learning", "seed + j"},
                          {"learned_paper_protocol", strf("seed + %llu + j", static_cast<unsigned long long>(kLearned500Offset))},
                          {"learned_precise", strf("seed + %llu + j", static_cast<unsigned long long>(kLearnedPreciseOffset))}};
        ojson rows = ojson::array();
        for (int k = 0; k <= 9; ++k) {
            const std::size_t uk = static_cast<std::size_t>(k);
            ojson a = summary_json(t500[uk]);
            a["seed"] = seed + kThreshold500Offset + uk;
            ojson b = summary_json(tprecise[uk]);
            b["seed"] = seed + kThresholdPreciseOffset + uk;
            rows.push_back({{"threshold", k}, {"paper_protocol", a}, {"precise", b}});
        }
        j["thresholds"] = {{"results", rows}, {"best_threshold_paper_protocol", best500}, {"best_threshold_precise", best_precise}};
        j["learning"] = {{"episodes", ls.episodes}, {"alpha", ls.alpha},     {"epsilon", ls.epsilon},
                         {"initial_q", ls.initial_q}, {"time_bins", ls.time_bins}, {"states", ls.time_bins * ROVER_IMPORTANCE_LEVELS},
                         {"seed", first.seed}};
        ojson lp = summary_json(first.paper);
        lp["seed"] = seed + kLearned500Offset;
        ojson lq = summary_json(first.precise);
        lq["seed"] = seed + kLearnedPreciseOffset;
        j["learned"] = {{"paper_protocol", lp}, {"precise", lq}};
        j["p_value"] = first.test500.p_value;
        j["ttest"] = {{"test", "student"},
                      {"a", "learned"},
                      {"b", strf("threshold:%d", best500)},
                      {"episodes", kPaperEpisodes},
                      {"difference", first.test500.difference},
                      {"t", first.test500.t},
                      {"df", first.test500.df},
                      {"p_value", first.test500.p_value},
                      {"ci", {{"confidence", first.test500.confidence}, {"low", first.test500.ci_low}, {"high", first.test500.ci_high}}}};
        j["difference_precise"] = first.difference;
        j["p_value_precise"] = first.test_precise.p_value;
        j["thresholds_per_time_bin"] = first.thresholds;
        ojson table2 = ojson::array();
        for (int k = 0; k <= 9; ++k) table2.push_back({{"threshold", k}, {"mean", kPaperMean[k]}, {"sd", kPaperSd[k]}});
        j["paper"] = {{"episodes", kPaperEpisodes},
                      {"table2", table2},
                      {"best_threshold", kPaperBestThreshold},
                      {"learning_episodes", kPaperLearningEpisodes},
                      {"alpha", kPaperAlpha},
                      {"epsilon", kPaperEpsilon},
                      {"time_bins", kPaperTimeBins},
                      {"learned", {{"mean", kPaperLearnedMean}, {"sd", kPaperLearnedSd}, {"episodes", kPaperEpisodes}}},
                      {"p_value", kPaperPValue}};
        if (nseeds > 1) {
            ojson arr = ojson::array();
            for (const SeedResult &r : results) {
                arr.push_back({{"seed", r.seed},
                               {"learned_mean", r.precise.mean},
                               {"learned_se", r.precise.se},
                               {"learned_mean_paper_protocol", r.paper.mean},
                               {"difference", r.difference},
                               {"p_value", r.test500.p_value},
                               {"p_value_precise", r.test_precise.p_value},
                               {"thresholds_per_time_bin", r.thresholds}});
            }
            j["seeds"] = {{"count", nseeds},
                          {"results", arr},
                          {"median_difference", median(diffs)},
                          {"min_difference", *std::min_element(diffs.begin(), diffs.end())},
                          {"fraction_p_below_0_05", static_cast<double>(p_below) / static_cast<double>(nseeds)},
                          {"fraction_p_below_0_05_learned_better",
                           static_cast<double>(p_below_better) / static_cast<double>(nseeds)}};
        }
        ojson opt;
        if (!optimum.available) {
            opt["available"] = false;
            opt["reason"] = optimum.why;
        } else {
            const double ref = optimum.primitive.upper;
            const auto interval = [&](double v, bool cap) {
                const Interval iv = share_of_optimum(v, ref, optimum.primitive.lower.mean, cap);
                return std::isnan(iv.lo) ? ojson(nullptr) : ojson::array({iv.lo, iv.hi});
            };
            const auto entry = [&](const rover_summary &s, std::uint64_t sd) {
                ojson e = summary_json(s);
                e["seed"] = sd;
                const double f = share(s.mean, ref);
                e["fraction_of_primitive_upper"] = std::isnan(f) ? ojson(nullptr) : ojson(f);
                e["fraction_of_optimum"] = interval(s.mean, false);
                return e;
            };
            const auto bound = [&](const Optimum &x) {
                const double f = share(x.upper, ref);
                return ojson{{"lower", entry(x.lower, x.seed)},
                             {"upper", x.upper},
                             {"upper_fraction_of_primitive_upper", std::isnan(f) ? ojson(nullptr) : ojson(f)},
                             {"seconds", x.seconds}};
            };
            opt["available"] = true;
            opt["grid"] = {{"time_step", optimum.time_step}, {"battery_step", optimum.battery_step}};
            opt["episodes"] = kPreciseEpisodes;
            opt["best_threshold"] = entry(best_summary, seed + kThresholdPreciseOffset + static_cast<std::uint64_t>(best_precise));
            opt["best_threshold"]["threshold"] = best_precise;
            opt["learned"] = entry(first.precise, seed + kLearnedPreciseOffset);
            opt["macro"] = bound(optimum.macro);
            // The macro optimum lies in [its lower mean, its upper]: as a share
            // of the primitive optimum, from the one's lower over the other's
            // upper to the one's upper over the other's lower (at most 1).
            {
                const Interval a = share_of_optimum(optimum.macro.lower.mean, ref, optimum.primitive.lower.mean, true);
                const Interval b = share_of_optimum(optimum.macro.upper, ref, optimum.primitive.lower.mean, true);
                opt["macro"]["optimum_fraction_of_optimum"] =
                    std::isnan(a.lo) ? ojson(nullptr) : ojson::array({a.lo, b.hi});
            }
            opt["primitive"] = bound(optimum.primitive);
        }
        j["optimum"] = opt;
        j["verdict"] = verdict;
        if (degenerate) j["note"] = kDegenerateNote;
        out_json(j);
        return kExitOk;
    }

    // --- table ---
    const auto ull = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    outf("rover-mdp %s reproduce: Bernstein, Zilberstein, Washington & Bresina (2001)\n", rover_version_string());
    outf("model: %s (fingerprint %s)\n", o.params.empty() ? "built-in defaults" : quoted(o.params).c_str(),
         model_fingerprint_hex(model.get()).c_str());
    outf("seeds (--seed %llu): threshold k on seed %llu+k (500 episodes) and %llu+k (%llu episodes);\n", ull(seed),
         ull(seed + kThreshold500Offset), ull(seed + kThresholdPreciseOffset), ull(kPreciseEpisodes));
    outf("       learning on seed %llu%s; learned policy on seed %llu%s (500) and %llu%s (%llu)\n\n", ull(seed),
         nseeds > 1 ? "+j" : "", ull(seed + kLearned500Offset), nseeds > 1 ? "+j" : "", ull(seed + kLearnedPreciseOffset),
         nseeds > 1 ? "+j" : "", ull(kPreciseEpisodes));

    outf("Table 2: threshold policies\n");
    const auto centre = [](const std::string &t, std::size_t w) {
        std::size_t left = t.size() < w ? (w - t.size()) / 2 : 0;
        std::string c = std::string(left, ' ') + t;
        return c + std::string(c.size() < w ? w - c.size() : 0, ' ');
    };
    std::string groups = std::string(11, ' ') + centre("paper (500 ep.)", 17) + "   " + centre("500 episodes", 17) + "   " +
                         centre(strf("%llu episodes", ull(kPreciseEpisodes)), 26);
    while (!groups.empty() && groups.back() == ' ') groups.pop_back();
    out(groups + "\n");
    Table table2({{"threshold", "", "%9d"},
                  {"paper_mean", "mean", "%8.1f", kAll, "  "},
                  {"paper_sd", "sd", "%8.1f"},
                  {"mean_500", "mean", "%8.1f", kAll, "   "},
                  {"sd_500", "sd", "%8.1f"},
                  {"mean", "", "%8.2f", kAll, "   "},
                  {"sd", "", "%8.2f"},
                  {"se", "", "%8.3f"}});
    for (int k = 0; k <= 9; ++k) {
        const std::size_t uk = static_cast<std::size_t>(k);
        table2.row({k, kPaperMean[k], kPaperSd[k], t500[uk].mean, t500[uk].sd, tprecise[uk].mean, tprecise[uk].sd,
                    tprecise[uk].se});
    }
    out(table2.text(" "));
    outf("best       %8d %8s   %8d %8s   %8d\n\n", kPaperBestThreshold, "", best500, "", best_precise);

    outf("Monte Carlo learning: %llu episodes, alpha %g, epsilon %g, %u time bins x %d importance = %u abstract states\n",
         ull(ls.episodes), ls.alpha, ls.epsilon, ls.time_bins, ROVER_IMPORTANCE_LEVELS, ls.time_bins * ROVER_IMPORTANCE_LEVELS);
    outf("learned policy (learning seed %llu)  %8s %8s %8s\n", ull(first.seed), "mean", "sd", "se");
    outf("  paper, 500 episodes               %8.1f %8.1f\n", kPaperLearnedMean, kPaperLearnedSd);
    outf("  500 episodes                      %8.1f %8.1f %8.2f\n", first.paper.mean, first.paper.sd, first.paper.se);
    outf("  %-6llu episodes                   %8.2f %8.2f %8.3f\n", ull(kPreciseEpisodes), first.precise.mean,
         first.precise.sd, first.precise.se);
    outf("t-test (Student, 500 vs 500 episodes), learned vs threshold %d (best of the 500 column):\n", best500);
    outf("  difference %+.1f, t = %.3f, df = %.0f, p = %.3g   (paper: +3.6 vs threshold %d, p = %.3g)\n",
         first.test500.difference, first.test500.t, first.test500.df, first.test500.p_value, kPaperBestThreshold,
         kPaperPValue);
    outf("precise difference (%llu episodes): learned - threshold %d = %+.2f (Welch p = %.3g)\n", ull(kPreciseEpisodes),
         best_precise, first.difference, first.test_precise.p_value);
    outf("thresholds per time bin (bin 0 = start of the day, %.3g h each): %s\n", day_length / ls.time_bins,
         join(first.thresholds).c_str());
    outf("  (paper: the learned policies \"varied the threshold depending on the time remaining\")\n");

    if (nseeds > 1) {
        outf("\nLearning seeds (%llu): learned mean and difference against threshold %d at %llu episodes; p at 500 vs 500\n",
             ull(nseeds), best_precise, ull(kPreciseEpisodes));
        int w = 4;
        for (const SeedResult &r : results) w = std::max(w, static_cast<int>(std::to_string(r.seed).size()));
        Table seeds({{"seed", "", strf("%%%du", w)},
                     {"learned_mean", "learned mean", "%12.2f"},
                     {"difference", "", "%+11.2f"},
                     {"p_500", "p (500)", "%9.3g"},
                     {"thresholds", "thresholds per time bin", "%s"}});
        for (const SeedResult &r : results) {
            seeds.row({ull(r.seed), r.precise.mean, r.difference, r.test500.p_value, join(r.thresholds)});
        }
        out(seeds.text());
        outf("median difference %+.2f, min %+.2f; p < 0.05 in %zu of %llu seeds (%.0f%%), with the learned policy "
             "better in %zu of them\n",
             median(diffs), *std::min_element(diffs.begin(), diffs.end()), p_below, ull(nseeds),
             100.0 * static_cast<double>(p_below) / static_cast<double>(nseeds), p_below_better);
    }
    outf("\nAgainst the optimum (solver, docs/solver.md)\n");
    if (!optimum.available) {
        outf("not available: %s\n", optimum.why.c_str());
    } else {
        const double ref = optimum.primitive.upper;
        const auto pct = [&](double v) {
            const double f = share(v, ref);
            return std::isnan(f) ? std::string("n/a") : strf("%.1f%%", 100.0 * f);
        };
        const auto of_optimum = [&](double lo_value, double hi_value, bool cap) {
            const Interval a = share_of_optimum(lo_value, ref, optimum.primitive.lower.mean, cap);
            const Interval b = share_of_optimum(hi_value, ref, optimum.primitive.lower.mean, cap);
            return std::isnan(a.lo) ? std::string("n/a") : strf("%.1f to %.1f%%", 100.0 * a.lo, 100.0 * b.hi);
        };
        outf("default grid %g h x %g Ah; %llu episodes per mean; the optimum is the primitive one, in [its lower "
             "bound, its upper bound]\n",
             optimum.time_step, optimum.battery_step, ull(kPreciseEpisodes));
        Table table({{"policy", "", "%-44s"}, {"mean", "", "%8.2f"}, {"se", "", "%7.3f"}, {"of the optimum", "", "%16s"},
                     {"seed", "", "%u"}});
        const auto row = [&](const std::string &label, const rover_summary &s, std::uint64_t sd) {
            table.row({label, s.mean, s.se, of_optimum(s.mean, s.mean, false), sd});
        };
        row(strf("best threshold policy (threshold %d)", best_precise), best_summary,
            seed + kThresholdPreciseOffset + static_cast<std::uint64_t>(best_precise));
        row(strf("learned policy (learning seed %llu)", ull(first.seed)), first.precise, seed + kLearnedPreciseOffset);
        row("macro optimum, lower bound (lookahead policy)", optimum.macro.lower, optimum.macro.seed);
        row("primitive optimum, lower bound (lookahead)", optimum.primitive.lower, optimum.primitive.seed);
        out(table.text());
        outf("the macro optimum lies in [%.3f, %.3f]: %s of the optimum\n", optimum.macro.lower.mean,
             optimum.macro.upper, of_optimum(optimum.macro.lower.mean, optimum.macro.upper, true).c_str());
        outf("upper bounds: macro %.3f (%s of the primitive upper bound), primitive %.3f; solves %.1f s + %.1f s\n",
             optimum.macro.upper, pct(optimum.macro.upper).c_str(), optimum.primitive.upper, optimum.macro.seconds,
             optimum.primitive.seconds);
    }
    if (degenerate) outf("\nnote: %s\n", kDegenerateNote);
    outf("\nverdict: %s\n", verdict.c_str());
    return kExitOk;
}

}  // namespace

void register_reproduce(CLI::App &app, Action &action) {
    auto o = std::make_shared<ReproduceOptions>();
    CLI::App *sub = app.add_subcommand("reproduce", "Run the paper's experiments end to end, each figure beside the paper's");
    add_params_option(sub, o->params);
    add_seed_option(sub, o->seed, "; see docs/cli.md for the seed of each part");
    sub->add_option("--learning-seeds", o->learning_seeds,
                    "Repeat the learning for N seeds (seed, seed+1, ...), 1 to " + std::to_string(kMaxLearningSeeds) +
                        " (default: " + shown(o->learning_seeds) + ")")
        ->type_name("N")
        ->transform(WholeNumber(1, kMaxLearningSeeds));
    sub->add_option("--alpha", o->alpha, "Learning rate, in (0, 1] (default: " + shown(o->alpha) + ", the paper's)")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0, true, false));
    sub->add_option("--epsilon", o->epsilon,
                    "Exploration probability, in [0, 1] (default: " + shown(o->epsilon) + ", the paper's)")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0));
    add_threads_option(sub, o->threads);
    add_format_option(sub, o->format, {"table", "json"});
    sub->callback([o, &action] { action = [o] { return run_reproduce(*o); }; });
}

}  // namespace rover_cli
