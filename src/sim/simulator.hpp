// One rover day: the state, the four primitive actions, the investigate
// macro-action and the two-action decision. docs/model.md is the
// specification; every rule below is stated there.
//
// The simulator is header-only so that evaluation and learning loops inline
// the step: it is the hot path of the library.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "sim/model.hpp"
#include "sim/rng.hpp"

namespace rover {

enum class Action : int { leave = 0, picture = 1, spectrometer = 2, wait = 3 };
enum class Choice : int { leave = 0, investigate = 1 };

// The largest candidate_sites (params_list.hpp; ROVER_MAX_CANDIDATES).
inline constexpr int kMaxCandidates = 8;

struct State {
    double time;     // hours remaining
    double battery;  // Ah
    int storage;     // free units
    // The difficulty the rover observes, 0 easy, 1 medium, 2 hard: the
    // site's own, or with hidden_difficulty the arrival indication. Every
    // reader of the observation (policies, abstraction) reads this one.
    int difficulty;
    int importance;  // 0..9
    int pictures;    // 0..2
    bool spectrometer;
    bool at_site;    // false only after the day ended during a traversal
    // The site's true difficulty, which the spectrometer's success depends on.
    int site_difficulty;
    // The belief's inputs (docs/model.md, "Hidden difficulty"): completed
    // spectrometer runs at this site without / with satisfactory data
    // (counted only with hidden_difficulty, so that the base model's saved
    // states stay as they were), and whether this is the start site, whose
    // difficulty the rover knows.
    std::uint32_t failed_runs;
    std::uint32_t good_runs;
    bool start_site;
};

// A candidate next site, drawn when a leave starts (docs/model.md, "Candidate sites").
struct Candidate {
    double traverse_time;
    int importance;
    int difficulty;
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
        s_.site_difficulty = m_->start_difficulty;
        s_.failed_runs = 0;
        s_.good_runs = 0;
        s_.start_site = true;
        total_ = 0.0;
        steps_ = 0;
        done_ = false;
        choosing_ = false;
    }

    // Between depart() and drive_to(): the candidates are drawn, the rover
    // has not moved.
    bool choosing() const { return choosing_; }
    int candidate_count() const { return m_->candidate_sites; }
    const Candidate &candidate(int c) const { return cand_[c]; }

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
                if (m_->base_leave) {
                    // The base model's leave, which is draw_candidates() and
                    // drive() with one candidate and no variant, written out:
                    // the general path costs about a sixth more per episode.
                    double tau = m_->traverse_time_min + m_->traverse_time_span * rng_.uniform();
                    int importance = static_cast<int>(rng_.below(10));
                    int difficulty = static_cast<int>(rng_.below(3));
                    r = site_value();
                    s_.at_site = false;
                    if (advance(tau, m_->traverse_energy_rate * tau, 0.0)) {
                        s_.at_site = true;
                        s_.importance = importance;
                        s_.difficulty = difficulty;
                        s_.site_difficulty = difficulty;
                        s_.pictures = 0;
                        s_.spectrometer = false;
                        s_.start_site = false;
                    }
                    break;
                }
                r = leave_variant();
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
                bool success = rng_.uniform() < m_->spectrometer_success[s_.site_difficulty];
                if (advance(tau, m_->spectrometer_energy, 0.0)) {
                    if (success) s_.spectrometer = true;
                    if (__builtin_expect(m_->hidden_difficulty != 0, 0)) ++(success ? s_.good_runs : s_.failed_runs);
                }
                break;
            }
            case Action::wait:
                wait();
                break;
        }
        return finish(r);
    }

    // Starts a leave with the choice of the candidate (rover_sim_depart):
    // if the drive is affordable, draws the candidates and returns true with
    // the rover choosing; otherwise takes the wait step(leave) would take.
    // The caller guarantees !done() and !choosing().
    bool depart(double *reward) {
        if (!affordable(m_->traverse_energy_max)) {
            *reward = step(Action::leave);
            return false;
        }
        draw_candidates();
        choosing_ = true;
        *reward = 0.0;
        return true;
    }

    // The drive of a departed leave to candidate c < candidate_count(): one
    // primitive step. The caller guarantees choosing().
    double drive_to(int c) {
        ++steps_;
        choosing_ = false;
        return finish(drive(c));
    }

    // The most important candidate, the lowest index among equals.
    int default_candidate() const {
        int best = 0;
        for (int c = 1; c < m_->candidate_sites; ++c) {
            if (cand_[c].importance > cand_[best].importance) best = c;
        }
        return best;
    }

    // The posterior over the current site's difficulty (docs/model.md,
    // "Hidden difficulty", to the letter).
    std::array<double, 3> belief() const {
        std::array<double, 3> w{0.0, 0.0, 0.0};
        if (s_.start_site) {
            w[static_cast<std::size_t>(s_.site_difficulty)] = 1.0;
            return w;
        }
        const double q = m_->difficulty_indication_accuracy;
        const double o = (1.0 - q) / 2.0;
        for (int d = 0; d < 3; ++d) w[static_cast<std::size_t>(d)] = d == s_.difficulty ? q : o;
        normalise(w);
        for (std::uint32_t n = 0; n < s_.failed_runs; ++n) {
            for (int d = 0; d < 3; ++d) w[static_cast<std::size_t>(d)] *= 1.0 - m_->spectrometer_success[d];
            normalise(w);
        }
        for (std::uint32_t n = 0; n < s_.good_runs; ++n) {
            for (int d = 0; d < 3; ++d) w[static_cast<std::size_t>(d)] *= m_->spectrometer_success[d];
            normalise(w);
        }
        return w;
    }

