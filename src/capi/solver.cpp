// C API: rover_solver_* and rover_policy_act (experimental tier).
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/solver.h"

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <optional>

#include "capi/capi.hpp"
#include "io/solver_io.hpp"
#include "solver/approx_values.hpp"
#include "solver/solver.hpp"
#include "util/save_path.hpp"

using namespace rover;
using namespace rover::capi;

struct rover_solver {
    ModelPtr model;
    SolverOptions options;
    SolutionPtr solution;
    double seconds = 0.0;
    std::optional<Summary> lower;
    double lookahead_steps[2] = {0.0, 0.0};  // 0: the default
    ApproxValuesPtr lookahead;               // the value pass, once run
};

namespace {

// Version 1 of the struct ends before belief_runs: a version 1 caller's
// struct is read (and written) only up to its own last field.
constexpr unsigned kSolverOptionsV1 = 1;

SolverOptions from_c(const rover_solver_options &o) {
    if (o.version != ROVER_SOLVER_OPTIONS_VERSION && o.version != kSolverOptionsV1) {
        fail(ROVER_E_INVALID_ARGUMENT, "opts->version = " + std::to_string(o.version) +
                                           " is neither ROVER_SOLVER_OPTIONS_VERSION (" +
                                           std::to_string(ROVER_SOLVER_OPTIONS_VERSION) + ") nor 1");
    }
    if (o.actions != ROVER_SOLVER_MACRO && o.actions != ROVER_SOLVER_PRIMITIVE) {
        fail(ROVER_E_INVALID_ARGUMENT, "opts->actions = " + std::to_string(o.actions) +
                                           " is neither ROVER_SOLVER_MACRO (0) nor ROVER_SOLVER_PRIMITIVE (1)");
    }
    check_threads(o.threads);
    SolverOptions s;
    s.actions = o.actions == ROVER_SOLVER_MACRO ? ActionSet::macro : ActionSet::primitive;
    s.time_step = o.time_step;
    s.battery_step = o.battery_step;
    s.threads = o.threads;
    s.memory_limit = o.memory_limit;
    if (o.version >= 2) {
        if (o.belief_runs < 1 || o.belief_runs > 64) {
            fail(ROVER_E_INVALID_ARGUMENT, "opts->belief_runs = " + std::to_string(o.belief_runs) + " is outside [1, 64]");
        }
        s.belief_runs = static_cast<int>(o.belief_runs);
    }
    return s;
}

const Solution &solved(const rover_solver *s) {
    const rover_solver &sv = require(s, "solver");
    if (!sv.solution) fail(ROVER_E_STATE, "the solver has not run yet (call rover_solver_run)");
    return *sv.solution;
}

// The lookahead's steps: those set, else the action set's default but never
// finer than the solve's own cells (a coarse solve stays quick).
ApproxOptions lookahead_options(const rover_solver &s) {
    ApproxOptions o;
    o.actions = s.options.actions;
    double h, a;
    default_approx_steps(o.actions, &h, &a);
    o.time_step = s.lookahead_steps[0] != 0.0 ? s.lookahead_steps[0] : std::max(h, s.options.time_step);
    o.battery_step = s.lookahead_steps[1] != 0.0 ? s.lookahead_steps[1] : std::max(a, s.options.battery_step);
    o.threads = s.options.threads;
    return o;
}

void check_lookahead_size(const rover_solver &s) {
    const std::uint64_t bytes = approx_memory_estimate(*s.model, lookahead_options(s));
    if (bytes > s.options.memory_limit) {
        fail(ROVER_E_LIMIT, "the lookahead's value table needs about " + std::to_string(bytes / 1000000) +
                                " MB, more than the limit of " + std::to_string(s.options.memory_limit / 1000000) +
                                " MB: take coarser lookahead steps");
    }
}

// The lookahead policy, its pass run first if needed.
SolverPolicy lookahead_policy(rover_solver &s) {
    solved(&s);
    if (!s.lookahead) {
        check_lookahead_size(s);
        s.lookahead = approx_values(s.model, lookahead_options(s));
    }
    SolverPolicy p{s.solution};
    p.lookahead = std::make_shared<const LookaheadPolicy>(LookaheadPolicy{s.lookahead});
    return p;
}

std::size_t cells(const Solution &s) {
    return static_cast<std::size_t>(s.grid.time_cells) * s.grid.battery_cells * s.grid.storage_levels;
}

}  // namespace

