// `rover-mdp calibrate`: fits the model's free parameters to the paper's
// Table 2 by Nelder-Mead on a fixed set of common random numbers, so that
// the search is deterministic: the same start, seed and budget give the same
// fit on every machine. Uses only the public C API.
#include "calibrate.hpp"
#include "common.hpp"
#include "output.hpp"

#include <rover-mdp/rover.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <unistd.h>
#include <string>
#include <vector>

namespace rover_cli {

namespace {

// The paper's Table 2: mean and standard deviation of each threshold policy.
constexpr std::array<double, 10> kPaperMean = {132.8, 138.5, 143.3, 144.8, 144.5, 141.7, 130.4, 116.0, 99.8, 63.7};
constexpr std::array<double, 10> kPaperSd = {31.8, 27.1, 29.0, 29.1, 26.2, 27.2, 27.3, 27.3, 29.1, 33.4};

// A free variable of the search: one parameter, or a pseudo-parameter of the
// reward table f ("reward_scale" scales it as it is; "reward_per_picture" and
// "reward_spectrometer" set the additive table f(p, g) = p a + g b).
struct Free {
    const char *name;  // parameter name, or "reward_scale"
    bool probability;  // searched on the logit scale, else on the log scale
};

// The parameters the search moves by default. The rest (day length, battery
// capacity, storage, the easy sites' success probability, wait time, the
// start site, ...) are design choices stated in docs/model.md and held fixed.
const std::vector<Free> kDefaultFree = {
    {"reward_per_picture", false},
    {"reward_spectrometer", false},
    {"traverse_time_min", false},
    {"traverse_time_max", false},
    {"traverse_energy_rate", false},
    {"picture_time_min", false},
    {"picture_time_max", false},
    {"picture_energy", false},
    {"picture_storage_probability", true},
    {"spectrometer_time_min", false},
    {"spectrometer_time_max", false},
    {"spectrometer_energy", false},
    {"spectrometer_success_hard", true},
    {"spectrometer_success_medium", true},
    {"wait_recharge_rate", false},
    {"battery_initial", false},
};

bool is_probability(const std::string &name) {
    return name == "picture_storage_probability" || name.rfind("spectrometer_success_", 0) == 0;
}

const char *const kRewardNames[] = {"reward_pictures0_spectrometer0", "reward_pictures1_spectrometer0",
                                    "reward_pictures2_spectrometer0", "reward_pictures0_spectrometer1",
                                    "reward_pictures1_spectrometer1", "reward_pictures2_spectrometer1"};

struct ModelDeleter {
    void operator()(rover_model *m) const { rover_model_destroy(m); }
};
using ModelPtr = std::unique_ptr<rover_model, ModelDeleter>;

[[noreturn]] void library_error(const char *what) {
    throw std::runtime_error(std::string(what) + ": " + rover_last_error());
}

double get(const rover_model *m, const char *name) {
    double v;
    if (rover_model_get(m, name, &v) != ROVER_OK) library_error("reading a parameter");
    return v;
}

struct Fit {
    std::array<double, 10> mean{}, sd{}, se{};
    double room_mean = NAN;  // the time-varying policy's mean (NaN: not evaluated)
    double loss = INFINITY;
    int best = -1;
    bool valid = false;
};

class Problem {
public:
    Problem(const rover_model *start, const CalibrateOptions &o) : opt_(o) {
        if (o.free_parameters.empty()) {
            for (const Free &f : kDefaultFree) free_.push_back({f.name, f.probability});
        } else {
            for (const std::string &n : split_list(o.free_parameters)) {
                if (n.empty()) continue;  // "a,,b" and a trailing comma have always been accepted here
                double v;
                bool pseudo = n == "reward_scale" || n == "reward_per_picture" || n == "reward_spectrometer";
                if (!pseudo && rover_model_get(start, n.c_str(), &v) != ROVER_OK) {
                    throw std::runtime_error("--free: unknown parameter '" + n + "'");
                }
                free_.push_back({n, is_probability(n)});
            }
        }
        rover_model *m;
        if (rover_model_clone(&m, start) != ROVER_OK) library_error("copying the start model");
        base_.reset(m);
        if (o.room_min > 0.0) {
            if (o.room_thresholds.size() != 6) throw std::runtime_error("the time-varying policy needs 6 thresholds");
            room_thresholds_ = o.room_thresholds;
        }
        for (int i = 0; i < 6; ++i) reward_shape_[i] = get(m, kRewardNames[i]);
        for (const FreeVar &f : free_) {
            double v = f.name == "reward_scale"          ? 1.0
                       : f.name == "reward_per_picture"  ? reward_shape_[1]
                       : f.name == "reward_spectrometer" ? reward_shape_[3]
                                                         : get(m, f.name.c_str());
            v0_.push_back(v);
            x0_.push_back(f.probability ? std::log(v / (1.0 - v)) : std::log(std::max(v, 1e-6)));
        }
    }

