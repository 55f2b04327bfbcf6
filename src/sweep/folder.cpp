// The result folder: whole-line appends, the lock, atomic replacement of its
// files, reading results line by line, recovery and summary.csv
// (docs/sweep.md, "Results format" and "Resuming and crash safety").
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "sweep.hpp"

#include "../util/csv.hpp"
#include "../util/json_reader.hpp"
#include "../util/save_path.hpp"

namespace rover_sweep {

namespace fs = std::filesystem;
using rover::util::quote;

namespace {

void check(int rc, const std::string &what) {
    if (rc != ROVER_OK) throw SweepError(what + ": " + rover_last_error());
}

std::string sys_error(const std::string &what, const std::string &path, int err) {
    return what + " " + quote(path) + ": " + std::strerror(err);
}

void fsync_dir(const std::string &dir) {
    int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) throw SweepError(sys_error("cannot open the folder", dir, errno));
    int rc = ::fsync(fd);
    int err = errno;
    ::close(fd);
    if (rc != 0) throw SweepError(sys_error("cannot sync the folder", dir, err));
}

// Writes all of [data, data + size): 0, or the errno of the first failure.
// A short write (a full disk) is followed by a write of the rest, whose
// errno is the real cause (ENOSPC), instead of whatever errno a call before
// it left.
int write_all(int fd, const char *data, std::size_t size) {
    std::size_t off = 0;
    while (off < size) {
        ssize_t n = ::write(fd, data + off, size - off);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return errno;
        if (n == 0) return ENOSPC;  // nothing written and no error: no room
        off += static_cast<std::size_t>(n);
    }
    return 0;
}

// A file of the folder opened for writing without following a symlink and
// without waiting on a FIFO: only a regular file (or a new one) is accepted.
int open_regular(const std::string &path, int flags) {
    int fd;
    do {
        fd = ::open(path.c_str(), flags | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) {
        if (errno == ELOOP) {
            throw SweepError(quote(path) + " is a symlink: the sweep folder's files are never written through one "
                                           "(remove it)");
        }
        if (errno == ENXIO) throw SweepError(quote(path) + " is a FIFO, not a regular file (remove it)");
        throw SweepError(sys_error("cannot open", path, errno));
    }
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        int err = errno;
        bool stat_ok = ::fstat(fd, &st) == 0;
        ::close(fd);
        if (!stat_ok) throw SweepError(sys_error("cannot examine", path, err));
        throw SweepError(quote(path) + " is " + rover::util::file_kind(st.st_mode) + ", not a regular file (remove it)");
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    return fd;
}

// Whole-file replacement through the project's save path (util/save_path.hpp,
// as the library's saves): a unique temporary beside the destination,
// created with O_EXCL | O_NOFOLLOW (a symlink planted at any name is never
// followed), filled by `fill` (0 or an errno), fsynced, renamed over the
// destination, then the folder fsynced. A destination that is not a
// regular file (a FIFO, a device, a symlink to one) is refused; a symlink
// to a regular file is replaced, its target left alone.
void write_atomic(const std::string &path, const std::function<int(int fd)> &fill) {
    rover::util::SaveTarget target;
    if (rover::util::PathCheck c = target.open(path); !c) throw SweepError(c.message);
    static std::atomic<unsigned long> counter{0};
    std::string tmp;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        tmp = target.temp_name(counter.fetch_add(1, std::memory_order_relaxed));
        fd = target.create(tmp);
        if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) throw SweepError("cannot create " + target.shown(tmp) + ": " + std::strerror(errno));
    int err = 0;
    try {
        err = fill(fd);
    } catch (...) {
        ::close(fd);
        target.remove(tmp);
        throw;
    }
    if (err == 0 && ::fsync(fd) != 0) err = errno;
    if (::close(fd) != 0 && err == 0) err = errno;
    if (err != 0) {
        target.remove(tmp);
        throw SweepError("cannot write " + target.shown(tmp) + " (to replace " + quote(path) + "): " +
                         std::strerror(err));
    }
    if (target.rename_over(tmp) != 0) {
        err = errno;
        target.remove(tmp);
        throw SweepError("cannot rename " + target.shown(tmp) + " to " + quote(path) + ": " + std::strerror(err));
    }
    fsync_dir(fs::path(path).parent_path().string());
}

void write_atomic(const std::string &path, const std::string &bytes) {
    write_atomic(path, [&bytes](int fd) { return write_all(fd, bytes.data(), bytes.size()); });
}

// A file of the folder that the sweep reads whole (the state file): a
// regular file under the one reader's byte limit; a FIFO or device is
// refused, never waited on.
std::string read_small(const std::string &path) {
    struct stat st;
    if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
        throw SweepError(quote(path) + " is " + (S_ISLNK(st.st_mode) ? "a symlink" : rover::util::file_kind(st.st_mode)) +
                         ", not a regular file: the sweep folder holds only the files it wrote (remove it)");
    }
    try {
        return rover::util::read_json_file(path, rover::util::kMaxJsonBytes);
    } catch (const rover::util::JsonError &e) {
        throw SweepError(e.what());
    }
}

