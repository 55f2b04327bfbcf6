// rover-mdp-sweep-mpi: the sweep of `rover-mdp sweep` across the ranks of an
// MPI job (docs/sweep.md). The cells, their results and the result folder
// are src/sweep's, so the lines are the same as on one process.
//
// Distribution: rank 0 prepares the folder and broadcasts the cells already
// done; every rank derives the same order of the pending cells from them
// (largest estimated cost first, rover_sweep::PendingCells, without a list
// of the pending cells); then every rank, rank 0 included, takes the next
// position with MPI_Fetch_and_op on one counter exposed by rank 0
// (MPI-3 passive target: no rank serves requests, so none is a bottleneck),
// and appends its line to its own DIR/results.rank-R.jsonl. At the end rank
// 0 merges the parts into results.jsonl; a run that was killed has its parts
// merged when it is started again. A second counter beside it counts the
// cells done, which rank 0 reads for its progress line.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "../util/progress.hpp"
#include "sweep.hpp"

namespace {

struct Options {
    std::string spec;
    std::string out;
    std::uint32_t threads = 1;
    bool force = false;
    bool progress = false, quiet = false;
};

void error_line(const std::string &msg) {
    std::lock_guard<std::mutex> lock(rover::util::progress::line().mutex);
    rover::util::progress::erase_locked();
    std::fprintf(stderr, "rover-mdp-sweep-mpi: error: %s\n", msg.c_str());
}

// Rank 0's verdict, shared by all: 0 = go on, else the exit code.
int share(int code) {
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return code;
}

// Rank 0's done set, sent to every rank in pieces that fit an int count.
void share_done(rover_sweep::DoneSet &done) {
    std::uint64_t n = done.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    done.resize(static_cast<std::size_t>(n));
    const std::uint64_t piece = 1u << 24;
    for (std::uint64_t off = 0; off < n; off += piece) {
        const int count = static_cast<int>(std::min<std::uint64_t>(piece, n - off));
        MPI_Bcast(done.data() + off, count, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    }
}

int run(const Options &o, int rank, int size) {
    std::unique_ptr<rover_sweep::Spec> spec;
    rover_sweep::DoneSet done;
    char hash[17] = {0};
    rover_sweep::ResultDir dir(o.out);
    std::unique_ptr<rover_sweep::DirLock> lock;  // rank 0's, for the whole run

    int code = 0;
    if (rank == 0) {
        try {
            spec = std::make_unique<rover_sweep::Spec>(rover_sweep::load_spec(o.spec));
            lock = std::make_unique<rover_sweep::DirLock>(o.out);
            done = dir.prepare(*spec, o.force);
            std::snprintf(hash, sizeof hash, "%s", rover_sweep::spec_hash(*spec).c_str());
        } catch (const std::exception &e) {
            error_line(e.what());
            code = 1;
        }
    }
    if (share(code) != 0) return code == 0 ? 1 : code;

    // Every rank reads the spec itself (the folder is shared), and checks it
    // saw the same file as rank 0.
    MPI_Bcast(hash, sizeof hash, MPI_CHAR, 0, MPI_COMM_WORLD);
    int bad = 0;
    if (rank != 0) {
        try {
            spec = std::make_unique<rover_sweep::Spec>(rover_sweep::load_spec(o.spec, false));
            bad = rover_sweep::spec_hash(*spec) != hash;
            if (bad) error_line("rank " + std::to_string(rank) + " reads another " + o.spec + " than rank 0");
        } catch (const std::exception &e) {
            error_line("rank " + std::to_string(rank) + ": " + e.what());
            bad = 1;
        }
    }
    int any_bad = 0;
    MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (any_bad) return 1;

    share_done(done);
    const rover_sweep::PendingCells pending(*spec, std::move(done));
    const std::uint64_t n = pending.size();

    // The shared counters on rank 0: [0] the next cell to take, [1] the cells done.
    std::uint64_t *counter = nullptr;
    MPI_Win win;
    MPI_Info info;
    MPI_Info_create(&info);
    MPI_Info_set(info, "accumulate_ops", "same_op");
    MPI_Win_allocate(rank == 0 ? static_cast<MPI_Aint>(2 * sizeof(std::uint64_t)) : 0, sizeof(std::uint64_t), info,
                     MPI_COMM_WORLD, &counter, &win);
    MPI_Info_free(&info);
    if (rank == 0) counter[0] = counter[1] = 0;
    MPI_Barrier(MPI_COMM_WORLD);
    // Rank 0's line: the cells done by every rank, read after each of its own
    // cells and, once it has none left, every half second until all are done.
    std::unique_ptr<rover::util::progress::Meter> meter;
    if (rank == 0) {
        meter = std::make_unique<rover::util::progress::Meter>(
            "sweep on " + std::to_string(size) + (size == 1 ? " rank" : " ranks"),
            static_cast<double>(spec->cell_count()), "cells");
        meter->start_from(static_cast<double>(spec->cell_count() - n));
    }
    const double before = rank == 0 ? static_cast<double>(spec->cell_count() - n) : 0.0;

    std::uint64_t mine = 0;
    try {
        rover_sweep::Model base = rover_sweep::base_model(*spec);
        std::unique_ptr<rover_sweep::Appender> out;
        MPI_Win_lock_all(0, win);
        for (;;) {
            const std::uint64_t one = 1;
            std::uint64_t k = 0;
            MPI_Fetch_and_op(&one, &k, MPI_UINT64_T, 0, 0, MPI_SUM, win);
            MPI_Win_flush(0, win);
            if (k >= n) break;
            if (!out) out = std::make_unique<rover_sweep::Appender>(dir.part_path(rank));
            rover_sweep::json line = rover_sweep::run_cell(*spec, base.get(), spec->cell(pending.at(k)), o.threads);
            out->append(line.dump());
            ++mine;
            std::uint64_t done = 0;
            MPI_Fetch_and_op(&one, &done, MPI_UINT64_T, 0, 1, MPI_SUM, win);
            MPI_Win_flush(0, win);
            if (meter) meter->update(before + static_cast<double>(done + 1));
        }
        while (meter && rover::util::progress::enabled()) {
            std::uint64_t done = 0;
            MPI_Fetch_and_op(nullptr, &done, MPI_UINT64_T, 0, 1, MPI_NO_OP, win);
            MPI_Win_flush(0, win);
            meter->update(before + static_cast<double>(done));
            if (done >= n) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
        }
        if (meter) meter->finish();
        MPI_Win_unlock_all(win);
    } catch (const std::exception &e) {
        // The other ranks cannot finish the sweep's bookkeeping without this
        // one: stop the job; what was appended stays for the next start.
        error_line("rank " + std::to_string(rank) + ": " + e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    MPI_Win_free(&win);

    std::uint64_t total_run = 0;
    MPI_Reduce(&mine, &total_run, 1, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    code = 0;
    if (rank == 0) {
        try {
            dir.prepare(*spec, false);  // merges the parts into results.jsonl
            dir.write_summary(*spec);
            rover_sweep::Status st = dir.status();
            std::printf("%llu/%llu cells done (%llu this run on %d %s): %s, %s/summary.csv\n",
                        static_cast<unsigned long long>(st.done), static_cast<unsigned long long>(st.total),
                        static_cast<unsigned long long>(total_run), size, size == 1 ? "rank" : "ranks",
                        dir.results_path().c_str(), o.out.c_str());
        } catch (const std::exception &e) {
            error_line(e.what());
            code = 1;
        }
    }
    return share(code);
}

}  // namespace

int main(int argc, char **argv) {
    if (ROVER_CHECK_VERSION() != ROVER_OK) {
        error_line(std::string("incompatible library: ") + rover_last_error());
        return 1;
    }
    Options o;
    CLI::App app("rover-mdp-sweep-mpi " + std::string(rover_version_string()) +
                     ": the sweep of 'rover-mdp sweep' across the ranks of an MPI job (docs/sweep.md)",
                 "rover-mdp-sweep-mpi");
    app.set_version_flag("--version", [] { return std::string("rover-mdp-sweep-mpi ") + rover_version_string(); },
                         "Print the library version and exit");
    // A positional's name is its placeholder: no type name beside it.
    app.add_option("SPEC", o.spec, "Sweep file (JSON, \"format\": \"rover-mdp/sweep\")")->required()->type_name("");
    app.add_option("--out", o.out, "Result folder, on a file system every rank sees; started again, it resumes")
        ->required()
        ->type_name("DIR");
    app.add_option("--threads-per-rank", o.threads,
                   "Threads of each rank for its cell's evaluation and solve, 1 to 256 (default: 1); results do not "
                   "depend on it")
        ->check(CLI::Range(1, 256))
        ->type_name("N");
    // A second name for scripts, in a group of its own: it does not say per
    // rank (and a hidden option would lose its name in messages).
    app.add_option("--threads", o.threads, "Deprecated name of --threads-per-rank")
        ->check(CLI::Range(1, 256))
        ->type_name("N")
        ->group("Deprecated");
    app.add_flag("--force", o.force, "Go on in a folder started with another sweep file (lines of other cells set aside)");
    app.add_flag("--progress", o.progress,
                 "Show rank 0's progress line (cells done across the ranks, with an estimate of the time left) even "
                 "when its standard error is not a terminal (a line every 5 s)");
    app.add_flag("--quiet", o.quiet, "Show no progress (errors are still printed)");
    app.footer("Run as: mpirun -n N rover-mdp-sweep-mpi SPEC --out DIR. See docs/sweep.md.");
    // Arguments first, before MPI starts: --help and --version (and the
    // manual page, made from --help) need no MPI job.
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    using rover::util::progress::Mode;
    if (o.progress && o.quiet) {
        error_line("--progress and --quiet ask for opposite things: give one");
        return 2;
    }
    rover::util::progress::set_mode(o.quiet ? Mode::never : o.progress ? Mode::always : Mode::automatic);
    MPI_Init(&argc, &argv);
    int rank = 0;
    int size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int code = run(o, rank, size);
    MPI_Finalize();
    return code;
}
