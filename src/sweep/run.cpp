// Running cells and keeping the result directory consistent across kills
// (docs/sweep.md, "Crash safety").
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "sweep.hpp"

#include "../util/csv.hpp"

namespace rover_sweep {

namespace fs = std::filesystem;

namespace {

void check(int rc, const std::string &what) {
    if (rc != ROVER_OK) throw SweepError(what + ": " + rover_last_error());
}

struct PolicyDeleter { void operator()(rover_policy *p) const { rover_policy_destroy(p); } };
struct AbstractionDeleter { void operator()(rover_abstraction *p) const { rover_abstraction_destroy(p); } };
struct LearnerDeleter { void operator()(rover_learner *p) const { rover_learner_destroy(p); } };
using Policy = std::unique_ptr<rover_policy, PolicyDeleter>;
using Abstraction = std::unique_ptr<rover_abstraction, AbstractionDeleter>;
using Learner = std::unique_ptr<rover_learner, LearnerDeleter>;

std::string sys_error(const std::string &what, const std::string &path) {
    return what + " " + path + ": " + std::strerror(errno);
}

void fsync_dir(const std::string &dir) {
    int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) throw SweepError(sys_error("cannot open the folder", dir));
    int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0) throw SweepError(sys_error("cannot sync the folder", dir));
}

void write_all(int fd, const std::string &bytes, const std::string &path) {
    std::size_t off = 0;
    while (off < bytes.size()) {
        ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw SweepError(sys_error("cannot write", path));
        off += static_cast<std::size_t>(n);
    }
}

// Whole-file replacement: temporary file, fsync, rename, fsync of the folder.
void write_atomic(const std::string &path, const std::string &bytes) {
    const std::string tmp = path + ".tmp";
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw SweepError(sys_error("cannot create", tmp));
    try {
        write_all(fd, bytes, tmp);
        if (::fsync(fd) != 0) throw SweepError(sys_error("cannot sync", tmp));
    } catch (...) {
        ::close(fd);
        throw;
    }
    ::close(fd);
    if (::rename(tmp.c_str(), path.c_str()) != 0) throw SweepError(sys_error("cannot rename to", path));
    fsync_dir(fs::path(path).parent_path().string());
}

