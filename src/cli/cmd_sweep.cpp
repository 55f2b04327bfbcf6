// sweep: a parameter x policy x seed grid on this machine (docs/sweep.md).
// The grid, the cells and the result folder are src/sweep's, shared with
// rover-mdp-sweep-mpi, so both give the same lines.
#include <set>

#include "commands.hpp"
#include "plot.hpp"
#include "sweep.hpp"

namespace rover_cli {

namespace {

struct SweepOptions {
    std::string spec;
    std::string out;
    std::uint32_t threads = library_evaluate_defaults().threads;
    bool force = false;
    std::string status;
    std::string plot;
};

int run_plot(const std::string &dir) {
    // The script: $ROVER_MDP_SWEEP_PLOT (scripts/sweep_plot.py of a source tree), else the installed copy.
    run_plot_script(plot_script("ROVER_MDP_SWEEP_PLOT", ROVER_CLI_SWEEP_PLOT), {dir});
    return kExitOk;
}

int run_sweep(const SweepOptions &o) {
    const int modes = !o.status.empty() + !o.plot.empty() + !o.spec.empty();
    if (modes != 1) throw UsageError("give either SPEC (with --out), --status DIR or --plot DIR");
    if (!o.status.empty()) {
        try {
            rover_sweep::Status st = rover_sweep::ResultDir(o.status).status();
            outf("%llu/%llu cells done\n", static_cast<unsigned long long>(st.done),
                 static_cast<unsigned long long>(st.total));
        } catch (const rover_sweep::SweepError &e) {
            throw RuntimeError(e.what());
        }
        return kExitOk;
    }
    if (!o.plot.empty()) return run_plot(o.plot);
    if (o.out.empty()) throw UsageError("--out DIR is required with SPEC");
    const std::uint32_t threads = o.threads;
    try {
        rover_sweep::Spec spec = rover_sweep::load_spec(o.spec);
        rover_sweep::ResultDir dir(o.out);
        rover_sweep::DirLock lock(o.out);
        rover_sweep::DoneSet done = dir.prepare(spec, o.force);
        rover_sweep::PendingCells pending = rover_sweep::pending_cells(spec, done);
        const std::uint64_t total = spec.cell_count();
        {
            ProgressMeter meter("sweep", static_cast<double>(total), "cells");
            meter.start_from(static_cast<double>(done.size()));
            rover_sweep::Appender out(dir.results_path());
            rover_sweep::run_local(spec, pending, worker_count(threads), out,
                                   [&](std::uint64_t n) { meter.update(static_cast<double>(done.size() + n)); });
        }
        dir.write_summary(spec);
        outf("%llu/%llu cells done (%zu this run): %s, %s/summary.csv\n", static_cast<unsigned long long>(total),
             static_cast<unsigned long long>(total), pending.size(), dir.results_path().c_str(), o.out.c_str());
    } catch (const rover_sweep::SpecError &e) {
        throw RuntimeError(e.what());
    } catch (const rover_sweep::SweepError &e) {
        throw RuntimeError(e.what());
    }
    return kExitOk;
}

}  // namespace

void register_sweep(CLI::App &app, Action &action) {
    auto o = std::make_shared<SweepOptions>();
    CLI::App *sub = app.add_subcommand(
        "sweep", "Evaluate a parameter x policy x seed grid (sweep file, docs/sweep.md); resumable");
    // A positional's name is its placeholder: no type name beside it.
    sub->add_option("SPEC", o->spec, "Sweep file (JSON, \"format\": \"rover-mdp/sweep\")")->type_name("");
    sub->add_option("--out", o->out, "Result folder: results.jsonl, summary.csv; started again, it resumes")
        ->type_name("DIR")
        ->check(NonEmptyFile);
    sub->add_option("--cells-at-once", o->threads,
                    "Cells run at once (one thread each), 0 to " + std::to_string(ROVER_MAX_THREADS) +
                        "; 0 = one per core (default: " + std::to_string(o->threads) + "). Results do not depend on it")
        ->type_name("N")
        ->transform(WholeNumber(0, ROVER_MAX_THREADS));
    // A second name for scripts, in a group of its own: it reads as threads
    // per cell (and a hidden option would lose its name in messages).
    sub->add_option("--threads", o->threads, "Deprecated name of --cells-at-once")
        ->type_name("N")
        ->transform(WholeNumber(0, ROVER_MAX_THREADS))
        ->group("Deprecated");
    sub->add_flag("--force", o->force, "Go on in a folder started with another sweep file (lines of other cells set aside)");
    sub->add_option("--status", o->status, "Print done/total of a result folder and exit")
        ->type_name("DIR")
        ->check(NonEmptyFile);
    sub->add_option("--plot", o->plot, "Write DIR/plot-<parameter>.png from DIR/summary.csv (python3-matplotlib)")
        ->type_name("DIR")
        ->check(NonEmptyFile);
    sub->callback([o, &action] { action = [o] { return run_sweep(*o); }; });
}

}  // namespace rover_cli
