// C API: rover_sim_*.
#include "capi/capi.hpp"

using namespace rover;
using namespace rover::capi;

namespace {

void check_live(const Simulator &s) {
    if (s.done()) fail(ROVER_E_STATE, "the episode is over; call rover_sim_reset() or rover_sim_reset_next() first");
}

Simulator &live(rover_sim *sim) {
    Simulator &s = require(sim, "sim").sim;
    check_live(s);
    return s;
}

void check_action(int action) {
    if (action < 0 || action >= ROVER_ACTION_COUNT) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "action = " + std::to_string(action) + " is not a rover_action (0 leave, 1 picture, 2 spectrometer, 3 wait)");
    }
}

void check_obs_len(const char *name, std::size_t len) {
    if (len < ROVER_OBS_SIZE) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string(name) + " = " + std::to_string(len) +
                                           " is smaller than ROVER_OBS_SIZE = " + std::to_string(ROVER_OBS_SIZE));
    }
}

void report(double r, bool done, double *reward, int *done_out) {
    if (reward) *reward = r;
    if (done_out) *done_out = done ? 1 : 0;
}

}  // namespace

extern "C" {

int rover_sim_create(rover_sim **out, const rover_model *model, uint64_t seed) {
    return guard(__func__, [&] {
        require(out, "out");
        *out = new rover_sim{Simulator(require(model, "model").model, seed)};
    });
}

void rover_sim_destroy(rover_sim *sim) { delete sim; }

int rover_sim_reset(rover_sim *sim, uint64_t seed, uint64_t episode) {
    return guard(__func__, [&] { require(sim, "sim").sim.reset(seed, episode); });
}

int rover_sim_reset_next(rover_sim *sim) {
    return guard(__func__, [&] {
        Simulator &s = require(sim, "sim").sim;
        s.reset(s.seed(), s.episode() + 1);
    });
}

int rover_sim_step(rover_sim *sim, int action, double *reward, int *done) {
    return guard(__func__, [&] {
        check_action(action);
        Simulator &s = live(sim);
        double r = s.step(static_cast<Action>(action));
        report(r, s.done(), reward, done);
    });
}

int rover_sim_step_observe(rover_sim *sim, int action, double *reward, int *done, double *obs, size_t obs_len) {
    return guard(__func__, [&] {
        check_action(action);
        Simulator &s = require(sim, "sim").sim;
        // The observation is checked before the step, not after it: a bad
        // buffer must not leave the caller with a step taken and no state.
        if (obs) {
            check_obs_len("obs_len", obs_len);
        } else if (obs_len != 0) {
            fail(ROVER_E_INVALID_ARGUMENT, "argument 'obs' is NULL but obs_len = " + std::to_string(obs_len) +
                                               " (pass obs_len = 0 to skip the observation)");
        }
        check_live(s);
        double r = s.step(static_cast<Action>(action));
        report(r, s.done(), reward, done);
        if (obs) observe(s.state(), obs);
    });
}

int rover_sim_investigate(rover_sim *sim, double *reward, int *done, uint32_t *steps) {
    return guard(__func__, [&] {
        Simulator &s = live(sim);
        std::uint32_t n = 0;
        double r = s.investigate(&n);
        report(r, s.done(), reward, done);
        if (steps) *steps = n;
    });
}

int rover_sim_decide(rover_sim *sim, int choice, double *reward, int *done) {
    return guard(__func__, [&] {
        if (choice != ROVER_CHOICE_LEAVE && choice != ROVER_CHOICE_INVESTIGATE) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "choice = " + std::to_string(choice) + " is not a rover_choice (0 leave, 1 investigate)");
        }
        Simulator &s = live(sim);
        double r = s.decide(static_cast<Choice>(choice));
        report(r, s.done(), reward, done);
    });
}

int rover_sim_observe(const rover_sim *sim, double *out, size_t len) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out");
        check_obs_len("len", len);
        observe(s.state(), out);
    });
}

int rover_sim_is_done(const rover_sim *sim, int *out) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out") = s.done() ? 1 : 0;
    });
}

int rover_sim_total_reward(const rover_sim *sim, double *out) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out") = s.total_reward();
    });
}

int rover_sim_step_count(const rover_sim *sim, uint64_t *out) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out") = s.steps();
    });
}

}  // extern "C"