// One document through the one reader; false when it is not valid JSON or
// breaks a limit (depth, duplicate keys, size).
bool parse_doc(std::string_view text, const std::string &origin, json &out) {
    try {
        rover::util::JsonDocument<json> doc = rover::util::read_json<json>(text, origin, kMaxLineBytes);
        out = std::move(doc.root());
        return true;
    } catch (const rover::util::JsonError &) {
        return false;
    }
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

bool contains(const DoneSet &done, std::uint64_t i) { return std::binary_search(done.begin(), done.end(), i); }

}  // namespace

// --- Appender -------------------------------------------------------------

Appender::Appender(const std::string &path) : path_(path) {
    fd_ = open_regular(path, O_WRONLY | O_APPEND | O_CREAT);
}

Appender::~Appender() {
    if (fd_ >= 0) ::close(fd_);
}

void Appender::append(const std::string &line, bool sync_now) {
    const std::string bytes = line + "\n";
    // One write() per line: with O_APPEND the line lands whole at the end,
    // whichever thread or process wrote before. A short write (disk full)
    // leaves a torn tail that the next prepare() truncates.
    int err = write_all(fd_, bytes.data(), bytes.size());
    if (err != 0) {
        throw SweepError(sys_error("cannot append a line to", path_, err) +
                         " (a partial line is removed when the sweep is started again)");
    }
    if (sync_now) sync();
}

void Appender::sync() {
    if (::fsync(fd_) != 0) throw SweepError(sys_error("cannot sync", path_, errno));
}

// --- DirLock ----------------------------------------------------------------