private:
    static void normalise(std::array<double, 3> &w) {
        const double t = (w[0] + w[1]) + w[2];
        for (double &x : w) x /= t;
    }

    // The reward of the day's end and the running total, after every step.
    double finish(double r) {
        if (done_) {
            // The data of the site the rover is at when the day ends count,
            // as if it left: they are sent at the communication.
            r += site_value();
            s_.at_site = false;
        }
        total_ += r;
        return r;
    }

    // The leave of a model with a variant, out of line so that the base
    // model's step loop stays as compact as it was.
    [[gnu::noinline, gnu::cold]] double leave_variant() {
        draw_candidates();
        return drive(default_candidate());
    }

    // The candidates of a leave, in the order docs/model.md gives; with one
    // candidate and no correlation, the base model's three draws.
    void draw_candidates() {
        const int k = m_->candidate_sites;
        const double rho = m_->candidate_importance_correlation;
        for (int c = 0; c < k; ++c) {
            Candidate &n = cand_[c];
            n.traverse_time = m_->traverse_time_min + m_->traverse_time_span * rng_.uniform();
            n.importance = static_cast<int>(rng_.below(10));
            n.difficulty = static_cast<int>(rng_.below(3));
            if (rho > 0.0 && rng_.uniform() < rho) n.importance = s_.importance;
        }
    }

    // The drive to candidate c (its reward: the site left); the caller has
    // counted the step and finishes it.
    double drive(int c) {
        const Candidate n = cand_[c];
        int seen = n.difficulty;
        if (m_->hidden_difficulty) {
            // Right with probability q, each wrong value with (1 - q) / 2.
            const double q = m_->difficulty_indication_accuracy;
            const double u = rng_.uniform();
            if (u >= q) seen = (n.difficulty + (u < q + (1.0 - q) / 2.0 ? 1 : 2)) % 3;
        }
        const double tau = n.traverse_time;
        double r = site_value();
        s_.at_site = false;
        if (advance(tau, m_->traverse_energy_rate * tau, 0.0)) {
            s_.at_site = true;
            s_.importance = n.importance;
            s_.difficulty = seen;
            s_.site_difficulty = n.difficulty;
            s_.pictures = 0;
            s_.spectrometer = false;
            s_.failed_runs = 0;
            s_.good_runs = 0;
            s_.start_site = false;
        }
        return r;
    }

public:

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
        choosing_ = false;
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
    bool choosing_ = false;
    std::array<Candidate, kMaxCandidates> cand_{};
};

}  // namespace rover