    const std::vector<double> &start_point() const { return x0_; }

    // The thresholds of the time-varying policy, as "1,3,5,4,1,1" (empty
    // when the room requirement is off).
    std::string room_text() const {
        std::string out;
        for (int t : room_thresholds_) out += (out.empty() ? "" : ",") + std::to_string(t);
        return out;
    }

    // The candidate model for point x; nullptr if a value is refused (the
    // search treats that point as infinitely bad).
    ModelPtr model_at(const std::vector<double> &x) const {
        rover_model *m;
        if (rover_model_clone(&m, base_.get()) != ROVER_OK) library_error("copying the model");
        ModelPtr p(m);
        double per_picture = -1.0, spectrometer = -1.0;
        for (std::size_t i = 0; i < free_.size(); ++i) {
            const FreeVar &f = free_[i];
            // The start point maps back to the start values exactly (exp(log(v))
            // may round above a bound such as battery_initial = capacity).
            double v = x[i] == x0_[i] ? v0_[i] : f.probability ? 1.0 / (1.0 + std::exp(-x[i])) : std::exp(x[i]);
            if (f.name == "reward_per_picture") {
                per_picture = v;
            } else if (f.name == "reward_spectrometer") {
                spectrometer = v;
            } else if (f.name == "reward_scale") {
                for (int r = 0; r < 6; ++r) {
                    if (rover_model_set(m, kRewardNames[r], reward_shape_[r] * v) != ROVER_OK) return nullptr;
                }
            } else if (rover_model_set(m, f.name.c_str(), v) != ROVER_OK) {
                return nullptr;
            }
        }
        if (per_picture >= 0.0 || spectrometer >= 0.0) {
            // The additive family f(p, g) = p * a + g * b keeps f increasing
            // in both pictures and data, whatever the search does.
            if (per_picture < 0.0) per_picture = reward_shape_[1];
            if (spectrometer < 0.0) spectrometer = reward_shape_[3];
            for (int r = 0; r < 6; ++r) {
                double value = (r % 3) * per_picture + (r / 3) * spectrometer;
                if (rover_model_set(m, kRewardNames[r], value) != ROVER_OK) return nullptr;
            }
        }
        return p;
    }

    Fit evaluate(const rover_model *m) const {
        Fit fit;
        double loss = 0.0, best = -INFINITY;
        for (int k = 0; k < 10; ++k) {
            rover_policy *p;
            if (rover_policy_create_threshold(&p, k) != ROVER_OK) library_error("creating a threshold policy");
            rover_summary s;
            int rc = rover_evaluate(m, p, opt_.episodes, opt_.seed, opt_.threads, &s, nullptr, 0);
            rover_policy_destroy(p);
            if (rc != ROVER_OK) library_error("evaluating a threshold policy");
            fit.mean[k] = s.mean;
            fit.sd[k] = s.sd;
            fit.se[k] = s.se;
            // Squared misfits (standard deviations at a quarter weight), plus
            // a steep penalty for leaving the acceptance band of
            // docs/reproduction.md (means within 2.5, sds within 3.5 here, a
            // margin inside the 3.0 and 4.0 that the tests demand).
            const double dm = std::fabs(s.mean - kPaperMean[k]), ds = std::fabs(s.sd - kPaperSd[k]);
            loss += dm * dm + 0.25 * ds * ds;
            if (dm > 2.5) loss += 50.0 * (dm - 2.5) * (dm - 2.5);
            if (ds > 3.5) loss += 20.0 * (ds - 3.5) * (ds - 3.5);
            if (s.mean > best) {
                best = s.mean;
                fit.best = k;
            }
        }
        // The paper's optimum is 3; being off it is a real misfit.
        if (fit.best != 3 && fit.best != 4) loss += 100.0;
        // Room for the learner: the paper's learned policy beats every
        // threshold because its threshold varies with the time of day. A
        // model in which no such policy gains much would make that result
        // impossible, so a fixed time-varying policy, evaluated on the same
        // episodes, must beat the best threshold by room_min.
        if (!room_thresholds_.empty()) {
            fit.room_mean = evaluate_room(m);
            const double short_by = opt_.room_min - (fit.room_mean - best);
            if (short_by > 0.0) loss += 20.0 * short_by * short_by;
        }
        fit.loss = loss;
        fit.valid = true;
        return fit;
    }

