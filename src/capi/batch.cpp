// C API: rover_batch_*, many simulators stepped by one call.
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/batch.h"

#include "capi/capi.hpp"
#include "policy/policy.hpp"

using namespace rover;
using namespace rover::capi;

namespace {

void check_array(const void *p, std::size_t len, std::size_t need, const char *name) {
    if (p && len < need) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string(name) + " has " + std::to_string(len) + " elements; " +
                                           std::to_string(need) + " are needed");
    }
}

void write_obs(const rover_batch &b, std::size_t i, double *obs, int64_t *abs) {
    const State &s = b.sims[i].state();
    if (obs) observe(s, obs + i * ROVER_OBS_SIZE);
    if (abs) abs[i] = static_cast<int64_t>(b.abstraction->index(s));
}

// The stepping loop of rover_batch_step, one instantiation per mode so that
// the step (or the decision) is inlined. The vectors' data pointers and the
// abstraction are read once: the outputs include a uint8_t array, which may
// alias anything, so without the locals every store to terminated[] would
// make the compiler reload them. Same operations in the same order as one
// loop testing the mode per environment. kSameStep restarts a finished
// episode at once, after its final observation is written to final_obs.
template <bool kPrimitive, bool kSameStep>
void step_all(rover_batch &b, const int32_t *actions, std::size_t n, double *obs, int64_t *abstract_states,
              double *rewards, uint8_t *terminated, double *episode_returns, double *final_obs) {
    Simulator *const sims = b.sims.data();
    std::uint8_t *const pending = b.pending_reset.data();
    const Abstraction *const abstraction = abstract_states ? &*b.abstraction : nullptr;
    for (std::size_t i = 0; i < n; ++i) {
        Simulator &s = sims[i];
        double r = 0.0;
        if (!kSameStep && pending[i]) {
            s.reset(s.seed(), s.episode() + 1);
        } else if (kPrimitive) {
            r = s.step(static_cast<Action>(actions[i]));
        } else {
            r = s.decide(static_cast<Choice>(actions[i]));
        }
        const bool done = s.done();
        if (!kSameStep) pending[i] = done ? 1 : 0;
        if (rewards) rewards[i] = r;
        if (terminated) terminated[i] = done ? 1 : 0;
        if (episode_returns) episode_returns[i] = s.total_reward();
        if (final_obs && done) observe(s.state(), final_obs + i * ROVER_OBS_SIZE);
        if (kSameStep && done) s.reset(s.seed(), s.episode() + 1);
        const State &st = s.state();
        if (obs) observe(st, obs + i * ROVER_OBS_SIZE);
        if (abstraction) abstract_states[i] = static_cast<int64_t>(abstraction->index(st));
    }
}

void check_mode(int mode) {
    if (mode != ROVER_BATCH_PRIMITIVE && mode != ROVER_BATCH_CHOICE) {
        fail(ROVER_E_INVALID_ARGUMENT, "mode = " + std::to_string(mode) + " is not a rover_batch_mode (0 primitive, 1 choice)");
    }
}

void check_size(std::size_t n) {
    if (n < 1 || n > ROVER_MAX_BATCH) {
        fail(ROVER_E_INVALID_ARGUMENT, "n = " + std::to_string(n) + " is outside [1, " + std::to_string(ROVER_MAX_BATCH) + "]");
    }
}

rover_batch *make_batch(const rover_model &m, const rover_abstraction *abstraction, std::size_t n, int mode,
                        int autoreset) {
    auto b = std::make_unique<rover_batch>();
    b->model = m.model;
    if (abstraction) {
        if (!abstraction->abstraction.fits(*m.model)) {
            fail(ROVER_E_MISMATCH, "the abstraction was made for a model with other ranges");
        }
        b->abstraction = abstraction->abstraction;
    }
    b->sims.assign(n, Simulator(m.model));
    b->pending_reset.assign(n, 0);
    b->mode = mode;
    b->autoreset = autoreset;
    return b.release();
}

void do_step(rover_batch &b, const int32_t *actions, std::size_t n, double *obs, int64_t *abstract_states,
             double *rewards, uint8_t *terminated, double *episode_returns, double *final_obs) {
    require(actions, "actions");
    if (n != b.sims.size()) {
        fail(ROVER_E_INVALID_ARGUMENT, "n = " + std::to_string(n) + " differs from the batch size " + std::to_string(b.sims.size()));
    }
    if (!b.was_reset) fail(ROVER_E_STATE, "the batch was never reset; call rover_batch_reset() first");
    if (abstract_states && !b.abstraction) fail(ROVER_E_INVALID_ARGUMENT, "the batch has no abstraction");
    const int limit = b.mode == ROVER_BATCH_PRIMITIVE ? ROVER_ACTION_COUNT : ROVER_CHOICE_COUNT;
    for (std::size_t i = 0; i < n; ++i) {
        if (actions[i] < 0 || actions[i] >= limit) {
            fail(ROVER_E_INVALID_ARGUMENT, "actions[" + std::to_string(i) + "] = " + std::to_string(actions[i]) +
                                               " is outside [0, " + std::to_string(limit - 1) + "] for this batch's mode");
        }
    }
    const bool primitive = b.mode == ROVER_BATCH_PRIMITIVE;
    if (b.autoreset == ROVER_AUTORESET_SAME_STEP) {
        if (primitive) step_all<true, true>(b, actions, n, obs, abstract_states, rewards, terminated, episode_returns, final_obs);
        else step_all<false, true>(b, actions, n, obs, abstract_states, rewards, terminated, episode_returns, final_obs);
    } else if (primitive) {
        step_all<true, false>(b, actions, n, obs, abstract_states, rewards, terminated, episode_returns, final_obs);
    } else {
        step_all<false, false>(b, actions, n, obs, abstract_states, rewards, terminated, episode_returns, final_obs);
    }
}

}  // namespace

