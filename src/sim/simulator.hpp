// One rover day: the state, the four primitive actions, the investigate
// macro-action and the two-action decision. docs/model.md is the
// specification; every rule below is stated there.
//
// The simulator is header-only so that evaluation and learning loops inline
// the step: it is the hot path of the library.
#pragma once

#include <algorithm>
#include <cstdint>

#include "sim/model.hpp"
#include "sim/rng.hpp"

namespace rover {

enum class Action : int { leave = 0, picture = 1, spectrometer = 2, wait = 3 };
enum class Choice : int { leave = 0, investigate = 1 };

struct State {
    double time;     // hours remaining
    double battery;  // Ah
    int storage;     // free units
    int difficulty;  // 0 easy, 1 medium, 2 hard
    int importance;  // 0..9
    int pictures;    // 0..2
    bool spectrometer;
    bool at_site;    // false only after the day ended during a traversal
};

// Everything a simulator's future depends on besides its model: restoring a
// Snapshot into a simulator of the same model continues exactly as the
// simulator it was taken from (rover_sim_save_state / rover_sim_restore_state).
struct Snapshot {
    State state;
    Rng::Raw rng;
    double total;
    std::uint64_t steps;
    std::uint64_t seed;
    std::uint64_t episode;
    bool done;
};

class Simulator {
public:
    explicit Simulator(ModelPtr model, std::uint64_t seed = 0) : keep_(std::move(model)), m_(keep_.get()) {
        reset(seed, 0);
    }

    const Model &model() const { return *m_; }
    const ModelPtr &model_ptr() const { return keep_; }
    const State &state() const { return s_; }
    bool done() const { return done_; }
    double total_reward() const { return total_; }
    std::uint64_t steps() const { return steps_; }
    std::uint64_t seed() const { return seed_; }
    std::uint64_t episode() const { return episode_; }

    void reset(std::uint64_t seed, std::uint64_t episode) {
        seed_ = seed;
        episode_ = episode;
        rng_.seed(seed, episode, Stream::environment);
        s_.time = m_->day_length;
        s_.battery = m_->battery_initial;
        s_.storage = m_->storage_capacity;
        s_.difficulty = m_->start_difficulty;
        s_.importance = m_->start_importance;
        s_.pictures = 0;
        s_.spectrometer = false;
        s_.at_site = true;
        total_ = 0.0;
        steps_ = 0;
        done_ = false;
    }

    // Non-short-circuit operators: both comparisons are cheap, and a branch
    // on data this unpredictable costs more than evaluating them.
    bool in_window() const { return (s_.time <= m_->window_high) & (s_.time >= m_->window_low); }

    // Inside the solar window the battery is full whatever an action uses;
    // outside it an action starts only if the battery holds its largest cost.
    bool affordable(double energy) const { return in_window() | (s_.battery >= energy); }

    double site_value() const {
        return s_.at_site ? s_.importance * m_->reward[s_.pictures][s_.spectrometer ? 1 : 0] : 0.0;
    }

    // One primitive step; the caller guarantees !done(). Returns its reward.
    double step(Action a) {
        ++steps_;
        double r = 0.0;
        switch (a) {
            case Action::leave: {
                if (!affordable(m_->traverse_energy_max)) {
                    wait();
                    break;
                }
                double tau = m_->traverse_time_min + m_->traverse_time_span * rng_.uniform();
                int importance = static_cast<int>(rng_.below(10));
                int difficulty = static_cast<int>(rng_.below(3));
                r = site_value();
                s_.at_site = false;
                if (advance(tau, m_->traverse_energy_rate * tau, 0.0)) {
                    s_.at_site = true;
                    s_.importance = importance;
                    s_.difficulty = difficulty;
                    s_.pictures = 0;
                    s_.spectrometer = false;
                }
                break;
            }
            case Action::picture: {
                if (s_.storage == 0 || !affordable(m_->picture_energy)) {
                    wait();
                    break;
                }
                double tau = m_->picture_time_min + m_->picture_time_span * rng_.uniform();
                bool fills = rng_.uniform() < m_->picture_storage_probability;
                if (advance(tau, m_->picture_energy, 0.0)) {
                    s_.pictures = std::min(s_.pictures + 1, 2);
                    if (fills) --s_.storage;
                }
                break;
            }
            case Action::spectrometer: {
                if (!affordable(m_->spectrometer_energy)) {
                    wait();
                    break;
                }
                double tau = m_->spectrometer_time_min + m_->spectrometer_time_span * rng_.uniform();
                bool success = rng_.uniform() < m_->spectrometer_success[s_.difficulty];
                if (advance(tau, m_->spectrometer_energy, 0.0) && success) s_.spectrometer = true;
                break;
            }
            case Action::wait:
                wait();
                break;
        }
        if (done_) {
            // The data of the site the rover is at when the day ends count,
            // as if it left: they are sent at the communication.
            r += site_value();
            s_.at_site = false;
        }
        total_ += r;
        return r;
    }

