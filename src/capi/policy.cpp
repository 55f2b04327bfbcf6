// C API: rover_abstraction_* and rover_policy_*.
#include <cmath>

#include "capi/capi.hpp"
#include "io/policy_io.hpp"

using namespace rover;
using namespace rover::capi;

namespace {

State state_from_obs(const Abstraction &a, const double *obs, std::size_t len) {
    require(obs, "obs");
    if (len < ROVER_OBS_SIZE) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "len = " + std::to_string(len) + " is smaller than ROVER_OBS_SIZE = " + std::to_string(ROVER_OBS_SIZE));
    }
    auto in = [&](int i, double lo, double hi, bool integer, const char *what) {
        double v = obs[i];
        if (!(v >= lo && v <= hi) || (integer && v != std::floor(v))) {
            fail(ROVER_E_INVALID_ARGUMENT, std::string("obs[") + std::to_string(i) + "] (" + what + ") = " +
                                               format_double(v) + " is outside its domain [" + format_double(lo) +
                                               ", " + format_double(hi) + "]" + (integer ? " of integers" : ""));
        }
        return v;
    };
    State s{};
    s.time = in(ROVER_OBS_TIME, 0.0, a.day_length, false, "time");
    s.battery = in(ROVER_OBS_BATTERY, 0.0, a.battery_capacity, false, "battery");
    s.storage = static_cast<int>(in(ROVER_OBS_STORAGE, 0.0, a.storage_capacity, true, "storage"));
    s.difficulty = static_cast<int>(in(ROVER_OBS_DIFFICULTY, 0.0, 2.0, true, "difficulty"));
    s.importance = static_cast<int>(in(ROVER_OBS_IMPORTANCE, 0.0, 9.0, true, "importance"));
    s.pictures = static_cast<int>(in(ROVER_OBS_PICTURES, 0.0, 2.0, true, "pictures"));
    s.spectrometer = in(ROVER_OBS_SPECTROMETER, 0.0, 1.0, true, "spectrometer") != 0.0;
    s.at_site = true;
    return s;
}

const Model &model_of(const rover_model *m) { return *require(m, "model").model; }

}  // namespace

extern "C" {

int rover_abstraction_create(rover_abstraction **out, const rover_model *model, uint32_t time_bins,
                             uint32_t battery_bins, uint32_t storage_bins, uint32_t difficulty_bins) {
    return guard(__func__, [&] {
        require(out, "out");
        *out = new rover_abstraction{Abstraction(model_of(model), time_bins, battery_bins, storage_bins, difficulty_bins)};
    });
}

void rover_abstraction_destroy(rover_abstraction *abstraction) { delete abstraction; }

int rover_abstraction_state_count(const rover_abstraction *abstraction, size_t *out) {
    return guard(__func__, [&] { require(out, "out") = require(abstraction, "abstraction").abstraction.states; });
}

int rover_abstraction_bins(const rover_abstraction *abstraction, uint32_t bins[4]) {
    return guard(__func__, [&] {
        const Abstraction &a = require(abstraction, "abstraction").abstraction;
        require(bins, "bins");
        bins[0] = a.time_bins;
        bins[1] = a.battery_bins;
        bins[2] = a.storage_bins;
        bins[3] = a.difficulty_bins;
    });
}

int rover_abstraction_index(const rover_abstraction *abstraction, const double *obs, size_t len, size_t *out) {
    return guard(__func__, [&] {
        const Abstraction &a = require(abstraction, "abstraction").abstraction;
        require(out, "out");
        *out = a.index(state_from_obs(a, obs, len));
    });
}

int rover_abstraction_index_sim(const rover_abstraction *abstraction, const rover_sim *sim, size_t *out) {
    return guard(__func__, [&] {
        const Abstraction &a = require(abstraction, "abstraction").abstraction;
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out");
        if (!a.fits(s.model())) fail(ROVER_E_MISMATCH, "the abstraction was made for a model with other ranges");
        *out = a.index(s.state());
    });
}

int rover_policy_create_threshold(rover_policy **out, int threshold) {
    return guard(__func__, [&] {
        require(out, "out");
        if (threshold < 0 || threshold > 10) {
            fail(ROVER_E_INVALID_ARGUMENT, "threshold = " + std::to_string(threshold) + " is outside [0, 10]");
        }
        *out = new rover_policy{ThresholdPolicy{threshold}};
    });
}

int rover_policy_create_tabular(rover_policy **out, const rover_abstraction *abstraction, const int32_t *choices,
                                size_t len) {
    return guard(__func__, [&] {
        require(out, "out");
        const Abstraction &a = require(abstraction, "abstraction").abstraction;
        require(choices, "choices");
        if (len != a.states) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "len = " + std::to_string(len) + " differs from the abstraction's " + std::to_string(a.states) + " states");
        }
        std::vector<std::uint8_t> table(len);
        for (std::size_t i = 0; i < len; ++i) {
            if (choices[i] != ROVER_CHOICE_LEAVE && choices[i] != ROVER_CHOICE_INVESTIGATE) {
                fail(ROVER_E_INVALID_ARGUMENT, "choices[" + std::to_string(i) + "] = " + std::to_string(choices[i]) +
                                                   " is not a rover_choice (0 leave, 1 investigate)");
            }
            table[i] = static_cast<std::uint8_t>(choices[i]);
        }
        *out = new rover_policy{TabularPolicy{a, std::move(table)}};
    });
}

