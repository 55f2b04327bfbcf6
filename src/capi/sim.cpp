// C API: rover_sim_*.
#include "capi/capi.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

using namespace rover;
using namespace rover::capi;

namespace {

void check_live(const Simulator &s) {
    if (s.done()) fail(ROVER_E_STATE, "the episode is over; call rover_sim_reset() or rover_sim_reset_next() first");
    if (s.choosing()) {
        fail(ROVER_E_STATE, "the rover is choosing among candidate sites (rover_sim_depart): call rover_sim_leave_to() first");
    }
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

// rover_sim_state layout, format 1 (private: callers see only words[]):
//   0 tag | version << 32       1 model fingerprint
//   2 time (IEEE-754 bits)      3 battery (bits)
//   4 storage | difficulty << 32 | importance << 40 | pictures << 48 | flags << 56
//   5 total reward (bits)       6 steps      7 seed      8 episode
//   9 PCG state                 10 PCG increment
//   11 hidden_difficulty models only (else zero): site difficulty | start site << 8 |
//      failed runs << 16 (24 bits) | satisfactory runs << 40 (24 bits)
//   12..14 zero (room for later formats)    15 checksum of words 0..14
constexpr std::uint64_t kStateTag = 0x54535652u;  // "RVST"
constexpr std::uint64_t kStateVersion = 1;
constexpr int kChecksumWord = ROVER_SIM_STATE_WORDS - 1;
constexpr std::uint64_t kFlagSpectrometer = 1, kFlagAtSite = 2, kFlagDone = 4;

std::uint64_t bits_of(double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

double double_of(std::uint64_t b) {
    double x;
    std::memcpy(&x, &b, sizeof x);
    return x;
}

std::uint64_t checksum(const std::uint64_t *w) {
    std::uint64_t h = 0x6A09E667F3BCC908ull;
    for (int i = 0; i < kChecksumWord; ++i) h = splitmix64(h ^ w[i]);
    return h;
}

// The fingerprint hashes every parameter name and value (hundreds of bytes);
// a planner saves states far more often than it changes models, so the last
// model's fingerprint is remembered per thread. The weak pointer keeps the
// control block alive, so a new model can never be taken for the old one.
std::uint64_t fingerprint_of(const ModelPtr &model) {
    thread_local std::weak_ptr<const Model> last;
    thread_local std::uint64_t last_fp = 0;
    if (last.expired() || last.owner_before(model) || model.owner_before(last)) {
        last_fp = model->params.fingerprint();
        last = model;
    }
    return last_fp;
}

void invalid_state(const std::string &why) {
    fail(ROVER_E_INVALID_ARGUMENT, "argument 'state' is not a saved simulator state: " + why);
}

Snapshot unpack(const std::uint64_t *w, const Simulator &sim) {
    if ((w[0] & 0xFFFFFFFFu) != kStateTag) invalid_state("wrong tag (not written by rover_sim_save_state)");
    if ((w[0] >> 32) != kStateVersion) {
        invalid_state("format version " + std::to_string(w[0] >> 32) + ", this library reads version " +
                      std::to_string(kStateVersion));
    }
    if (checksum(w) != w[kChecksumWord]) invalid_state("checksum mismatch (the value was altered)");
    for (int i = 12; i < kChecksumWord; ++i) {
        if (w[i] != 0) invalid_state("reserved word " + std::to_string(i) + " is not zero");
    }
    std::uint64_t fp = fingerprint_of(sim.model_ptr());
    if (w[1] != fp) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "the state was saved under model fingerprint %016llx, this simulator's model is %016llx",
                      static_cast<unsigned long long>(w[1]), static_cast<unsigned long long>(fp));
        fail(ROVER_E_MISMATCH, buf);
    }
    const Model &m = sim.model();
    if (!m.hidden_difficulty && w[11] != 0) invalid_state("reserved word 11 is not zero");
    Snapshot x{};
    x.state.time = double_of(w[2]);
    x.state.battery = double_of(w[3]);
    x.state.storage = static_cast<int>(static_cast<std::uint32_t>(w[4]));
    x.state.difficulty = static_cast<int>((w[4] >> 32) & 0xFF);
    x.state.importance = static_cast<int>((w[4] >> 40) & 0xFF);
    x.state.pictures = static_cast<int>((w[4] >> 48) & 0xFF);
    std::uint64_t flags = w[4] >> 56;
    x.state.spectrometer = (flags & kFlagSpectrometer) != 0;
    x.state.at_site = (flags & kFlagAtSite) != 0;
    if (m.hidden_difficulty) {
        x.state.site_difficulty = static_cast<int>(w[11] & 0xFF);
        x.state.start_site = ((w[11] >> 8) & 0xFF) != 0;
        x.state.failed_runs = static_cast<std::uint32_t>((w[11] >> 16) & 0xFFFFFF);
        x.state.good_runs = static_cast<std::uint32_t>((w[11] >> 40) & 0xFFFFFF);
        if (x.state.site_difficulty > 2 || ((w[11] >> 8) & 0xFF) > 1) invalid_state("hidden site fields out of range");
    } else {
        x.state.site_difficulty = x.state.difficulty;
    }
    x.done = (flags & kFlagDone) != 0;
    x.total = double_of(w[5]);
    x.steps = w[6];
    x.seed = w[7];
    x.episode = w[8];
    x.rng = {w[9], w[10]};
    // The checksum catches accidents; these ranges keep a forged value from
    // putting the simulator where no sequence of actions could.
    if (!(x.state.time >= 0.0 && x.state.time <= m.day_length)) invalid_state("time outside [0, day_length]");
    if (!(x.state.battery >= 0.0 && x.state.battery <= m.battery_capacity)) {
        invalid_state("battery outside [0, battery_capacity]");
    }
    if (x.state.storage < 0 || x.state.storage > m.storage_capacity) invalid_state("storage outside [0, capacity]");
    if (x.state.difficulty > 2 || x.state.importance > 9 || x.state.pictures > 2) {
        invalid_state("site fields out of range");
    }
    if (flags & ~(kFlagSpectrometer | kFlagAtSite | kFlagDone)) invalid_state("unknown flags");
    if (!x.state.at_site && !x.done) invalid_state("away from a site before the day is over");
    if (!std::isfinite(x.total)) invalid_state("total reward is not finite");
    if ((x.rng.increment & 1u) == 0) invalid_state("random stream increment is even");
    return x;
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

int rover_sim_clone(rover_sim **out, const rover_sim *sim) {
    return guard(__func__, [&] {
        require(out, "out");
        *out = new rover_sim{require(sim, "sim").sim};
    });
}

int rover_sim_save_state(const rover_sim *sim, rover_sim_state *out) {
    return guard(__func__, [&] {
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out");
        if (s.choosing()) {
            fail(ROVER_E_STATE, "the rover is choosing among candidate sites: its candidates cannot be saved "
                                "(call rover_sim_leave_to() first, or rover_sim_clone())");
        }
        const Snapshot x = s.snapshot();
        std::uint64_t w[ROVER_SIM_STATE_WORDS] = {};
        w[0] = kStateTag | (kStateVersion << 32);
        w[1] = fingerprint_of(s.model_ptr());
        w[2] = bits_of(x.state.time);
        w[3] = bits_of(x.state.battery);
        std::uint64_t flags = (x.state.spectrometer ? kFlagSpectrometer : 0) | (x.state.at_site ? kFlagAtSite : 0) |
                              (x.done ? kFlagDone : 0);
        w[4] = static_cast<std::uint32_t>(x.state.storage) | static_cast<std::uint64_t>(x.state.difficulty) << 32 |
               static_cast<std::uint64_t>(x.state.importance) << 40 |
               static_cast<std::uint64_t>(x.state.pictures) << 48 | flags << 56;
        w[5] = bits_of(x.total);
        w[6] = x.steps;
        w[7] = x.seed;
        w[8] = x.episode;
        w[9] = x.rng.state;
        w[10] = x.rng.increment;
        if (s.model().hidden_difficulty) {
            // 24 bits per count: a day holds far fewer runs than 2^24.
            w[11] = static_cast<std::uint64_t>(x.state.site_difficulty) |
                    static_cast<std::uint64_t>(x.state.start_site ? 1 : 0) << 8 |
                    static_cast<std::uint64_t>(std::min<std::uint32_t>(x.state.failed_runs, 0xFFFFFF)) << 16 |
                    static_cast<std::uint64_t>(std::min<std::uint32_t>(x.state.good_runs, 0xFFFFFF)) << 40;
        }
        w[kChecksumWord] = checksum(w);
        std::memcpy(out->words, w, sizeof w);
    });
}

int rover_sim_reseed(rover_sim *sim, uint64_t seed, uint64_t episode) {
    return guard(__func__, [&] { require(sim, "sim").sim.reseed(seed, episode); });
}

int rover_sim_restore_state(rover_sim *sim, const rover_sim_state *state) {
    return guard(__func__, [&] {
        Simulator &s = require(sim, "sim").sim;
        s.restore(unpack(require(state, "state").words, s));
    });
}

}  // extern "C"
