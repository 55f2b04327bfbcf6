// Progress of long work on standard error, with the elapsed time and an
// estimate of the time left: one line such as
//   learning: 120000 / 1000000 episodes (12%), 0:03 elapsed, ETA 0:22
// On a terminal the line is rewritten in place, at most ten times a second;
// when standard error is not a terminal nothing is shown unless asked for
// (Mode::always: a plain line at most every five seconds, so that a log
// stays short), and Mode::never (--quiet) shows nothing anywhere.
//
// Header-only and dependency-free on purpose: the rover-mdp command and
// rover-mdp-sweep-mpi (which link only the public C API) share this one
// definition of the line, its pace and its estimate.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

namespace rover::util::progress {

enum class Mode { automatic, always, never };

// The process-wide state of the one progress line.
struct Line {
    std::mutex mutex;
    Mode mode = Mode::automatic;
    bool tty = isatty(STDERR_FILENO) == 1;
    bool shown = false;  // a line is on the terminal now (tty only)
};

inline Line &line() {
    static Line l;
    return l;
}

inline void set_mode(Mode m) {
    std::lock_guard<std::mutex> lock(line().mutex);
    line().mode = m;
}

// Whether progress is shown at all: on a terminal by default, anywhere when
// asked for, nowhere with --quiet.
inline bool enabled() {
    Line &l = line();
    std::lock_guard<std::mutex> lock(l.mutex);
    return l.mode == Mode::always || (l.mode == Mode::automatic && l.tty);
}

// Erases the line on the terminal; the caller holds line().mutex. Messages
// call it before printing so that an error never lands after a half line.
inline void erase_locked() {
    Line &l = line();
    if (l.shown) std::fputs("\r\033[K", stderr);
    l.shown = false;
}

// Writes the text as the progress line (nothing when progress is off).
inline void show(const std::string &text) {
    Line &l = line();
    std::lock_guard<std::mutex> lock(l.mutex);
    if (!(l.mode == Mode::always || (l.mode == Mode::automatic && l.tty))) return;
    if (l.tty) {
        std::fprintf(stderr, "\r\033[K%s", text.c_str());
        l.shown = true;
    } else {
        std::fprintf(stderr, "%s\n", text.c_str());
    }
    std::fflush(stderr);
}

// Clears the progress line (a no-op when none is shown).
inline void clear() {
    Line &l = line();
    std::lock_guard<std::mutex> lock(l.mutex);
    erase_locked();
    std::fflush(stderr);
}

// A duration as m:ss, or h:mm:ss from an hour on; "--:--" when unknown.
inline std::string duration(double seconds) {
    if (!(seconds >= 0.0) || seconds > 1e8) return "--:--";
    const auto s = static_cast<unsigned long long>(seconds + 0.5);
    char buf[48];
    if (s >= 3600) {
        std::snprintf(buf, sizeof buf, "%llu:%02llu:%02llu", s / 3600, s / 60 % 60, s % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%llu:%02llu", s / 60, s % 60);
    }
    return buf;
}

// One piece of long work: `total` units (episodes, cells, or 1 for a
// fraction). update() may be called from any thread and as often as the
// work likes: it prints only when the pace allows. The estimate assumes the
// remaining units go at the mean pace so far.
class Meter {
public:
    // unit: "episodes", "cells"...; empty: the line shows the percentage only.
    Meter(std::string label, double total, std::string unit = "")
        : label_(std::move(label)), unit_(std::move(unit)), total_(total), start_(Clock::now()) {}
    ~Meter() { finish(); }
    Meter(const Meter &) = delete;
    Meter &operator=(const Meter &) = delete;

    // Sets the work done so far; detail (such as "recent mean return 12.3")
    // is appended to the line.
    void update(double done, const std::string &detail = "") {
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = done;
        const Clock::time_point now = Clock::now();
        const double since = std::chrono::duration<double>(now - last_).count();
        const bool tty = line().tty;
        if (printed_ && since < (tty ? 0.1 : 5.0) && done < total_) return;
        if (printed_ && done == shown_done_ && detail == shown_detail_) return;  // nothing new to show
        if (!enabled()) return;
        last_ = now;
        printed_ = true;
        shown_done_ = done;
        shown_detail_ = detail;
        show(text(std::chrono::duration<double>(now - start_).count(), detail));
    }

    // Work done before this run (a resumed learner's episodes): counted in
    // the line, left out of the pace the estimate assumes.
    void start_from(double done) {
        std::lock_guard<std::mutex> lock(mutex_);
        base_ = done_ = done;
    }

    // Adds to the work done.
    void add(double n, const std::string &detail = "") {
        double d;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            d = done_ + n;
        }
        update(d, detail);
    }

    // A new label for the next stage of the same work ("solving", "simulating").
    void relabel(std::string label) {
        std::lock_guard<std::mutex> lock(mutex_);
        label_ = std::move(label);
        printed_ = false;
    }

    // Clears the line; the destructor does it too.
    void finish() {
        if (finished_) return;
        finished_ = true;
        clear();
    }

    // The line for `elapsed` seconds into the work.
    std::string text(double elapsed, const std::string &detail) const {
        const double fraction = total_ > 0.0 ? done_ / total_ : 1.0;
        char buf[160];
        std::string t = label_ + ": ";
        if (!unit_.empty()) {
            std::snprintf(buf, sizeof buf, "%.0f / %.0f %s ", done_, total_, unit_.c_str());
            t += buf;
        }
        std::snprintf(buf, sizeof buf, unit_.empty() ? "%.0f%%" : "(%.0f%%)", 100.0 * fraction);
        t += buf;
        t += ", " + duration(elapsed) + " elapsed, ETA ";
        if (fraction >= 1.0) {
            t += "0:00";
        } else {
            t += done_ > base_ ? duration(elapsed * (total_ - done_) / (done_ - base_)) : "--:--";
        }
        if (!detail.empty()) t += ", " + detail;
        return t;
    }

private:
    using Clock = std::chrono::steady_clock;
    std::mutex mutex_;
    std::string label_, unit_, shown_detail_;
    double total_, done_ = 0.0, base_ = 0.0, shown_done_ = -1.0;
    Clock::time_point start_, last_{};
    bool printed_ = false, finished_ = false;
};

}  // namespace rover::util::progress
