// Sweeps: a parameter x policy x seed grid of evaluations (docs/sweep.md).
// Shared by `rover-mdp sweep` (src/cli) and rover-mdp-sweep-mpi
// (src/sweep-mpi). A client of the public C API only, like the command: it
// includes of src/ only its own folder and the header-only utilities that
// every reader and writer shares (the JSON reader, the save path, CSV
// fields), and nothing of MPI.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rover-mdp/rover.h"

namespace rover_sweep {

using json = nlohmann::ordered_json;

}  // namespace rover_sweep

namespace rover::util {
template <class Json>
class JsonDocument;
}  // namespace rover::util

namespace rover_sweep {

using JsonDoc = rover::util::JsonDocument<json>;

// A sweep file that cannot be used: the message names the file and the
// position (a parse byte offset, or a JSON pointer such as
// /params/battery_capacity/2).
struct SpecError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Anything else that stops a sweep: a result directory that does not fit,
// a failed write, a library failure.
struct SweepError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Param {
    std::string name;
    std::vector<double> values;
    std::vector<json> given;  // the values as written, echoed in results
};

// The learner of a {"learn": {...}} policy: the settings of `rover-mdp
// learn` (docs/cli.md), with the same defaults.
struct LearnSpec {
    std::uint64_t episodes = 0;
    int algorithm = 0;  // a rover_learner_algorithm (0: the paper's mc)
    int actions = 0;    // a rover_action_set (0: macro)
    double alpha = 0.01;
    double epsilon = 0.3;
    double initial_q = 0.0;
    double lambda = 0.8;  // sarsa only
    bool lambda_given = false;
    std::uint32_t time_bins = 6;
    std::uint32_t battery_bins = 1;
    std::uint32_t storage_bins = 1;
    std::uint32_t difficulty_bins = 1;
    std::string warm_start;          // a macro learner file, for a primitive learner
    std::string warm_start_policy;   // "threshold:K" or a policy file ("" = none)
    std::uint64_t warm_start_episodes = 100000;
    std::uint64_t warm_start_seed = 0;
    bool warm_start_seed_given = false;  // else the learning seed + 1, as `learn`
    std::string potential;           // a solver-policy file ("" = none)
    bool shaping_solver = false;     // "shaping": "solver"
    double shaping_time_step = 0.03125, shaping_battery_step = 0.1;
};

// The solver of a {"solve": {...}} policy: the options of `rover-mdp solve`.
struct SolveSpec {
    int actions = 1;  // a rover_solver_actions (1: primitive, the solver's default)
    double time_step = 0.03125;
    double battery_step = 0.1;
    std::uint32_t belief_runs = 6;
    std::uint64_t memory_limit_mb = 2000;
};

struct PolicySpec {
    std::string kind;  // "threshold", "file", "learn", "solve" (the registry's names)
    json given;        // as written in the sweep file, echoed in results
    std::string label; // one-line text for summary.csv
    int threshold = 0;
    std::string path;  // "file": resolved against the sweep file's folder
    LearnSpec learn;
    SolveSpec solve;
};

// One cell of the grid.
struct Cell {
    std::uint64_t index = 0;
    std::uint64_t combo = 0;   // index of the parameter combination
    std::size_t policy = 0;    // index in Spec::policies
    std::size_t seed_index = 0;
    std::uint64_t seed = 0;
    std::vector<std::size_t> value_index;  // per parameter, index in Param::values
};

// The largest sweep file read (a sweep file of a million parameter values
// is about 10 MB); a larger one, or a device such as /dev/zero, is refused
// after this many bytes.
inline constexpr std::size_t kMaxSpecBytes = 16u * 1024u * 1024u;

// What a solve (of a solve policy, or a learner's shaping) counts for in the
// order of the cells: about the time of that many episodes at the solver's
// default grid.
inline constexpr double kSolveCost = 1e7;

struct Spec {
    std::string source;        // the file name, for messages
    std::string base_dir;      // folder that relative paths are resolved from
    std::string text;          // the file's bytes
    // The parsed file, freed without recursion or allocation (the reader's
    // document); shared so that a Spec copies cheaply.
    std::shared_ptr<const JsonDoc> doc;
    const json &root() const;
    std::string name;
    std::string model_path;    // optional base parameter file ("" = defaults)
    std::vector<Param> params;
    std::vector<PolicySpec> policies;
    std::vector<std::uint64_t> seeds;
    std::uint64_t episodes = 0;