extern "C" {

int rover_batch_create(rover_batch **out, const rover_model *model, const rover_abstraction *abstraction, size_t n,
                       int mode) {
    return guard(__func__, [&] {
        require(out, "out");
        const rover_model &m = require(model, "model");
        check_size(n);
        check_mode(mode);
        *out = make_batch(m, abstraction, n, mode, ROVER_AUTORESET_NEXT_STEP);
    });
}

void rover_batch_destroy(rover_batch *batch) { delete batch; }

int rover_batch_size(const rover_batch *batch, size_t *out) {
    return guard(__func__, [&] { require(out, "out") = require(batch, "batch").sims.size(); });
}

int rover_batch_reset(rover_batch *batch, uint64_t seed, double *obs, size_t obs_len, int64_t *abstract_states,
                      size_t abstract_len) {
    return guard(__func__, [&] {
        rover_batch &b = require(batch, "batch");
        const std::size_t n = b.sims.size();
        check_array(obs, obs_len, n * ROVER_OBS_SIZE, "obs");
        check_array(abstract_states, abstract_len, n, "abstract_states");
        if (abstract_states && !b.abstraction) fail(ROVER_E_INVALID_ARGUMENT, "the batch has no abstraction");
        for (std::size_t i = 0; i < n; ++i) {
            b.sims[i].reset(seed + i, 0);
            b.pending_reset[i] = 0;
            write_obs(b, i, obs, abstract_states);
        }
        b.was_reset = true;
    });
}

int rover_batch_step(rover_batch *batch, const int32_t *actions, size_t n, double *obs, int64_t *abstract_states,
                     double *rewards, uint8_t *terminated, double *episode_returns) {
    return guard(__func__, [&] {
        do_step(require(batch, "batch"), actions, n, obs, abstract_states, rewards, terminated, episode_returns, nullptr);
    });
}

int rover_batch_options_init(rover_batch_options *opts, unsigned int version) {
    return guard(__func__, [&] {
        static const std::size_t sizes[] = {sizeof(rover_batch_options)};
        init_options(opts, version, rover_batch_options ROVER_BATCH_OPTIONS_INIT, sizes, "rover_batch_options");
    });
}

int rover_batch_create_ext(rover_batch **out, const rover_model *model, size_t n, const rover_batch_options *opts) {
    return guard(__func__, [&] {
        require(out, "out");
        const rover_model &m = require(model, "model");
        rover_batch_options o = ROVER_BATCH_OPTIONS_INIT;
        if (opts) {
            check_struct_version(opts->version, ROVER_BATCH_OPTIONS_VERSION, "rover_batch_options");
            o = *opts;
        }
        check_size(n);
        check_mode(o.mode);
        if (o.autoreset != ROVER_AUTORESET_NEXT_STEP && o.autoreset != ROVER_AUTORESET_SAME_STEP) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "autoreset = " + std::to_string(o.autoreset) + " is not a rover_autoreset (0 next step, 1 same step)");
        }
        *out = make_batch(m, o.abstraction, n, o.mode, o.autoreset);
    });
}

int rover_batch_step_ext(rover_batch *batch, const rover_batch_step_args *args) {
    return guard(__func__, [&] {
        rover_batch &b = require(batch, "batch");
        const rover_batch_step_args &a = require(args, "args");
        check_struct_version(a.version, ROVER_BATCH_STEP_ARGS_VERSION, "rover_batch_step_args");
        do_step(b, a.actions, a.n, a.obs, a.abstract_states, a.rewards, a.terminated, a.episode_returns, a.final_obs);
    });
}

int rover_batch_truncate(rover_batch *batch, const uint8_t *mask, size_t n) {
    return guard(__func__, [&] {
        rover_batch &b = require(batch, "batch");
        require(mask, "mask");
        if (n != b.sims.size()) {
            fail(ROVER_E_INVALID_ARGUMENT, "n = " + std::to_string(n) + " differs from the batch size " + std::to_string(b.sims.size()));
        }
        if (!b.was_reset) fail(ROVER_E_STATE, "the batch was never reset; call rover_batch_reset() first");
        if (b.autoreset != ROVER_AUTORESET_NEXT_STEP) {
            fail(ROVER_E_STATE, "rover_batch_truncate needs a NEXT_STEP batch: a SAME_STEP batch restarts an episode "
                                "within the step that ends it");
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (mask[i]) b.pending_reset[i] = 1;
        }
    });
}

}  // extern "C"