DirLock::DirLock(const std::string &dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    const std::string path = (fs::path(dir) / "sweep.lock").string();
    fd_ = open_regular(path, O_RDWR | O_CREAT);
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

void scan_lines(const std::string &path, bool repair, const std::function<void(json &line, std::size_t no)> &fn) {
    struct stat st;
    if (::lstat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return;
        throw SweepError(sys_error("cannot examine", path, errno));
    }
    if (!S_ISREG(st.st_mode)) {
        throw SweepError(quote(path) + " is " + (S_ISLNK(st.st_mode) ? "a symlink" : rover::util::file_kind(st.st_mode)) +
                         ", not a regular file: the sweep folder holds only the files it wrote (remove it)");
    }
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) throw SweepError(sys_error("cannot read", path, errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    // Blocks are read into `buf`; `line` holds the current line only, so
    // memory is one line whatever the file's size.
    std::string line;
    bool overlong = false;
    std::uint64_t line_start = 0, offset = 0;
    std::size_t line_no = 0;
    bool bad_pending = false;  // a complete line that is not JSON: fine only if it is the last one
    std::uint64_t bad_start = 0;
    std::size_t bad_no = 0;
    char buf[65536];
    auto truncate_at = [&](std::uint64_t at) {
        if (repair && ::truncate(path.c_str(), static_cast<off_t>(at)) != 0) {
            throw SweepError(sys_error("cannot truncate the torn last line of", path, errno));
        }
    };
    for (;;) {
        ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw SweepError(sys_error("cannot read", path, errno));
        if (n == 0) break;
        for (ssize_t k = 0; k < n; ++k) {
            const char c = buf[k];
            ++offset;
            if (c != '\n') {
                if (line.size() < kMaxLineBytes) line += c;
                else overlong = true;
                continue;
            }
            ++line_no;
            if (bad_pending) {
                throw SweepError(quote(path) + ": line " + std::to_string(bad_no) +
                                 " is not a results line (not JSON, or over the reader's limits)");
            }
            json j;
            if (overlong || !parse_doc(line, path + ": line " + std::to_string(line_no), j)) {
                bad_pending = true;
                bad_start = line_start;
                bad_no = line_no;
            } else {
                fn(j, line_no);
            }
            line.clear();
            overlong = false;
            line_start = offset;
        }
    }
    if (bad_pending) {
        if (line_start == offset) {
            // The last line, complete but not JSON (a crash of the machine
            // with unwritten blocks): as torn.
            truncate_at(bad_start);
            return;
        }
        throw SweepError(quote(path) + ": line " + std::to_string(bad_no) +
                         " is not a results line (not JSON, or over the reader's limits)");
    }
    // A torn last line: no newline. Dropped (and with repair, from the file).
    if (line_start < offset) truncate_at(line_start);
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

namespace {

// The state file's hash, or "" when there is none yet.
std::string recorded_hash(const std::string &state_path) {
    struct stat st;
    if (::lstat(state_path.c_str(), &st) != 0 && errno == ENOENT) return "";
    json state;
    if (!parse_doc(read_small(state_path), state_path, state) || !state.is_object() || !state.contains("spec_hash")) {
        throw SweepError(state_path + ": not a sweep state file");
    }
    return state["spec_hash"].is_string() ? state["spec_hash"].get<std::string>() : "";
}

}  // namespace

DoneSet ResultDir::prepare(const Spec &spec, bool force) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec || !fs::is_directory(dir_)) throw SweepError("cannot create the result folder " + dir_);
    const std::string state_path = (fs::path(dir_) / "sweep.json").string();
    const std::string hash = spec_hash(spec);
    const std::string old = recorded_hash(state_path);
    if (!old.empty() && old != hash && !force) {
        throw SweepError(dir_ + " was started with another sweep file or policy files (hash " + old + ", now " + hash +
                         "; its copy is " + (fs::path(dir_) / "spec.json").string() +
                         "): use --force to go on with the new one");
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
    // A first pass finds the done cells; only when a line must go (stale or
    // a duplicate) a second pass streams the kept ones into the replacement,
    // so memory is 8 bytes per done cell, not the file.
    DoneSet done;
    bool rewrite = false;
    const std::string stale_path = (fs::path(dir_) / "results.stale.jsonl").string();
    std::unique_ptr<Appender> stale;
    scan_lines(results_path(), true, [&](json &line, std::size_t no) {
        std::uint64_t i = 0;
        if (!line_matches(spec, line, &i)) {
            if (!force) {
                throw SweepError(results_path() + ": line " + std::to_string(no) +
                                 " is not a cell of this sweep file (use --force to set it aside)");
            }
            if (!stale) stale = std::make_unique<Appender>(stale_path);
            stale->append(line.dump());
            rewrite = true;
        } else {
            done.push_back(i);
        }
    });
    std::sort(done.begin(), done.end());
    if (std::adjacent_find(done.begin(), done.end()) != done.end()) rewrite = true;  // a duplicate: the first stays
    done.erase(std::unique(done.begin(), done.end()), done.end());
    if (rewrite) {
        std::vector<bool> written(done.size(), false);
        write_atomic(results_path(), [&](int fd) {
            int err = 0;
            scan_lines(results_path(), false, [&](json &line, std::size_t) {
                std::uint64_t i = 0;
                if (err != 0 || !line_matches(spec, line, &i)) return;
                const std::size_t pos = static_cast<std::size_t>(std::lower_bound(done.begin(), done.end(), i) - done.begin());
                if (written[pos]) return;
                written[pos] = true;
                const std::string text = line.dump() + "\n";
                err = write_all(fd, text.data(), text.size());
            });
            return err;
        });
    }

    // Parts of an MPI run: merge what is not there yet, then remove them.
    // A kill during the merge leaves lines both in results.jsonl and in the
    // part; the next merge skips them, so nothing is duplicated or lost.
    std::vector<std::string> parts = part_files();
    if (!parts.empty()) {
        Appender out(results_path());
        for (const std::string &part : parts) {
            std::set<std::uint64_t> added;
            scan_lines(part, true, [&](json &line, std::size_t k) {
                std::uint64_t i = 0;
                if (!line_matches(spec, line, &i)) {
                    if (!force) {
                        throw SweepError(part + ": line " + std::to_string(k) +
                                         " is not a cell of this sweep file (use --force to set it aside)");
                    }
                    if (!stale) stale = std::make_unique<Appender>(stale_path);
                    stale->append(line.dump());
                    return;
                }
                if (contains(done, i) || !added.insert(i).second) return;
                out.append(line.dump(), false);
            });
            out.sync();
            if (::unlink(part.c_str()) != 0) throw SweepError(sys_error("cannot remove", part, errno));
            done.insert(done.end(), added.begin(), added.end());
            std::sort(done.begin(), done.end());
        }
        fsync_dir(dir_);
    }
    return done;
}

Status ResultDir::status() const {
    const std::string state_path = (fs::path(dir_) / "sweep.json").string();
    if (!fs::exists(state_path)) throw SweepError(dir_ + " is not a sweep result folder (no sweep.json)");
    json state;
    if (!parse_doc(read_small(state_path), state_path, state) || !state.is_object() || !state.contains("cells") ||
        !state["cells"].is_number_unsigned()) {
        throw SweepError(state_path + ": not a sweep state file");
    }
    Status st;
    st.total = state["cells"].get<std::uint64_t>();
    DoneSet done;
    std::vector<std::string> files = part_files();
    files.insert(files.begin(), results_path());
    for (const std::string &f : files) {
        scan_lines(f, false, [&](json &line, std::size_t) {
            if (line.is_object() && line.contains("cell") && line["cell"].is_number_unsigned()) {
                done.push_back(line["cell"].get<std::uint64_t>());
            }
        });
    }
    std::sort(done.begin(), done.end());
    st.done = static_cast<std::uint64_t>(std::unique(done.begin(), done.end()) - done.begin());
    return st;
}

namespace {

std::string num(double v) { return json(v).dump(); }

struct SummaryRow {
    std::vector<std::pair<std::size_t, double>> means;  // (seed index, mean)
    std::vector<double> uppers;                        // solve cells: the certified upper bound
};

}  // namespace

void ResultDir::write_summary(const Spec &spec) const {
    // Seed means per (combination, policy) that has a line: memory grows with
    // the lines done, not with the grid.
    std::map<std::uint64_t, SummaryRow> rows;
    scan_lines(results_path(), false, [&](json &line, std::size_t) {
        std::uint64_t i = 0;
        if (!line_matches(spec, line, &i) || !line.contains("mean") || !line["mean"].is_number()) return;
        SummaryRow &r = rows[i / spec.seeds.size()];
        r.means.emplace_back(spec.cell(i).seed_index, line["mean"].get<double>());
        if (line.contains("upper") && line["upper"].is_number()) r.uppers.push_back(line["upper"].get<double>());
    });
    std::string csv;
    for (const Param &p : spec.params) csv += rover::util::csv_field(p.name) + ",";
    csv += "policy,seeds,mean,sd,ci95_low,ci95_high,upper,lower\n";
    for (auto &[r, row] : rows) {
        auto &m = row.means;
        std::sort(m.begin(), m.end());
        std::vector<double> v;
        for (const auto &x : m) v.push_back(x.second);
        Cell c = spec.cell(r * spec.seeds.size());
        for (std::size_t k = 0; k < spec.params.size(); ++k) csv += spec.params[k].given[c.value_index[k]].dump() + ",";
        rover_summary s{};
        check(rover_summarize(v.data(), v.size(), &s), "summary");
        csv += rover::util::csv_field(spec.policies[c.policy].label) + "," + std::to_string(v.size()) + "," +
               num(s.mean) + "," + num(s.sd) + ",";
        double lo = 0, hi = 0;
        if (v.size() >= 2) {
            check(rover_mean_ci(&s, 0.95, &lo, &hi), "summary interval");
            csv += num(lo) + "," + num(hi) + ",";
        } else {
            csv += ",,";  // one seed: no interval
        }
        // The upper bound depends on the combination only (not on the seed):
        // the cells' values are equal; the largest is the one certified for all.
        // For a solve row, the lower bound is the mean (a policy's value).
        if (!row.uppers.empty()) {
            csv += num(*std::max_element(row.uppers.begin(), row.uppers.end())) + "," + num(s.mean);
        } else {
            csv += ",";
        }
        csv += "\n";
    }
    write_atomic((fs::path(dir_) / "summary.csv").string(), csv);
}

}  // namespace rover_sweep