int rover_policy_create_callback(rover_policy **out, const rover_abstraction *abstraction, rover_policy_fn fn,
                                 void *user_data) {
    return guard(__func__, [&] {
        require(out, "out");
        const Abstraction &a = require(abstraction, "abstraction").abstraction;
        if (!fn) fail(ROVER_E_INVALID_ARGUMENT, "argument 'fn' is NULL");
        *out = new rover_policy{CallbackPolicy{a, fn, user_data}};
    });
}

void rover_policy_destroy(rover_policy *policy) { delete policy; }

int rover_policy_kind_get(const rover_policy *policy, int *out) {
    return guard(__func__, [&] {
        const Policy &p = require(policy, "policy").policy;
        require(out, "out") = static_cast<int>(p.index());  // variant order matches rover_policy_kind
    });
}

int rover_policy_choose(const rover_policy *policy, const rover_sim *sim, int *out) {
    return guard(__func__, [&] {
        const Policy &p = require(policy, "policy").policy;
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out");
        if (const Abstraction *a = policy_abstraction(p); a && !a->fits(s.model())) {
            fail(ROVER_E_MISMATCH, "the policy's abstraction was made for a model with other ranges");
        }
        *out = static_cast<int>(std::visit([&](const auto &pol) { return pol.choose(s.state()); }, p));
    });
}

int rover_policy_state_count(const rover_policy *policy, size_t *out) {
    return guard(__func__, [&] {
        const Abstraction *a = policy_abstraction(require(policy, "policy").policy);
        require(out, "out") = a ? a->states : 0;
    });
}

int rover_policy_table(const rover_policy *policy, int32_t *out, size_t len) {
    return guard(__func__, [&] {
        const auto *t = std::get_if<TabularPolicy>(&require(policy, "policy").policy);
        if (!t) fail(ROVER_E_INVALID_ARGUMENT, "the policy is not tabular");
        require(out, "out");
        if (len < t->table.size()) {
            fail(ROVER_E_INVALID_ARGUMENT, "len = " + std::to_string(len) + " is smaller than the " +
                                               std::to_string(t->table.size()) + " states of the policy");
        }
        for (std::size_t i = 0; i < t->table.size(); ++i) out[i] = t->table[i];
    });
}

int rover_policy_thresholds(const rover_policy *policy, int32_t *out, size_t len, size_t *time_bins) {
    return guard(__func__, [&] {
        std::vector<int> th = policy_thresholds(require(policy, "policy").policy);
        require(out, "out");
        if (len < th.size()) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "len = " + std::to_string(len) + " is smaller than the " + std::to_string(th.size()) + " time bins");
        }
        for (std::size_t i = 0; i < th.size(); ++i) out[i] = th[i];
        if (time_bins) *time_bins = th.size();
    });
}

int rover_policy_abstraction(const rover_policy *policy, rover_abstraction **out) {
    return guard(__func__, [&] {
        const Abstraction *a = policy_abstraction(require(policy, "policy").policy);
        require(out, "out");
        if (!a) fail(ROVER_E_INVALID_ARGUMENT, "a threshold policy has no abstraction");
        *out = new rover_abstraction{*a};
    });
}

int rover_policy_save(const rover_policy *policy, const rover_model *model, const char *path) {
    return guard(__func__, [&] {
        const Policy &p = require(policy, "policy").policy;
        require(path, "path");
        io::save_policy(p, model_of(model), path);
    });
}

int rover_policy_load(rover_policy **out, const rover_model *model, const char *path, uint32_t flags) {
    io::LoadReport report;
    int rc = guard(__func__, [&] {
        require(out, "out");
        require(path, "path");
        if (flags & ~ROVER_LOAD_ALLOW_MODEL_MISMATCH) fail(ROVER_E_INVALID_ARGUMENT, "unknown bits in 'flags'");
        io::LoadOptions opt;
        opt.allow_model_mismatch = (flags & ROVER_LOAD_ALLOW_MODEL_MISMATCH) != 0;
        Policy p = io::load_policy(model_of(model), path, opt, report);
        *out = new rover_policy{std::move(p)};
    });
    if (rc == ROVER_OK) {
        if (report.warning.empty()) rover_clear_error();
        else set_error("rover_policy_load", report.warning.c_str());
    }
    return rc;
}

int rover_policy_load_ext(rover_policy **out, const rover_model *model, const char *path, uint32_t flags,
                          rover_load_report *report) {
    return guard(__func__, [&] {
        require(out, "out");
        require(path, "path");
        if (report) check_struct_version(report->version, ROVER_LOAD_REPORT_VERSION, "rover_load_report");
        if (flags & ~ROVER_LOAD_ALLOW_MODEL_MISMATCH) fail(ROVER_E_INVALID_ARGUMENT, "unknown bits in 'flags'");
        io::LoadOptions opt;
        opt.allow_model_mismatch = (flags & ROVER_LOAD_ALLOW_MODEL_MISMATCH) != 0;
        io::LoadReport r;
        Policy p = io::load_policy(model_of(model), path, opt, r);
        auto h = std::make_unique<rover_policy>(rover_policy{std::move(p)});
        if (report) fill_report(r, *report);
        *out = h.release();
    });
}

}  // extern "C"
