// Internals shared by the C API files: the handle structs and the exception
// barrier every entry point goes through.
#pragma once

#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "eval/evaluate.hpp"
#include "io/policy_io.hpp"
#include "learn/learner.hpp"
#include "util/error.hpp"
#include "policy/abstraction.hpp"
#include "policy/policy.hpp"
#include "rover-mdp/rover.h"
#include "sim/model.hpp"
#include "sim/simulator.hpp"

struct rover_model {
    rover::ModelPtr model;  // replaced, never mutated, by setters: snapshots stay valid
};

struct rover_sim {
    rover::Simulator sim;
};

struct rover_abstraction {
    rover::Abstraction abstraction;
};

struct rover_policy {
    rover::Policy policy;
};

struct rover_learner {
    std::unique_ptr<rover::Learner> learner;
    rover_progress_fn progress = nullptr;
    std::uint64_t every = 0;
    std::uint64_t eval_episodes = 0;
    void *user_data = nullptr;
};

struct rover_batch {
    rover::ModelPtr model;
    std::optional<rover::Abstraction> abstraction;
    std::vector<rover::Simulator> sims;
    std::vector<std::uint8_t> pending_reset;  // next-step autoreset
    int mode;
    int autoreset = ROVER_AUTORESET_NEXT_STEP;
    bool was_reset = false;
};

namespace rover::capi {

// Stores the message for rover_last_error(); never throws, never allocates.
extern thread_local char last_error[2048];
void set_error(const char *message) noexcept;
void set_error(const char *function, const char *message) noexcept;

template <class T>
T &require(T *p, const char *name) {
    if (!p) fail(ROVER_E_INVALID_ARGUMENT, std::string("argument '") + name + "' is NULL");
    return *p;
}

// The exception barrier: runs body, turns every exception into a status and
// a message naming the function. No exception leaves it.
template <class Body>
int guard(const char *function, Body &&body) noexcept {
    try {
        body();
        return ROVER_OK;
    } catch (const rover::Error &e) {
        set_error(function, e.what());
        return e.status();
    } catch (const std::bad_alloc &) {
        set_error(function, "out of memory");
        return ROVER_E_NO_MEMORY;
    } catch (const std::exception &e) {
        set_error(function, e.what());
        return ROVER_E_INTERNAL;
    } catch (...) {
        set_error(function, "unknown internal error");
        return ROVER_E_INTERNAL;
    }
}

void check_episodes(std::uint64_t episodes, std::uint64_t min_episodes = 1);
// Versioned structs (options, reports, step arguments): 1..known are read,
// anything else (0: never initialised; above: newer headers than this
// library) is refused with a message naming both. A struct at a version
// above 1 is longer than its version-1 layout: a reader copies only the
// members of the caller's version (an older caller's struct is shorter).
void check_struct_version(unsigned version, unsigned known, const char *type);

// The one body of every *_options_init: the library's defaults (the
// struct's _INIT macro) written over the caller's struct up to the size of
// the caller's version, then that version. `sizes[v - 1]` is the struct's
// size at version v, so a struct of N versions lists N sizes and the last
// is sizeof(T).
template <class T, std::size_t N>
void init_options(T *opts, unsigned version, const T &defaults, const std::size_t (&sizes)[N], const char *type) {
    static_assert(std::is_trivially_copyable<T>::value, "an options struct is plain data");
    require(opts, "opts");
    check_struct_version(version, static_cast<unsigned>(N), type);
    std::memcpy(static_cast<void *>(opts), &defaults, sizes[version - 1]);
    opts->version = version;
}
void check_threads(std::uint32_t threads);
// Copies an io::LoadReport into the caller's struct (already version-checked).
void fill_report(const io::LoadReport &from, rover_load_report &to) noexcept;
void to_c(const Summary &s, rover_summary &out);
Summary from_c(const rover_summary &s, const char *name);

}  // namespace rover::capi
