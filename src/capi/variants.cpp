// C API: the model variants (rover-mdp/variants.h, experimental tier).
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/variants.h"

#include <string>

#include "capi/capi.hpp"

using namespace rover;
using namespace rover::capi;

static_assert(ROVER_MAX_CANDIDATES == kMaxCandidates, "the header's bound is the simulator's");

namespace {

void need_candidates(const Simulator &s, const char *what) {
    if (s.model().candidate_sites < 2) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string(what) +
                                           " needs a model with candidate_sites > 1 (this model has 1: "
                                           "rover_sim_step(ROVER_ACTION_LEAVE) drives to the only candidate)");
    }
}

void need_hidden(const Simulator &s, const char *what) {
    if (!s.model().hidden_difficulty) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string(what) +
                                           " needs a model with hidden_difficulty = 1 (this model's difficulty "
                                           "is observed: ROVER_OBS_DIFFICULTY)");
    }
}

void need_choosing(const Simulator &s) {
    if (!s.choosing()) {
        fail(ROVER_E_STATE, "the rover is not choosing a candidate: call rover_sim_depart() first");
    }
}

}  // namespace

extern "C" {

int rover_sim_depart(rover_sim *sim, int *departed, double *reward, int *done) {
    return guard(__func__, [&] {
        Simulator &s = require(sim, "sim").sim;
        need_candidates(s, "rover_sim_depart");
        if (s.done()) fail(ROVER_E_STATE, "the episode is over; call rover_sim_reset() or rover_sim_reset_next() first");
        if (s.choosing()) fail(ROVER_E_STATE, "the rover is already choosing: call rover_sim_leave_to() first");
        double r = 0.0;
        bool went = s.depart(&r);
        if (departed) *departed = went ? 1 : 0;
        if (reward) *reward = r;
        if (done) *done = s.done() ? 1 : 0;
    });
}

int rover_sim_choosing(const rover_sim *sim, int *out) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out") = s.choosing() ? 1 : 0;
    });
}

int rover_sim_candidates(const rover_sim *sim, double *out, size_t len, size_t *count) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        need_choosing(s);
        const auto k = static_cast<std::size_t>(s.candidate_count());
        if (out) {
            if (len < k * ROVER_CANDIDATE_SIZE) {
                fail(ROVER_E_INVALID_ARGUMENT, "len = " + std::to_string(len) + " is smaller than candidate_sites * " +
                                                   "ROVER_CANDIDATE_SIZE = " + std::to_string(k * ROVER_CANDIDATE_SIZE));
            }
        } else if (len != 0) {
            fail(ROVER_E_INVALID_ARGUMENT, "argument 'out' is NULL but len = " + std::to_string(len) +
                                               " (pass len = 0 to ask only for the count)");
        }
        if (out) {
            const bool hidden = s.model().hidden_difficulty != 0;
            for (std::size_t c = 0; c < k; ++c) {
                const Candidate &n = s.candidate(static_cast<int>(c));
                double *o = out + c * ROVER_CANDIDATE_SIZE;
                o[ROVER_CANDIDATE_IMPORTANCE] = n.importance;
                o[ROVER_CANDIDATE_DIFFICULTY] = hidden ? -1.0 : n.difficulty;
                o[ROVER_CANDIDATE_TRAVERSE_TIME] = n.traverse_time;
            }
        }
        if (count) *count = k;
    });
}

int rover_sim_leave_to(rover_sim *sim, size_t candidate, double *reward, int *done) {
    return guard(__func__, [&] {
        Simulator &s = require(sim, "sim").sim;
        need_choosing(s);
        if (candidate >= static_cast<std::size_t>(s.candidate_count())) {
            fail(ROVER_E_INVALID_ARGUMENT, "candidate = " + std::to_string(candidate) + " is not below candidate_sites = " +
                                               std::to_string(s.candidate_count()));
        }
        double r = s.drive_to(static_cast<int>(candidate));
        if (reward) *reward = r;
        if (done) *done = s.done() ? 1 : 0;
    });
}

int rover_policy_candidate(const rover_policy *policy, const rover_sim *sim, size_t *out) {
    return guard(__func__, [&] {
        const Policy &p = require(policy, "policy").policy;
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out");
        need_choosing(s);
        const auto *sp = std::get_if<SolverPolicy>(&p);
        if (sp) check_fits(s.model(), p);
        const int c = sp && sp->chooses_candidates() ? sp->candidate(s) : s.default_candidate();
        *out = static_cast<std::size_t>(c);
    });
}

int rover_sim_belief(const rover_sim *sim, double *out, size_t len) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        need_hidden(s, "rover_sim_belief");
        require(out, "out");
        if (len < ROVER_BELIEF_SIZE) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "len = " + std::to_string(len) + " is smaller than ROVER_BELIEF_SIZE = " + std::to_string(ROVER_BELIEF_SIZE));
        }
        const auto b = s.belief();
        for (std::size_t d = 0; d < 3; ++d) out[d] = b[d];
    });
}

int rover_sim_spectrometer_runs(const rover_sim *sim, uint32_t *failed, uint32_t *satisfactory) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        need_hidden(s, "rover_sim_spectrometer_runs");
        if (failed) *failed = s.state().failed_runs;
        if (satisfactory) *satisfactory = s.state().good_runs;
    });
}

}  // extern "C"