std::string slurp(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SweepError("cannot read " + path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Does a results line belong to this spec, as the cell it names?
bool line_matches(const Spec &spec, const json &line, std::uint64_t *index) {
    if (!line.is_object() || !line.contains("cell") || !line["cell"].is_number_unsigned()) return false;
    std::uint64_t i = line["cell"].get<std::uint64_t>();
    if (i >= spec.cell_count()) return false;
    json id = spec.cell_identity(spec.cell(i));
    for (auto it = id.begin(); it != id.end(); ++it) {
        if (!line.contains(it.key()) || line[it.key()] != *it) return false;
    }
    *index = i;
    return true;
}

}  // namespace

Model base_model(const Spec &spec) {
    rover_model *m = nullptr;
    if (spec.model_path.empty()) {
        check(rover_model_create(&m), "cannot create the model");
    } else {
        check(rover_model_create_from_file(&m, spec.model_path.c_str()), spec.source + ": at /model");
    }
    return Model(m);
}

json run_cell(const Spec &spec, const rover_model *base, const Cell &cell, std::uint32_t eval_threads) {
    const auto start = std::chrono::steady_clock::now();
    const std::string where = "cell " + std::to_string(cell.index);
    rover_model *mp = nullptr;
    check(rover_model_clone(&mp, base), where + ": cannot copy the model");
    Model model(mp);
    for (std::size_t k = 0; k < spec.params.size(); ++k) {
        const Param &p = spec.params[k];
        check(rover_model_set(model.get(), p.name.c_str(), p.values[cell.value_index[k]]), where);
    }
    const PolicySpec &ps = spec.policies[cell.policy];
    json line = spec.cell_identity(cell);
    rover_policy *pp = nullptr;
    if (ps.kind == "threshold") {
        check(rover_policy_create_threshold(&pp, ps.threshold), where);
    } else if (ps.kind == "file") {
        // The swept parameters change the model's fingerprint: a policy file
        // is applied to every combination, as `evaluate --allow-model-mismatch`.
        rover_load_report report = ROVER_LOAD_REPORT_INIT;
        check(rover_policy_load_ext(&pp, model.get(), ps.path.c_str(), ROVER_LOAD_ALLOW_MODEL_MISMATCH, &report),
              where);
    } else if (ps.kind == "learn") {
        rover_abstraction *ap = nullptr;
        check(rover_abstraction_create(&ap, model.get(), ps.learn.time_bins, ps.learn.battery_bins,
                                       ps.learn.storage_bins, ps.learn.difficulty_bins),
              where + ": abstraction");
        Abstraction abstraction(ap);
        rover_learner_options o = ROVER_LEARNER_OPTIONS_INIT;
        o.abstraction = abstraction.get();
        o.seed = learn_seed(cell.seed);
        o.alpha = ps.learn.alpha;
        o.epsilon = ps.learn.epsilon;
        o.initial_q = ps.learn.initial_q;
        rover_learner *lp = nullptr;
        check(rover_learner_create_ext(&lp, model.get(), &o), where + ": learner");
        Learner learner(lp);
        check(rover_learner_run(learner.get(), ps.learn.episodes), where + ": learning");
        check(rover_learner_policy(learner.get(), &pp), where + ": learned policy");
        line["learn_seed"] = o.seed;
    } else {
        throw SweepError(where + ": policy kind '" + ps.kind + "' has no runner");
    }
    Policy policy(pp);
    rover_evaluate_options eo = ROVER_EVALUATE_OPTIONS_INIT;
    eo.seed = cell.seed;
    eo.threads = eval_threads;
    rover_summary s{};
    check(rover_evaluate_ext(model.get(), policy.get(), spec.episodes, &eo, &s), where + ": evaluation");
    line["mean"] = s.mean;
    line["sd"] = s.sd;
    line["se"] = s.se;
    line["min"] = s.min;
    line["max"] = s.max;
    line["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return line;
}

// --- Appender -------------------------------------------------------------

Appender::Appender(const std::string &path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw SweepError(sys_error("cannot open", path));
}

Appender::~Appender() {
    if (fd_ >= 0) ::close(fd_);
}

void Appender::append(const std::string &line, bool sync_now) {
    const std::string bytes = line + "\n";
    // One write() per line: with O_APPEND the line lands whole at the end,
    // whichever thread or process wrote before. A short write (disk full)
    // leaves a torn tail that the next prepare() truncates.
    ssize_t n;
    do {
        n = ::write(fd_, bytes.data(), bytes.size());
    } while (n < 0 && errno == EINTR);
    if (n != static_cast<ssize_t>(bytes.size())) throw SweepError(sys_error("cannot append a line to", path_));
    if (sync_now) sync();
}

void Appender::sync() {
    if (::fsync(fd_) != 0) throw SweepError(sys_error("cannot sync", path_));
}

// --- DirLock ----------------------------------------------------------------

DirLock::DirLock(const std::string &dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    const std::string path = (fs::path(dir) / "sweep.lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw SweepError(sys_error("cannot open", path));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd_);
        fd_ = -1;
        throw SweepError(dir + " is in use by another sweep (" + path + " is locked)");
    }
}

DirLock::~DirLock() {
    if (fd_ >= 0) ::close(fd_);
}

// --- reading results --------------------------------------------------------

std::vector<json> read_lines(const std::string &path, bool repair) {
    std::vector<json> lines;
    if (!fs::exists(path)) return lines;
    const std::string bytes = slurp(path);
    std::size_t pos = 0;
    std::size_t line_no = 0;
    while (pos < bytes.size()) {
        std::size_t nl = bytes.find('\n', pos);
        ++line_no;
        if (nl == std::string::npos) {
            // A torn last line: no newline. Drop it (and with repair, from the file).
            if (repair) {
                if (::truncate(path.c_str(), static_cast<off_t>(pos)) != 0) {
                    throw SweepError(sys_error("cannot truncate the torn last line of", path));
                }
            }
            break;
        }
        const std::string text = bytes.substr(pos, nl - pos);
        json j = json::parse(text, nullptr, false);
        if (j.is_discarded()) {
            if (nl + 1 == bytes.size()) {
                // Last line, complete but not JSON (a crash of the machine
                // with unwritten blocks): as torn.
                if (repair && ::truncate(path.c_str(), static_cast<off_t>(pos)) != 0) {
                    throw SweepError(sys_error("cannot truncate the torn last line of", path));
                }
                break;
            }
            throw SweepError(path + ": line " + std::to_string(line_no) + " is not valid JSON");
        }
        lines.push_back(std::move(j));
        pos = nl + 1;
    }
    return lines;
}

// --- the result directory ---------------------------------------------------

ResultDir::ResultDir(std::string dir) : dir_(std::move(dir)) {}

std::string ResultDir::results_path() const { return (fs::path(dir_) / "results.jsonl").string(); }

std::string ResultDir::part_path(int rank) const {
    return (fs::path(dir_) / ("results.rank-" + std::to_string(rank) + ".jsonl")).string();
}

std::vector<std::string> ResultDir::part_files() const {
    std::vector<std::string> parts;
    if (!fs::is_directory(dir_)) return parts;
    for (const auto &e : fs::directory_iterator(dir_)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("results.rank-", 0) == 0 && n.size() > 19 && n.compare(n.size() - 6, 6, ".jsonl") == 0) {
            parts.push_back(e.path().string());
        }
    }
    std::sort(parts.begin(), parts.end());
    return parts;
}

std::set<std::uint64_t> ResultDir::prepare(const Spec &spec, bool force) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec || !fs::is_directory(dir_)) throw SweepError("cannot create the result folder " + dir_);
    const std::string state_path = (fs::path(dir_) / "sweep.json").string();
    const std::string hash = spec_hash(spec);
    if (fs::exists(state_path)) {
        json state = json::parse(slurp(state_path), nullptr, false);
        if (state.is_discarded() || !state.contains("spec_hash")) {
            throw SweepError(state_path + ": not a sweep state file");
        }
        const std::string old = state["spec_hash"].is_string() ? state["spec_hash"].get<std::string>() : "";
        if (old != hash && !force) {
            throw SweepError(dir_ + " was started with another sweep file or policy files (hash " + old + ", now " +
                             hash + "; its copy is " + (fs::path(dir_) / "spec.json").string() +
                             "): use --force to go on with the new one");
        }
    }
    write_atomic((fs::path(dir_) / "spec.json").string(), spec.text);
    json state;
    state["format"] = "rover-mdp/sweep-state";
    state["version"] = 1;
    state["spec_hash"] = hash;
    state["source"] = fs::absolute(spec.source).lexically_normal().string();
    state["cells"] = spec.cell_count();
    write_atomic(state_path, state.dump(2) + "\n");

    // results.jsonl: keep the lines that are cells of this spec, once each.
    std::set<std::uint64_t> done;
    std::vector<json> kept;
    std::vector<json> stale;
    bool rewrite = false;
    std::size_t n = 0;
    for (json &line : read_lines(results_path(), true)) {
        ++n;
        std::uint64_t i = 0;
        if (!line_matches(spec, line, &i)) {
            if (!force) {
                throw SweepError(results_path() + ": line " + std::to_string(n) +
                                 " is not a cell of this sweep file (use --force to set it aside)");
            }
            stale.push_back(std::move(line));
            rewrite = true;
        } else if (!done.insert(i).second) {
            rewrite = true;  // a duplicate: the first one stays
        } else {
            kept.push_back(std::move(line));
        }
    }
    if (!stale.empty()) {
        Appender st((fs::path(dir_) / "results.stale.jsonl").string());
        for (const json &l : stale) st.append(l.dump());
    }
    if (rewrite) {
        std::string all;
        for (const json &l : kept) all += l.dump() + "\n";
        write_atomic(results_path(), all);
    }

    // Parts of an MPI run: merge what is not there yet, then remove them.
    // A kill during the merge leaves lines both in results.jsonl and in the
    // part; the next merge skips them, so nothing is duplicated or lost.
    std::vector<std::string> parts = part_files();
    if (!parts.empty()) {
        Appender out(results_path());
        for (const std::string &part : parts) {
            std::size_t k = 0;
            for (json &line : read_lines(part, true)) {
                ++k;
                std::uint64_t i = 0;
                if (!line_matches(spec, line, &i)) {
                    if (!force) {
                        throw SweepError(part + ": line " + std::to_string(k) +
                                         " is not a cell of this sweep file (use --force to set it aside)");
                    }
                    Appender st((fs::path(dir_) / "results.stale.jsonl").string());
                    st.append(line.dump());
                    continue;
                }
                if (done.insert(i).second) out.append(line.dump(), false);
            }
            out.sync();
            if (::unlink(part.c_str()) != 0) throw SweepError(sys_error("cannot remove", part));
        }
        fsync_dir(dir_);
    }
    return done;
}

