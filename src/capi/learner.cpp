// C API: rover_learner_* (stable, and the experimental additions of learners.h).
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/learners.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "capi/capi.hpp"
#include "eval/evaluate.hpp"
#include "io/policy_io.hpp"

using namespace rover;
using namespace rover::capi;

namespace {

Learner &learner_of(rover_learner *l) { return *require(l, "learner").learner; }
const Learner &learner_of(const rover_learner *l) { return *require(l, "learner").learner; }

std::size_t q_size(const Learner &l) { return l.value_count(); }

void check_len(std::size_t len, std::size_t need, bool exact) {
    if (exact ? len != need : len < need) {
        fail(ROVER_E_INVALID_ARGUMENT, "len = " + std::to_string(len) + (exact ? " differs from " : " is smaller than ") +
                                           std::to_string(need) + " (the learner's states times its actions)");
    }
}

void check_settings(double alpha, double epsilon, double initial_q) {
    if (!(alpha > 0.0 && alpha <= 1.0)) fail(ROVER_E_INVALID_ARGUMENT, "alpha = " + format_double(alpha) + " is outside (0, 1]");
    if (!(epsilon >= 0.0 && epsilon <= 1.0)) {
        fail(ROVER_E_INVALID_ARGUMENT, "epsilon = " + format_double(epsilon) + " is outside [0, 1]");
    }
    if (!std::isfinite(initial_q)) fail(ROVER_E_INVALID_ARGUMENT, "initial_q = " + format_double(initial_q) + " is not finite");
}

}  // namespace

extern "C" {

int rover_learner_create(rover_learner **out, const rover_model *model, const rover_abstraction *abstraction,
                         uint64_t seed) {
    return guard(__func__, [&] {
        require(out, "out");
        const rover_model &m = require(model, "model");
        const Abstraction &a = require(abstraction, "abstraction").abstraction;
        if (!a.fits(*m.model)) fail(ROVER_E_MISMATCH, "the abstraction was made for a model with other ranges");
        auto l = std::make_unique<rover_learner>();
        l->learner = std::make_unique<Learner>(m.model, a, seed);
        *out = l.release();
    });
}

void rover_learner_destroy(rover_learner *learner) { delete learner; }

int rover_learner_set(rover_learner *learner, const char *name, double value) {
    return guard(__func__, [&] {
        Learner &l = learner_of(learner);
        require(name, "name");
        std::string n = name;
        auto bad = [&](const char *range) {
            fail(ROVER_E_INVALID_ARGUMENT, n + " = " + format_double(value) + " is outside " + range);
        };
        if (n == "alpha") {
            if (!(value > 0.0 && value <= 1.0)) bad("(0, 1]");
            l.settings.alpha = value;
        } else if (n == "epsilon") {
            if (!(value >= 0.0 && value <= 1.0)) bad("[0, 1]");
            l.settings.epsilon = value;
        } else if (n == "initial_q") {
            if (!std::isfinite(value)) bad("the finite numbers");
            l.reset_q(value);
        } else if (n == "lambda") {
            if (!(value >= 0.0 && value <= 1.0)) bad("[0, 1]");
            l.settings.lambda = value;
        } else {
            fail(ROVER_E_INVALID_ARGUMENT, "unknown learner setting '" + n + "' (alpha, epsilon, initial_q, lambda)");
        }
    });
}

int rover_learner_get(const rover_learner *learner, const char *name, double *out) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        require(name, "name");
        require(out, "out");
        std::string n = name;
        if (n == "alpha") *out = l.settings.alpha;
        else if (n == "epsilon") *out = l.settings.epsilon;
        else if (n == "initial_q") *out = l.settings.initial_q;
        else if (n == "lambda") *out = l.settings.lambda;
        else fail(ROVER_E_INVALID_ARGUMENT, "unknown learner setting '" + n + "' (alpha, epsilon, initial_q, lambda)");
    });
}

int rover_learner_set_progress(rover_learner *learner, rover_progress_fn fn, uint64_t every, uint64_t eval_episodes,
                               void *user_data) {
    return guard(__func__, [&] {
        rover_learner &l = require(learner, "learner");
        if (fn && every == 0) fail(ROVER_E_INVALID_ARGUMENT, "every = 0: a report period must be at least 1 episode");
        if (eval_episodes > ROVER_MAX_EPISODES) check_episodes(eval_episodes);
        l.progress = fn;
        l.every = every;
        l.eval_episodes = eval_episodes;
        l.user_data = user_data;
    });
}