    // Two pictures, then spectrometer runs until the data are satisfactory.
    double investigate(std::uint32_t *steps_taken = nullptr) {
        double r = 0.0;
        std::uint32_t n = 0;
        while (!done_ && s_.pictures < 2 && s_.storage > 0) {
            r += step(Action::picture);
            ++n;
        }
        int runs = 0;
        const int max_runs = m_->max_spectrometer_runs;
        while (!done_ && !s_.spectrometer && (max_runs == 0 || runs < max_runs)) {
            if (affordable(m_->spectrometer_energy)) ++runs;
            r += step(Action::spectrometer);
            ++n;
        }
        if (steps_taken) *steps_taken = n;
        return r;
    }

    // Leave, waiting first if the battery cannot pay for the drive.
    double leave() {
        double r = 0.0;
        while (!done_) {
            bool drives = affordable(m_->traverse_energy_max);
            r += step(Action::leave);
            if (drives) break;
        }
        return r;
    }

    double decide(Choice c) {
        double r = 0.0;
        if (c == Choice::investigate) r += investigate();
        r += leave();
        return r;
    }

    // Moves the random stream to the start of (seed, episode) and nothing
    // else: a planner branching from a restored state samples a fresh future.
    void reseed(std::uint64_t seed, std::uint64_t episode) {
        seed_ = seed;
        episode_ = episode;
        rng_.seed(seed, episode, Stream::environment);
    }

    Snapshot snapshot() const { return {s_, rng_.raw(), total_, steps_, seed_, episode_, done_}; }

    // The caller validates the snapshot against this model first.
    void restore(const Snapshot &x) {
        s_ = x.state;
        rng_.set_raw(x.rng);
        total_ = x.total;
        steps_ = x.steps;
        seed_ = x.seed;
        episode_ = x.episode;
        done_ = x.done;
    }

private:
    void wait() { advance(m_->wait_time, 0.0, m_->wait_recharge_rate); }

    // Moves the clock by tau hours, with the action's energy spread evenly
    // over its duration and the given recharge rate applying outside the
    // solar window; inside the window the battery is full. Returns false if
    // the day ended first.
    bool advance(double tau, double energy, double recharge) {
        const double t0 = s_.time;
        const double t1 = t0 > tau ? t0 - tau : 0.0;
        const double cap = m_->battery_capacity;
        double b = s_.battery;
        // The net rate is needed only for the parts outside the window.
        if (t0 > m_->window_high) {  // morning part
            const double net = recharge - energy / tau;
            double len = t0 - std::max(t1, m_->window_high);
            b = std::clamp(b + net * len, 0.0, cap);
        }
        if (t0 >= m_->window_low && t1 <= m_->window_high) b = cap;  // touches the window
        if (t1 < m_->window_low) {  // afternoon part
            const double net = recharge - energy / tau;
            double len = std::min(t0, m_->window_low) - t1;
            b = std::clamp(b + net * len, 0.0, cap);
        }
        s_.battery = b;
        s_.time = t1;
        if (t0 <= tau) {
            done_ = true;
            return false;
        }
        return true;
    }

    ModelPtr keep_;
    const Model *m_;
    Rng rng_;
    State s_{};
    double total_ = 0.0;
    std::uint64_t steps_ = 0;
    std::uint64_t seed_ = 0;
    std::uint64_t episode_ = 0;
    bool done_ = false;
};

}  // namespace rover