Status ResultDir::status() const {
    const std::string state_path = (fs::path(dir_) / "sweep.json").string();
    if (!fs::exists(state_path)) throw SweepError(dir_ + " is not a sweep result folder (no sweep.json)");
    json state = json::parse(slurp(state_path), nullptr, false);
    if (state.is_discarded() || !state.contains("cells") || !state["cells"].is_number_unsigned()) {
        throw SweepError(state_path + ": not a sweep state file");
    }
    Status st;
    st.total = state["cells"].get<std::uint64_t>();
    std::set<std::uint64_t> done;
    std::vector<std::string> files = part_files();
    files.insert(files.begin(), results_path());
    for (const std::string &f : files) {
        for (const json &line : read_lines(f, false)) {
            if (line.is_object() && line.contains("cell") && line["cell"].is_number_unsigned()) {
                done.insert(line["cell"].get<std::uint64_t>());
            }
        }
    }
    st.done = done.size();
    return st;
}

namespace {

std::string num(double v) { return json(v).dump(); }

}  // namespace

void ResultDir::write_summary(const Spec &spec) const {
    // Seed means per (combination, policy), in seed order.
    const std::uint64_t rows = spec.combo_count() * spec.policies.size();
    std::vector<std::vector<std::pair<std::size_t, double>>> means(static_cast<std::size_t>(rows));
    for (const json &line : read_lines(results_path(), false)) {
        std::uint64_t i = 0;
        if (!line_matches(spec, line, &i)) continue;
        Cell c = spec.cell(i);
        means[static_cast<std::size_t>(i / spec.seeds.size())].emplace_back(c.seed_index, line["mean"].get<double>());
    }
    std::string csv;
    for (const Param &p : spec.params) csv += rover::util::csv_field(p.name) + ",";
    csv += "policy,seeds,mean,sd,ci95_low,ci95_high\n";
    for (std::uint64_t r = 0; r < rows; ++r) {
        auto &m = means[static_cast<std::size_t>(r)];
        if (m.empty()) continue;
        std::sort(m.begin(), m.end());
        std::vector<double> v;
        for (const auto &x : m) v.push_back(x.second);
        Cell c = spec.cell(r * spec.seeds.size());
        for (std::size_t k = 0; k < spec.params.size(); ++k) {
            csv += spec.params[k].given[c.value_index[k]].dump() + ",";
        }
        rover_summary s{};
        check(rover_summarize(v.data(), v.size(), &s), "summary");
        csv += rover::util::csv_field(spec.policies[c.policy].label) + "," + std::to_string(v.size()) + "," + num(s.mean) + "," +
               num(s.sd) + ",";
        double lo = 0, hi = 0;
        if (v.size() >= 2) {
            check(rover_mean_ci(&s, 0.95, &lo, &hi), "summary interval");
            csv += num(lo) + "," + num(hi) + "\n";
        } else {
            csv += ",\n";  // one seed: no interval
        }
    }
    write_atomic((fs::path(dir_) / "summary.csv").string(), csv);
}