int rover_learner_run(rover_learner *learner, uint64_t episodes) {
    return guard(__func__, [&] {
        rover_learner &h = require(learner, "learner");
        Learner &l = *h.learner;
        check_episodes(episodes);
        // A loaded learner may carry any count: never let the target wrap.
        if (l.episodes() > std::numeric_limits<std::uint64_t>::max() - episodes) {
            fail(ROVER_E_LIMIT, "the learner has done " + std::to_string(l.episodes()) + " episodes; " +
                                    std::to_string(episodes) + " more would overflow the episode count");
        }
        const std::uint64_t target = l.episodes() + episodes;
        double sum = 0.0;
        std::uint64_t since = 0;
        while (l.episodes() < target) {
            sum += l.learn_episode();
            ++since;
            if (h.progress && (l.episodes() % h.every == 0 || l.episodes() == target)) {
                double eval = std::numeric_limits<double>::quiet_NaN();
                if (h.eval_episodes) {
                    eval = evaluate(l.model(), l.greedy(), h.eval_episodes, l.seed() + 1, 1, nullptr).mean;
                }
                int stop = h.progress(l.episodes(), target, sum / static_cast<double>(since), eval, h.user_data);
                sum = 0.0;
                since = 0;
                if (stop != 0) {
                    fail(ROVER_E_CANCELLED, "stopped by the progress callback after " + std::to_string(l.episodes()) +
                                                " episodes; the Q table is intact");
                }
            }
        }
    });
}

int rover_learner_episodes(const rover_learner *learner, uint64_t *out) {
    return guard(__func__, [&] { require(out, "out") = learner_of(learner).episodes(); });
}

int rover_learner_state_count(const rover_learner *learner, size_t *out) {
    return guard(__func__, [&] { require(out, "out") = learner_of(learner).state_count(); });
}

int rover_learner_abstraction(const rover_learner *learner, rover_abstraction **out) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        require(out, "out");
        *out = new rover_abstraction{l.abstraction()};
    });
}

int rover_learner_seed(const rover_learner *learner, uint64_t *out) {
    return guard(__func__, [&] { require(out, "out") = learner_of(learner).seed(); });
}

int rover_learner_q(const rover_learner *learner, double *out, size_t len) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        require(out, "out");
        check_len(len, q_size(l), false);
        std::memcpy(out, l.q.data(), q_size(l) * sizeof(double));
    });
}

int rover_learner_set_q(rover_learner *learner, const double *q, size_t len) {
    return guard(__func__, [&] {
        Learner &l = learner_of(learner);
        require(q, "q");
        check_len(len, q_size(l), true);
        for (std::size_t i = 0; i < len; ++i) {
            if (!std::isfinite(q[i])) {
                fail(ROVER_E_INVALID_ARGUMENT, "q[" + std::to_string(i) + "] = " + format_double(q[i]) + " is not finite");
            }
        }
        std::memcpy(l.q.data(), q, len * sizeof(double));
    });
}

int rover_learner_visits(const rover_learner *learner, uint64_t *out, size_t len) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        require(out, "out");
        check_len(len, q_size(l), false);
        std::memcpy(out, l.visits.data(), q_size(l) * sizeof(std::uint64_t));
    });
}

int rover_learner_policy(const rover_learner *learner, rover_policy **out) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        require(out, "out");
        *out = new rover_policy{l.greedy()};
    });
}

int rover_learner_save(const rover_learner *learner, const char *path) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        require(path, "path");
        io::save_learner(l, path);
    });
}

int rover_learner_load(rover_learner **out, const rover_model *model, const char *path, uint32_t flags) {
    io::LoadReport report;
    int rc = guard(__func__, [&] {
        require(out, "out");
        const rover_model &m = require(model, "model");
        require(path, "path");
        if (flags & ~ROVER_LOAD_ALLOW_MODEL_MISMATCH) fail(ROVER_E_INVALID_ARGUMENT, "unknown bits in 'flags'");
        io::LoadOptions opt;
        opt.allow_model_mismatch = (flags & ROVER_LOAD_ALLOW_MODEL_MISMATCH) != 0;
        auto h = std::make_unique<rover_learner>();
        h->learner = io::load_learner(m.model, path, opt, report);
        *out = h.release();
    });
    if (rc == ROVER_OK) {
        if (report.warning.empty()) rover_clear_error();
        else set_error("rover_learner_load", report.warning.c_str());
    }
    return rc;
}