extern "C" {

int rover_solver_options_init(rover_solver_options *opts, unsigned int version) {
    return guard(__func__, [&] {
        // Version 1 ends before belief_runs: its caller's struct is shorter.
        static const std::size_t sizes[] = {offsetof(rover_solver_options, belief_runs), sizeof(rover_solver_options)};
        static_assert(ROVER_SOLVER_OPTIONS_VERSION == 2, "a new version adds its size above");
        init_options(opts, version, rover_solver_options ROVER_SOLVER_OPTIONS_INIT, sizes, "rover_solver_options");
    });
}

int rover_solver_create(rover_solver **out, const rover_model *model, const rover_solver_options *opts) {
    return guard(__func__, [&] {
        require(out, "out");
        const ModelPtr &m = require(model, "model").model;
        SolverOptions o = from_c(require(opts, "opts"));
        const std::uint64_t bytes = solver_memory_estimate(*m, o);
        if (bytes > o.memory_limit) {
            fail(ROVER_E_LIMIT, "the grid needs about " + std::to_string(bytes / 1000000) + " MB (" + std::to_string(bytes) +
                                    " bytes), more than the limit of " + std::to_string(o.memory_limit / 1000000) +
                                    " MB: take coarser steps");
        }
        *out = new rover_solver{m, o, nullptr, 0.0, std::nullopt, {0.0, 0.0}, nullptr};
    });
}

void rover_solver_destroy(rover_solver *solver) { delete solver; }

int rover_solver_options_preset(rover_solver_options *opts, int precision) {
    return guard(__func__, [&] {
        rover_solver_options &o = require(opts, "opts");
        // Validates the version and the action set before anything is written.
        const SolverOptions checked = from_c(o);
        if (precision != ROVER_SOLVER_PRECISION_DEFAULT && precision != ROVER_SOLVER_PRECISION_FINE) {
            fail(ROVER_E_INVALID_ARGUMENT, "precision = " + std::to_string(precision) +
                                               " is neither ROVER_SOLVER_PRECISION_DEFAULT (0) nor "
                                               "ROVER_SOLVER_PRECISION_FINE (1)");
        }
        const GridSteps g = solver_preset(checked.actions, precision == ROVER_SOLVER_PRECISION_FINE ? Precision::fine
                                                                                                 : Precision::standard);
        o.time_step = g.time_step;
        o.battery_step = g.battery_step;
    });
}

int rover_solver_check_save(const rover_solver *solver) {
    return guard(__func__, [&] {
        const rover_solver &s = require(solver, "solver");
        const Model &m = *s.model;
        io::check_solution_fits(solver_cells(m, s.options),
                                m.candidate_sites > 1 || m.candidate_importance_correlation > 0.0);
    });
}

int rover_solver_memory_estimate(const rover_model *model, const rover_solver_options *opts, uint64_t *out) {
    return guard(__func__, [&] {
        const ModelPtr &m = require(model, "model").model;
        SolverOptions o = from_c(require(opts, "opts"));
        require(out, "out") = solver_memory_estimate(*m, o);
    });
}

int rover_solver_run(rover_solver *solver, rover_solver_progress_fn progress, void *user_data) {
    return guard(__func__, [&] {
        rover_solver &s = require(solver, "solver");
        SolverOptions o = s.options;
        if (progress) o.progress = [&](double f) { return progress(f, user_data) == 0; };
        const auto t0 = std::chrono::steady_clock::now();
        auto sol = std::make_shared<const Solution>(solve(*s.model, o));
        s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        s.solution = std::move(sol);
        s.lower.reset();
        s.lookahead.reset();
    });
}

int rover_solver_upper(const rover_solver *solver, double *out) {
    return guard(__func__, [&] {
        const Solution &s = solved(solver);
        require(out, "out") = s.upper;
    });
}

int rover_solver_lower(rover_solver *solver, uint64_t episodes, uint64_t seed, uint32_t threads, rover_summary *out) {
    return guard(__func__, [&] {
        solved(solver);
        require(out, "out");
        check_episodes(episodes);
        check_threads(threads);
        const bool covered = lookahead_covers(*solver->model, solver->options.actions, nullptr);
        const Policy p = covered ? Policy{lookahead_policy(*solver)} : Policy{SolverPolicy{solver->solution}};
        Summary sum = evaluate(solver->model, p, episodes, seed, threads, nullptr);
        solver->lower = sum;
        to_c(sum, *out);
    });
}

int rover_solver_bracket(const rover_solver *solver, double *upper, rover_summary *lower) {
    return guard(__func__, [&] {
        const Solution &s = solved(solver);
        require(upper, "upper");
        require(lower, "lower");
        if (!solver->lower) fail(ROVER_E_STATE, "no lower bound yet (call rover_solver_lower)");
        *upper = s.upper;
        to_c(*solver->lower, *lower);
    });
}

int rover_solver_policy(const rover_solver *solver, rover_policy **out) {
    return guard(__func__, [&] {
        solved(solver);
        require(out, "out");
        *out = new rover_policy{SolverPolicy{solver->solution}};
    });
}

int rover_solver_set_lookahead(rover_solver *solver, double time_step, double battery_step) {
    return guard(__func__, [&] {
        rover_solver &s = require(solver, "solver");
        const double old[2] = {s.lookahead_steps[0], s.lookahead_steps[1]};
        s.lookahead_steps[0] = time_step;
        s.lookahead_steps[1] = battery_step;
        try {
            check_lookahead_size(s);
        } catch (...) {
            s.lookahead_steps[0] = old[0];
            s.lookahead_steps[1] = old[1];
            throw;
        }
        s.lookahead.reset();
    });
}

int rover_solver_lookahead_policy(rover_solver *solver, rover_policy **out) {
    return guard(__func__, [&] {
        rover_solver &s = require(solver, "solver");
        require(out, "out");
        SolverPolicy p = lookahead_policy(s);
        *out = new rover_policy{std::move(p)};
    });
}

int rover_solver_lookahead_stats(const rover_solver *solver, double *seconds, uint64_t *bytes, double steps[2]) {
    return guard(__func__, [&] {
        const rover_solver &s = require(solver, "solver");
        if (!s.lookahead) fail(ROVER_E_STATE, "the lookahead's value pass has not run (call rover_solver_lookahead_policy or rover_solver_lower)");
        if (seconds) *seconds = s.lookahead->seconds;
        if (bytes) *bytes = s.lookahead->bytes();
        if (steps) {
            steps[0] = s.lookahead->grid.time_step;
            steps[1] = s.lookahead->grid.battery_step;
        }
    });
}

int rover_solver_grid(const rover_solver *solver, uint32_t dims[4]) {
    return guard(__func__, [&] {
        const Solution &s = solved(solver);
        require(dims, "dims");
        dims[0] = static_cast<uint32_t>(s.grid.time_cells);
        dims[1] = static_cast<uint32_t>(s.grid.battery_cells);
        dims[2] = static_cast<uint32_t>(s.grid.storage_levels);
        dims[3] = static_cast<uint32_t>(s.grid.locals);
    });
}

int rover_solver_value(const rover_solver *solver, double *out, size_t len) {
    return guard(__func__, [&] {
        const Solution &s = solved(solver);
        require(out, "out");
        if (len < cells(s)) {
            fail(ROVER_E_INVALID_ARGUMENT, "len = " + std::to_string(len) + " is smaller than the " +
                                               std::to_string(cells(s)) + " cells of the grid");
        }
        std::copy(s.arrival_value.begin(), s.arrival_value.end(), out);
    });
}

int rover_solver_policy_table(const rover_solver *solver, uint8_t *out, size_t len) {
    return guard(__func__, [&] {
        const Solution &s = solved(solver);
        require(out, "out");
        if (len < s.policy.size()) {
            fail(ROVER_E_INVALID_ARGUMENT, "len = " + std::to_string(len) + " is smaller than the " +
                                               std::to_string(s.policy.size()) + " entries of the policy table");
        }
        std::copy(s.policy.begin(), s.policy.end(), out);
    });
}

int rover_solver_stats(const rover_solver *solver, double *seconds, uint64_t *memory_bytes) {
    return guard(__func__, [&] {
        const Solution &s = solved(solver);
        if (seconds) *seconds = solver->seconds;
        if (memory_bytes) *memory_bytes = s.memory_bytes;
    });
}

int rover_policy_act(const rover_policy *policy, const rover_sim *sim, int *out) {
    return guard(__func__, [&] {
        const Policy &p = require(policy, "policy").policy;
        const Simulator &s = require(sim, "sim").sim;
        require(out, "out");
        if (const Abstraction *a = policy_abstraction(p); a && !a->fits(s.model())) {
            fail(ROVER_E_MISMATCH, "the policy's abstraction was made for a model with other ranges");
        }
        check_fits(s.model(), p);  // a solver policy refuses a model variant other than its own
        const State &st = s.state();
        if (const auto *sp = std::get_if<SolverPolicy>(&p)) {
            *out = static_cast<int>(sp->act(st));
            return;
        }
        if (const auto *pt = std::get_if<PrimitiveTabularPolicy>(&p)) {
            *out = static_cast<int>(pt->act(st));
            return;
        }
        Choice c = std::visit([&](const auto &pol) { return pol.choose(st); }, p);
        Action a = Action::leave;
        if (c == Choice::investigate) {
            if (st.pictures < 2 && st.storage > 0) a = Action::picture;
            else if (!st.spectrometer) a = Action::spectrometer;
        }
        *out = static_cast<int>(a);
    });
}

int rover_solver_export(const rover_solver *solver, const char *path) {
    return guard(__func__, [&] {
        const rover_solver &s = require(solver, "solver");
        require(path, "path");
        check_export(*s.model, s.options, ROVER_SOLVER_EXPORT_MAX_STATES);
        // Streamed through the atomic save: the old export stays until the
        // whole new one is on disk.
        util::AtomicFile file;
        auto failed = [](const util::PathCheck &c) {
            fail(c.problem == util::PathProblem::invalid ? ROVER_E_INVALID_ARGUMENT : ROVER_E_IO, c.message);
        };
        if (util::PathCheck c = file.open(path); !c) failed(c);
        export_mdp(*s.model, s.options, ROVER_SOLVER_EXPORT_MAX_STATES, [&](const char *data, std::size_t n) {
            // A failed write (a full disk) stops the export: commit() then
            // removes the temporary and names the first error.
            if (!file.write(data, n)) failed(file.commit());
        });
        if (util::PathCheck c = file.commit(); !c) failed(c);
    });
}

int rover_policy_action_set(const rover_policy *policy, int *out) {
    return guard(__func__, [&] {
        const Policy &p = require(policy, "policy").policy;
        const auto *sp = std::get_if<SolverPolicy>(&p);
        require(out, "out") = (sp && sp->primitive()) || std::holds_alternative<PrimitiveTabularPolicy>(p)
                                  ? ROVER_SOLVER_PRIMITIVE
                                  : ROVER_SOLVER_MACRO;
    });
}

int rover_policy_solver_grid(const rover_policy *policy, double steps[2], uint32_t dims[4], double *upper) {
    return guard(__func__, [&] {
        const auto *sp = std::get_if<SolverPolicy>(&require(policy, "policy").policy);
        if (!sp) fail(ROVER_E_INVALID_ARGUMENT, "the policy is not a solver policy");
        require(steps, "steps");
        require(dims, "dims");
        const SolverGrid &g = sp->solution->grid;
        steps[0] = g.time_step;
        steps[1] = g.battery_step;
        dims[0] = static_cast<uint32_t>(g.time_cells);
        dims[1] = static_cast<uint32_t>(g.battery_cells);
        dims[2] = static_cast<uint32_t>(g.storage_levels);
        dims[3] = static_cast<uint32_t>(g.locals);
        if (upper) *upper = sp->solution->upper;
    });
}

}  // extern "C"