std::vector<std::uint64_t> pending_cells(const Spec &spec, const std::set<std::uint64_t> &done) {
    std::vector<std::pair<double, std::uint64_t>> todo;
    for (std::uint64_t i = 0; i < spec.cell_count(); ++i) {
        if (!done.count(i)) todo.emplace_back(spec.cost(spec.cell(i)), i);
    }
    std::stable_sort(todo.begin(), todo.end(), [](const auto &a, const auto &b) { return a.first > b.first; });
    std::vector<std::uint64_t> out;
    out.reserve(todo.size());
    for (const auto &t : todo) out.push_back(t.second);
    return out;
}

void run_local(const Spec &spec, const std::vector<std::uint64_t> &pending, unsigned workers, Appender &out,
               const std::function<void(std::uint64_t)> &progress) {
    Model base = base_model(spec);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    std::exception_ptr error;
    std::uint64_t finished = 0;
    auto work = [&] {
        try {
            for (;;) {
                if (stop.load()) return;
                std::size_t k = next.fetch_add(1);
                if (k >= pending.size()) return;
                json line = run_cell(spec, base.get(), spec.cell(pending[k]), 1);
                const std::string text = line.dump();
                std::lock_guard<std::mutex> lock(mutex);
                out.append(text);
                ++finished;
                if (progress) progress(finished);
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex);
            if (!error) error = std::current_exception();
            stop.store(true);
        }
    };
    workers = std::max(1u, std::min<unsigned>(workers, static_cast<unsigned>(std::max<std::size_t>(pending.size(), 1))));
    std::vector<std::thread> threads;
    for (unsigned w = 1; w < workers; ++w) threads.emplace_back(work);
    work();
    for (auto &t : threads) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace rover_sweep
