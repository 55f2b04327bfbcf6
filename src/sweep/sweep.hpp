// Sweeps: a parameter x policy x seed grid of evaluations (docs/sweep.md).
// Shared by `rover-mdp sweep` (src/cli) and rover-mdp-sweep-mpi
// (src/sweep-mpi). A client of the public C API only, like the command: it
// includes nothing of src/ besides its own folder, and nothing of MPI.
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

// The learner of a {"learn": {...}} policy.
struct LearnSpec {
    std::uint64_t episodes = 0;
    double alpha = 0.01;
    double epsilon = 0.3;
    double initial_q = 0.0;
    std::uint32_t time_bins = 6;
    std::uint32_t battery_bins = 1;
    std::uint32_t storage_bins = 1;
    std::uint32_t difficulty_bins = 1;
};

struct PolicySpec {
    std::string kind;  // "threshold", "file", "learn" (the registry's names)
    json given;        // as written in the sweep file, echoed in results
    std::string label; // one-line text for summary.csv
    int threshold = 0;
    std::string path;  // "file": resolved against the sweep file's folder
    LearnSpec learn;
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

struct Spec {
    std::string source;        // the file name, for messages
    std::string base_dir;      // folder that relative paths are resolved from
    std::string text;          // the file's bytes
    json doc;                  // the parsed file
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
    // Estimated relative cost (episodes simulated), to start the longest first.
    double cost(const Cell &c) const;
    // What identifies a cell's result: everything in its line but the timing.
    json cell_identity(const Cell &c) const;
};

// Reads and checks a sweep file. With validate, every parameter value is
// tried on a model and every parameter combination built once, so a bad
// value is refused before anything runs.
Spec load_spec(const std::string &path, bool validate = true);
Spec parse_spec(const std::string &text, const std::string &source, const std::string &base_dir, bool validate);

// Policy kinds of the object form {"<kind>": ...}: a parser per kind. A kind
// added later (such as "solve") registers itself here.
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
// nothing (or, after a crash of the machine, at worst a torn last line,
// removed on the next open).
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
    std::set<std::uint64_t> prepare(const Spec &spec, bool force);

    // Done/total from DIR alone (results.jsonl and parts, read-only).
    Status status() const;

    // DIR/summary.csv from results.jsonl: one row per parameter combination
    // and policy, over the seeds done: mean of the seed means, their sd and
    // a 95% Student t interval of that mean. Written atomically.
    void write_summary(const Spec &spec) const;

    std::vector<std::string> part_files() const;

private:
    std::string dir_;
};

// The cells not in `done`, largest estimated cost first (ties by index).
std::vector<std::uint64_t> pending_cells(const Spec &spec, const std::set<std::uint64_t> &done);

// Runs the pending cells on `workers` threads, each taking the next cell
// from a shared counter and appending its line to `out`. `progress` (may be
// empty) is called after each cell with the count finished in this run.
void run_local(const Spec &spec, const std::vector<std::uint64_t> &pending, unsigned workers, Appender &out,
               const std::function<void(std::uint64_t)> &progress);

// Reads the complete lines of a results file; with repair, a torn last line
// (no newline, or not JSON) is truncated away. Other bad lines are an error.
std::vector<json> read_lines(const std::string &path, bool repair);

}  // namespace rover_sweep