int rover_learner_options_init(rover_learner_options *opts, unsigned int version) {
    return guard(__func__, [&] {
        static const std::size_t sizes[] = {sizeof(rover_learner_options)};
        init_options(opts, version, rover_learner_options ROVER_LEARNER_OPTIONS_INIT, sizes, "rover_learner_options");
    });
}

int rover_learner_create_ext(rover_learner **out, const rover_model *model, const rover_learner_options *opts) {
    return guard(__func__, [&] {
        require(out, "out");
        const rover_model &m = require(model, "model");
        rover_learner_options o = ROVER_LEARNER_OPTIONS_INIT;
        if (opts) {
            check_struct_version(opts->version, ROVER_LEARNER_OPTIONS_VERSION, "rover_learner_options");
            o = *opts;
        }
        if (!algorithm_name(static_cast<Algorithm>(o.algorithm))) {
            fail(ROVER_E_INVALID_ARGUMENT, "algorithm = " + std::to_string(o.algorithm) +
                                               " is not a rover_learner_algorithm of this release (0 mc, 1 mc-every, "
                                               "2 q, 3 sarsa, 4 hierarchical; see rover-mdp/learners.h)");
        }
        if (o.actions != ROVER_ACTIONS_MACRO && o.actions != ROVER_ACTIONS_PRIMITIVE) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "actions = " + std::to_string(o.actions) + " is not a rover_action_set (0 macro, 1 primitive)");
        }
        check_settings(o.alpha, o.epsilon, o.initial_q);
        std::optional<Abstraction> paper;
        const Abstraction *a = nullptr;
        if (o.abstraction) {
            a = &o.abstraction->abstraction;
            if (!a->fits(*m.model)) fail(ROVER_E_MISMATCH, "the abstraction was made for a model with other ranges");
        } else {
            paper.emplace(*m.model, 6, 1, 1, 1);
            a = &*paper;
        }
        auto l = std::make_unique<rover_learner>();
        l->learner = std::make_unique<Learner>(m.model, *a, o.seed, static_cast<Algorithm>(o.algorithm),
                                               static_cast<ActionSet>(o.actions));
        l->learner->settings.alpha = o.alpha;
        l->learner->settings.epsilon = o.epsilon;
        if (o.initial_q != 0.0) l->learner->reset_q(o.initial_q);
        *out = l.release();
    });
}

int rover_learner_options_get(const rover_learner *learner, rover_learner_options *opts) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        require(opts, "opts");
        check_struct_version(opts->version, ROVER_LEARNER_OPTIONS_VERSION, "rover_learner_options");
        rover_learner_options o = ROVER_LEARNER_OPTIONS_INIT;
        o.version = opts->version;
        o.seed = l.seed();
        o.algorithm = static_cast<int>(l.algorithm());
        o.actions = static_cast<int>(l.action_set());
        o.alpha = l.settings.alpha;
        o.epsilon = l.settings.epsilon;
        o.initial_q = l.settings.initial_q;
        *opts = o;
    });
}

int rover_learner_load_ext(rover_learner **out, const rover_model *model, const char *path, uint32_t flags,
                           rover_load_report *report) {
    return guard(__func__, [&] {
        require(out, "out");
        const rover_model &m = require(model, "model");
        require(path, "path");
        if (report) check_struct_version(report->version, ROVER_LOAD_REPORT_VERSION, "rover_load_report");
        if (flags & ~ROVER_LOAD_ALLOW_MODEL_MISMATCH) fail(ROVER_E_INVALID_ARGUMENT, "unknown bits in 'flags'");
        io::LoadOptions opt;
        opt.allow_model_mismatch = (flags & ROVER_LOAD_ALLOW_MODEL_MISMATCH) != 0;
        io::LoadReport r;
        auto h = std::make_unique<rover_learner>();
        h->learner = io::load_learner(m.model, path, opt, r);
        if (report) fill_report(r, *report);
        *out = h.release();
    });
}

}  // extern "C"