    std::uint64_t combo_count() const;
    std::uint64_t cell_count() const;
    // Mixed radix: index = (combo * policies + policy) * seeds + seed_index,
    // combo = digits of the parameters in file order, the last one fastest.
    Cell cell(std::uint64_t index) const;
    // Estimated relative cost (episodes simulated), to start the longest
    // first; a solve counts as kSolveCost episodes.
    double cost(const Cell &c) const;
    // What identifies a cell's result: everything in its line but the timing.
    json cell_identity(const Cell &c) const;
};

// Reads and checks a sweep file. With validate, every parameter value is
// tried on a model and every parameter combination built once, so a bad
// value is refused before anything runs.
Spec load_spec(const std::string &path, bool validate = true);
Spec parse_spec(const std::string &text, const std::string &source, const std::string &base_dir, bool validate);

// Policy kinds of the object form {"<kind>": ...}: a parser per kind
// (kinds.cpp; its runner is make_policy() there).
using PolicyParser = std::function<void(const json &value, const std::string &pointer, PolicySpec &out)>;
std::map<std::string, PolicyParser> &policy_kinds();

// FNV-1a 64 over the canonical spec (its JSON dumped compactly) and the
// bytes of every file it names: a change in any of them changes the hash.
std::string spec_hash(const Spec &spec);

// RAII over the handles a cell needs.
struct ModelDeleter { void operator()(rover_model *p) const { rover_model_destroy(p); } };
using Model = std::unique_ptr<rover_model, ModelDeleter>;

// The base model of the spec (defaults, or its "model" file).
Model base_model(const Spec &spec);

// Runs one cell: a fresh model with the cell's parameters, its policy
// (learned if asked, learner seed derived from the cell seed), evaluated on
// the spec's episodes with the cell seed. The result depends only on the
// cell, not on threads, ranks or order. Returns the results line (no
// newline); `seconds` is its only timing field.
json run_cell(const Spec &spec, const rover_model *base, const Cell &cell, std::uint32_t eval_threads);

// Seed of the learning episodes of a cell with seed s, apart from the
// evaluation stream s.
std::uint64_t learn_seed(std::uint64_t s);

// --- the result directory ------------------------------------------------

// Appends whole lines to a file: one write() of the line and its newline
// with O_APPEND, then fsync, so that a kill leaves either the line or
// nothing (or, after a crash of the machine or a full disk, at worst a torn
// last line, removed on the next open). The file is opened without
// following a symlink and refused unless it is a regular file (a FIFO is
// never waited on).
class Appender {
public:
    explicit Appender(const std::string &path);
    ~Appender();
    Appender(const Appender &) = delete;
    Appender &operator=(const Appender &) = delete;
    // line without its newline. sync = false leaves the fsync to sync()
    // (a merge syncs once at its end: a kill before that loses nothing, the
    // part it copies from is removed only after).
    void append(const std::string &line, bool sync = true);
    void sync();

private:
    int fd_ = -1;
    std::string path_;
};

// An exclusive lock on DIR/sweep.lock (flock), held while a sweep runs in
// DIR: a second run on the same folder is refused instead of computing the
// same cells twice. Released when the process ends, killed or not.
class DirLock {
public:
    explicit DirLock(const std::string &dir);
    ~DirLock();
    DirLock(const DirLock &) = delete;
    DirLock &operator=(const DirLock &) = delete;

private:
    int fd_ = -1;
};

// The cells done: sorted, each once (8 bytes per done cell).
using DoneSet = std::vector<std::uint64_t>;

// The longest results line read (a line is about 300 bytes).
inline constexpr std::size_t kMaxLineBytes = 1u << 20;

struct Status {
    std::uint64_t done = 0;
    std::uint64_t total = 0;
};

// DIR/spec.json (the spec file's bytes), DIR/sweep.json (hash, source),
// DIR/results.jsonl, DIR/results.rank-R.jsonl (parts of an MPI run).
class ResultDir {
public:
    explicit ResultDir(std::string dir);
    const std::string &dir() const { return dir_; }
    std::string results_path() const;
    std::string part_path(int rank) const;

    // Creates DIR or checks that it was started with the same spec (refused
    // unless force); records the spec; then recovers: truncates torn last
    // lines, merges the parts of an earlier MPI run into results.jsonl
    // (skipping cells already there), and with force drops lines that are
    // not cells of the new spec (kept in DIR/results.stale.jsonl).
    // Returns the indices of the cells already done.
    DoneSet prepare(const Spec &spec, bool force);

    // Done/total from DIR alone (results.jsonl and parts, read-only).
    Status status() const;

    // DIR/summary.csv from results.jsonl: one row per parameter combination
    // and policy, over the seeds done: mean of the seed means, their sd and
    // a 95% Student t interval of that mean; for a solve policy the bracket
    // (upper, lower). Replaced atomically.
    void write_summary(const Spec &spec) const;

    std::vector<std::string> part_files() const;

private:
    std::string dir_;
};

// The pending cells in their running order, largest estimated cost first
// (ties in index order), without a list of them: position k is mapped to
// its cell in O(log done). Memory: the done set, and a few words per policy.
class PendingCells {
public:
    PendingCells(const Spec &spec, DoneSet done);
    std::size_t size() const { return static_cast<std::size_t>(pending_); }
    bool empty() const { return pending_ == 0; }
    // The cell index at position k, 0 <= k < size().
    std::uint64_t at(std::uint64_t k) const;
    const DoneSet &done() const { return done_; }

private:
    struct Group {
        std::vector<std::size_t> policies;  // equal cost, ascending
        std::uint64_t cells = 0;            // in the whole grid
        std::vector<std::uint64_t> done;    // positions in the group, sorted
        std::uint64_t pending = 0;
    };
    std::uint64_t policy_count_ = 0, seed_count_ = 0;
    std::vector<Group> groups_;
    DoneSet done_;
    std::uint64_t pending_ = 0;
};

PendingCells pending_cells(const Spec &spec, const DoneSet &done);

// Runs the pending cells on `workers` threads, each taking the next position
// from a shared counter and appending its line to `out`. `progress` (may be
// empty) is called after each cell with the count finished in this run.
void run_local(const Spec &spec, const PendingCells &pending, unsigned workers, Appender &out,
               const std::function<void(std::uint64_t)> &progress);

// Calls fn for each complete line of a results file, streamed (one line in
// memory at a time), with its line number; with repair, a torn last line
// (no newline, or not JSON) is truncated away. Another bad line (not JSON,
// over kMaxLineBytes or the reader's limits) is an error. A file that is
// missing has no lines; a symlink, FIFO or device is refused.
void scan_lines(const std::string &path, bool repair, const std::function<void(json &line, std::size_t no)> &fn);

}  // namespace rover_sweep