    // Mean return of the time-varying threshold policy on the paper's
    // abstraction (6 time bins x 10 importance values).
    double evaluate_room(const rover_model *m) const {
        rover_abstraction *a;
        if (rover_abstraction_create(&a, m, 6, 1, 1, 1) != ROVER_OK) library_error("creating the abstraction");
        std::array<std::int32_t, 60> table{};
        for (int t = 0; t < 6; ++t)
            for (int i = 0; i < 10; ++i) table[static_cast<std::size_t>(t * 10 + i)] = i >= room_thresholds_[t] ? 1 : 0;
        rover_policy *p;
        int rc = rover_policy_create_tabular(&p, a, table.data(), table.size());
        rover_abstraction_destroy(a);
        if (rc != ROVER_OK) library_error("creating the time-varying policy");
        rover_summary s;
        rc = rover_evaluate(m, p, opt_.episodes, opt_.seed, opt_.threads, &s, nullptr, 0);
        rover_policy_destroy(p);
        if (rc != ROVER_OK) library_error("evaluating the time-varying policy");
        return s.mean;
    }

    double loss(const std::vector<double> &x) const {
        ModelPtr m = model_at(x);
        return m ? evaluate(m.get()).loss : INFINITY;
    }

private:
    struct FreeVar {
        std::string name;
        bool probability;
    };
    std::vector<FreeVar> free_;
    std::vector<int> room_thresholds_;  // empty: no room requirement
    std::vector<double> x0_, v0_;  // start point and the start values it stands for
    ModelPtr base_;
    std::array<double, 6> reward_shape_{};
    const CalibrateOptions &opt_;
};

// Nelder-Mead with the standard coefficients; deterministic.
std::vector<double> nelder_mead(const Problem &pr, std::vector<double> x0, std::uint64_t budget, bool progress) {
    const std::size_t n = x0.size();
    std::vector<std::vector<double>> simplex(n + 1, x0);
    std::vector<double> f(n + 1);
    for (std::size_t i = 0; i < n; ++i) simplex[i + 1][i] += 0.15;
    std::uint64_t used = 0;
    for (std::size_t i = 0; i <= n; ++i) {
        f[i] = pr.loss(simplex[i]);
        ++used;
    }
    auto point = [&](const std::vector<double> &c, const std::vector<double> &w, double t) {
        std::vector<double> p(n);
        for (std::size_t j = 0; j < n; ++j) p[j] = c[j] + t * (w[j] - c[j]);
        return p;
    };
    while (used < budget) {
        std::vector<std::size_t> order(n + 1);
        for (std::size_t i = 0; i <= n; ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
        std::vector<std::vector<double>> s2;
        std::vector<double> f2;
        for (std::size_t i : order) {
            s2.push_back(simplex[i]);
            f2.push_back(f[i]);
        }
        simplex.swap(s2);
        f.swap(f2);
        if (progress) std::fprintf(stderr, "\rcalibrate: %llu/%llu candidates, best loss %.2f   ",
                                   static_cast<unsigned long long>(used), static_cast<unsigned long long>(budget), f[0]);
        std::vector<double> c(n, 0.0);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j) c[j] += simplex[i][j] / static_cast<double>(n);
        std::vector<double> xr = point(c, simplex[n], -1.0);
        double fr = pr.loss(xr);
        ++used;
        if (fr < f[0]) {
            std::vector<double> xe = point(c, simplex[n], -2.0);
            double fe = pr.loss(xe);
            ++used;
            if (fe < fr) {
                simplex[n] = xe;
                f[n] = fe;
            } else {
                simplex[n] = xr;
                f[n] = fr;
            }
        } else if (fr < f[n - 1]) {
            simplex[n] = xr;
            f[n] = fr;
        } else {
            bool outside = fr < f[n];
            std::vector<double> xc = point(c, outside ? xr : simplex[n], 0.5);
            double fc = pr.loss(xc);
            ++used;
            if (fc < (outside ? fr : f[n])) {
                simplex[n] = xc;
                f[n] = fc;
            } else {
                for (std::size_t i = 1; i <= n; ++i) {
                    simplex[i] = point(simplex[0], simplex[i], 0.5);
                    f[i] = pr.loss(simplex[i]);
                    ++used;
                }
            }
        }
    }
    if (progress) std::fputc('\n', stderr);
    std::size_t best = static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
    return simplex[best];
}

}  // namespace

int run_calibrate(const CalibrateOptions &o) {
    try {
        rover_model *start;
        int rc = o.params_file.empty() ? rover_model_create(&start)
                                       : rover_model_create_from_file(&start, o.params_file.c_str());
        if (rc != ROVER_OK) library_error("loading the start parameters");
        ModelPtr start_model(start);
        Problem pr(start, o);
        bool progress = isatty(2);
        std::vector<double> x = nelder_mead(pr, pr.start_point(), o.iterations, progress);
        ModelPtr fitted = pr.model_at(x);
        if (!fitted) throw std::runtime_error("the search ended on a refused parameter set");
        Fit fit = pr.evaluate(fitted.get());

        size_t need = 0;
        rover_model_to_json(fitted.get(), nullptr, 0, &need);
        std::string json(need, '\0');
        if (rover_model_to_json(fitted.get(), json.data(), json.size(), &need) != ROVER_OK) library_error("dumping");
        json.resize(need - 1);
        if (!o.out_file.empty() && rover_model_save(fitted.get(), o.out_file.c_str()) != ROVER_OK) {
            library_error("saving the fitted parameters");
        }
        Table table({{"threshold", "", "%9d"},
                     {"paper_mean", "paper mean", "%10.1f"},
                     {"mean", "fitted mean", "%11.1f"},
                     {"paper_sd", "paper sd", "%9.1f"},
                     {"sd", "fitted sd", "%9.1f"},
                     {"se", "", "", kJson}});
        for (int k = 0; k < 10; ++k) table.row({k, kPaperMean[k], fit.mean[k], kPaperSd[k], fit.sd[k], fit.se[k]});
        const bool room = !std::isnan(fit.room_mean);
        if (o.format == "json") {
            Record r;
            r.add("episodes", o.episodes)
                .add("seed", o.seed)
                .add("candidates", o.iterations)
                .add("loss", fit.loss)
                .add("best_threshold", fit.best)
                .add_json("results", table.json());
            if (room) {
                r.add_json("room", Record()
                                       .add_json("thresholds", o.room_thresholds)
                                       .add("mean", fit.room_mean)
                                       .add("edge", fit.room_mean - fit.mean[fit.best])
                                       .add("required", o.room_min)
                                       .json());
            }
            r.add_json("params", ojson::parse(json));
            out_json(r.json());
        } else {
            outf("calibration: %llu candidates, %llu episodes per threshold, seed %llu; loss %.2f\n",
                 static_cast<unsigned long long>(o.iterations), static_cast<unsigned long long>(o.episodes),
                 static_cast<unsigned long long>(o.seed), fit.loss);
            out(table.text());
            outf("best threshold: %d\n", fit.best);
            if (room) {
                outf("time-varying thresholds %s: mean %.1f, %+.2f over the best threshold (required: %+.2f)\n",
                     pr.room_text().c_str(), fit.room_mean, fit.room_mean - fit.mean[fit.best], o.room_min);
            }
            outf("\nfitted parameters:\n%s\n", json.c_str());
        }
        return 0;
    } catch (const std::exception &e) {
        print_error(e.what());
        return 1;
    }
}

}  // namespace rover_cli