extern "C" {

int rover_learner_action_count(const rover_learner *learner, size_t *out) {
    return guard(__func__, [&] { require(out, "out") = learner_of(learner).action_count(); });
}

int rover_learner_algorithm_name(int algorithm, const char **out) {
    return guard(__func__, [&] {
        require(out, "out");
        const char *n = algorithm_name(static_cast<Algorithm>(algorithm));
        if (!n) fail(ROVER_E_INVALID_ARGUMENT, "algorithm = " + std::to_string(algorithm) + " is not a rover_learner_algorithm");
        *out = n;
    });
}

int rover_learner_warm_start(rover_learner *learner, const rover_learner *from) {
    return guard(__func__, [&] {
        Learner &l = learner_of(learner);
        const Learner &f = *require(from, "from").learner;
        l.warm_start(f);
    });
}

int rover_learner_algorithm_parse(const char *name, int *out) {
    return guard(__func__, [&] {
        require(name, "name");
        require(out, "out");
        const int a = algorithm_from_name(name);
        if (a < 0) {
            fail(ROVER_E_INVALID_ARGUMENT, std::string("'") + name + "' is not a learner algorithm (mc, mc-every, q, sarsa, hierarchical)");
        }
        *out = a;
    });
}

}  // extern "C"

namespace {

// H and its counts: only a hierarchical learner has them.
template <class T>
const Learner &with_high(const rover_learner *learner, const T *out, size_t len) {
    const Learner &l = learner_of(learner);
    require(out, "out");
    if (l.algorithm() != Algorithm::hierarchical) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string("a ") + algorithm_name(l.algorithm()) +
                                           " learner has no high-level value (only hierarchical learners do)");
    }
    if (len < l.high.size()) {
        fail(ROVER_E_INVALID_ARGUMENT, "len = " + std::to_string(len) + " is smaller than " + std::to_string(l.high.size()) +
                                           " (the learner's resource states)");
    }
    return l;
}

}  // namespace

extern "C" {

int rover_learner_high_count(const rover_learner *learner, size_t *out) {
    return guard(__func__, [&] { require(out, "out") = learner_of(learner).high.size(); });
}

int rover_learner_high(const rover_learner *learner, double *out, size_t len) {
    return guard(__func__, [&] {
        const Learner &l = with_high(learner, out, len);
        std::memcpy(out, l.high.data(), l.high.size() * sizeof(double));
    });
}

int rover_learner_high_visits(const rover_learner *learner, uint64_t *out, size_t len) {
    return guard(__func__, [&] {
        const Learner &l = with_high(learner, out, len);
        std::memcpy(out, l.high_visits.data(), l.high_visits.size() * sizeof(std::uint64_t));
    });
}

int rover_learner_warm_start_policy(rover_learner *learner, const rover_policy *policy, uint64_t episodes,
                                    uint64_t seed) {
    return guard(__func__, [&] {
        Learner &l = learner_of(learner);
        const Policy &p = require(policy, "policy").policy;
        check_episodes(episodes);
        check_fits(*l.model(), p);
        if (const auto *sp = std::get_if<SolverPolicy>(&p);
            sp && sp->solution->model_fingerprint != l.model()->params.fingerprint()) {
            fail(ROVER_E_MISMATCH, "the solver policy was made for another model (its model fingerprint differs from "
                                   "the learner's)");
        }
        l.warm_start(p, episodes, seed);
    });
}

int rover_learner_set_potential(rover_learner *learner, const rover_policy *solver_policy) {
    return guard(__func__, [&] {
        Learner &l = learner_of(learner);
        if (!solver_policy) {
            l.set_potential(nullptr);
            return;
        }
        const auto *sp = std::get_if<SolverPolicy>(&solver_policy->policy);
        if (!sp) {
            fail(ROVER_E_INVALID_ARGUMENT, "the potential comes from a solver policy (kind ROVER_POLICY_SOLVER, from "
                                           "rover_solver_policy() or a solver-policy file); this policy is of another "
                                           "kind");
        }
        check_fits(*l.model(), solver_policy->policy);
        l.set_potential(sp->solution);
    });
}

int rover_learner_potential(const rover_learner *learner, const rover_sim *sim, double *out) {
    return guard(__func__, [&] {
        const Learner &l = learner_of(learner);
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out");
        if (!l.potential()) fail(ROVER_E_STATE, "the learner has no potential (rover_learner_set_potential)");
        if (s.model().params.fingerprint() != l.model()->params.fingerprint()) {
            fail(ROVER_E_MISMATCH, "the simulator's model differs from the learner's (their fingerprints differ)");
        }
        *out = s.done() ? 0.0 : l.potential_of(s.state());
    });
}

}  // extern "C"
