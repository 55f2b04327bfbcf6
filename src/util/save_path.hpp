// Where a save may write, shared by the library's atomic write and the
// rover-mdp command's check before long work (header-only and without
// library types, for the same reason as escape.hpp).
//
// A save replaces only a regular file (at a symlink to one, the symlink is
// replaced and its target left alone): a device, FIFO, socket or
// directory at the destination is refused, so `--out /dev/null` never
// replaces the system's node. Streaming goes to standard output instead.
// The temporary file is created in the destination's directory, reached
// through a directory descriptor (openat/renameat), under the name
// ".rover-tmp.<pid>.<n>.<destination name>" cut to NAME_MAX bytes: it fits
// whenever the destination's name fits, the full path never needs to fit
// PATH_MAX twice, and a leftover of a killed process is found with
// `find DIR -name '.rover-tmp.*'`.
#pragma once

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <string_view>

#include "escape.hpp"

namespace rover::util {

inline constexpr const char *kTempPrefix = ".rover-tmp.";

enum class PathProblem { none, invalid, io };

struct PathCheck {
    PathProblem problem = PathProblem::none;
    std::string message;  // escaped, ready to print; empty when problem is none
    explicit operator bool() const { return problem == PathProblem::none; }
};

inline const char *file_kind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

// The destination of a save: its directory, opened, and its last component.
class SaveTarget {
public:
    SaveTarget() = default;
    SaveTarget(const SaveTarget &) = delete;
    SaveTarget &operator=(const SaveTarget &) = delete;
    ~SaveTarget() {
        if (dirfd_ >= 0) ::close(dirfd_);
    }

    // Splits path, opens its directory and checks what is at the
    // destination now. The check and the final rename are not one atomic
    // step: a device created in between is still replaced (the temporary is
    // never a device, though).
    PathCheck open(const std::string &path) {
        path_ = path;
        if (path.empty()) return {PathProblem::invalid, "the path is empty"};
        const std::size_t slash = path.rfind('/');
        std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
        base_ = slash == std::string::npos ? path : path.substr(slash + 1);
        if (base_.empty() || base_ == "." || base_ == "..") {
            return {PathProblem::io, quote(path) + " names a directory, not a file"};
        }
        if (base_.size() > NAME_MAX) {
            return {PathProblem::io, quote(path) + ": the file name is longer than " + std::to_string(NAME_MAX) + " bytes"};
        }
        dirfd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dirfd_ < 0) {
            return {PathProblem::io, "cannot open the directory " + quote(dir) + " of " + quote(path) + ": " +
                                         std::strerror(errno)};
        }
        struct stat st;
        if (::fstatat(dirfd_, base_.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0) {
            if (S_ISLNK(st.st_mode)) {
                // A symlink is replaced, not followed; refuse it only when it
                // points at something that is not a regular file.
                struct stat target;
                if (::fstatat(dirfd_, base_.c_str(), &target, 0) == 0 && !S_ISREG(target.st_mode)) {
                    return {PathProblem::io, quote(path) + " is a symlink to " + file_kind(target.st_mode) +
                                                 "; a save replaces only a regular file (write to standard output "
                                                 "to stream)"};
                }
            } else if (!S_ISREG(st.st_mode)) {
                return {PathProblem::io, quote(path) + " exists and is " + file_kind(st.st_mode) +
                                             "; a save replaces only a regular file (write to standard output to "
                                             "stream)"};
            }
        } else if (errno != ENOENT) {
            return {PathProblem::io, "cannot examine " + quote(path) + ": " + std::strerror(errno)};
        }
        return {};
    }

    // ".rover-tmp.<pid>.<n>." followed by as much of the destination's name
    // as fits in NAME_MAX bytes.
    std::string temp_name(unsigned long n) const {
        std::string head = std::string(kTempPrefix) + std::to_string(static_cast<long>(::getpid())) + "." +
                           std::to_string(n) + ".";
        std::size_t room = head.size() < NAME_MAX ? NAME_MAX - head.size() : 0;
        return head + base_.substr(0, room);
    }

    // Creates the temporary exclusively (never through a symlink planted at
    // its name); -1 with errno set on failure, EEXIST when the name is taken.
    int create(const std::string &name) const {
        return ::openat(dirfd_, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    }
    int remove(const std::string &name) const { return ::unlinkat(dirfd_, name.c_str(), 0); }
    int rename_over(const std::string &name) const { return ::renameat(dirfd_, name.c_str(), dirfd_, base_.c_str()); }

    // The temporary's path as messages show it.
    std::string shown(const std::string &name) const {
        const std::size_t slash = path_.rfind('/');
        return quote((slash == std::string::npos ? std::string() : path_.substr(0, slash + 1)) + name);
    }
    const std::string &path() const { return path_; }
    int dirfd() const { return dirfd_; }

private:
    int dirfd_ = -1;
    std::string path_, base_;
};

// The one way the project writes a file: a new temporary beside the
// destination (SaveTarget: unique name, O_EXCL | O_NOFOLLOW, so never a
// symlink, FIFO or device planted there), written in pieces as they come
// (nothing need be held whole in memory), then flushed, fsync'ed, closed
// and renamed over the destination, and the directory fsync'ed so that the
// rename survives a power cut. Until commit() succeeds the destination is
// untouched; a failure, or destruction without commit(), removes the
// temporary. Errors are PathChecks (messages escaped, errno of the first
// failing step), so that the library and the command share this code.
class AtomicFile {
public:
    AtomicFile() = default;
    AtomicFile(const AtomicFile &) = delete;
    AtomicFile &operator=(const AtomicFile &) = delete;
    ~AtomicFile() { discard(); }

    // The checks of SaveTarget::open, then the temporary created.
    PathCheck open(const std::string &path) {
        PathCheck c = target_.open(path);
        if (!c) return c;
        static std::atomic<unsigned long> counter{0};
        std::string name;
        int fd = -1;
        for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
            name = target_.temp_name(counter.fetch_add(1, std::memory_order_relaxed));
            fd = target_.create(name);
            if (fd < 0 && errno != EEXIST) break;
        }
        // A name that was taken is not ours: only a created one is ever removed.
        if (fd < 0) return {PathProblem::io, "cannot create " + target_.shown(name) + ": " + std::strerror(errno)};
        fd_ = fd;
        tmp_ = std::move(name);
        // On the heap (a save may run on a small thread stack); without
        // memory for it every piece is written as it comes.
        buf_.reset(new (std::nothrow) char[kBufferBytes]);
        return {};
    }

    // Appends n bytes (buffered by 64 KiB); false once a write has failed, after
    // which nothing more is written and commit() reports the failure.
    bool write(const char *data, std::size_t n) {
        if (err_ != 0 || fd_ < 0) return false;
        if (used_ + n > kBufferBytes || !buf_) {
            if (!flush_buffer()) return false;
            if (n >= kBufferBytes || !buf_) return write_all(data, n);
        }
        std::memcpy(buf_.get() + used_, data, n);
        used_ += n;
        return true;
    }
    bool write(std::string_view text) { return write(text.data(), text.size()); }

    // Flush, fsync, close, rename over the destination, fsync the directory.
    PathCheck commit() {
        if (fd_ < 0) return {PathProblem::io, "no file is open"};
        if (err_ == 0) flush_buffer();
        if (err_ == 0 && ::fsync(fd_) != 0) err_ = errno;
        if (::close(fd_) != 0 && err_ == 0) err_ = errno;
        fd_ = -1;
        const std::string shown = target_.shown(tmp_);
        if (err_ == 0 && target_.rename_over(tmp_) == 0) {
            tmp_.clear();
            // The rename is done: a file system that cannot sync a directory
            // (EINVAL) still has the new file in place, so this is no error.
            (void)::fsync(target_.dirfd());
            return {};
        }
        const bool renaming = err_ == 0;
        const int err = renaming ? errno : err_;
        target_.remove(tmp_);
        tmp_.clear();
        if (renaming) {
            return {PathProblem::io, "cannot rename " + shown + " to " + quote(target_.path()) + ": " + std::strerror(err)};
        }
        return {PathProblem::io, "cannot write " + shown + ": " + std::strerror(err)};
    }

    // Closes and removes the temporary (nothing happens after commit()).
    void discard() noexcept {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
        if (!tmp_.empty()) target_.remove(tmp_);
        tmp_.clear();
    }

private:
    bool write_all(const char *p, std::size_t n) {
        while (n > 0) {
            const ssize_t w = ::write(fd_, p, n);
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) {
                // A write of 0 bytes sets no errno: never report a stale one.
                err_ = w < 0 ? errno : EIO;
                return false;
            }
            p += w;
            n -= static_cast<std::size_t>(w);
        }
        return true;
    }
    bool flush_buffer() {
        const bool ok = used_ == 0 || write_all(buf_.get(), used_);
        used_ = 0;
        return ok;
    }

    SaveTarget target_;
    std::string tmp_;
    int fd_ = -1;
    int err_ = 0;
    std::size_t used_ = 0;
    static constexpr std::size_t kBufferBytes = 65536;
    std::unique_ptr<char[]> buf_;
};

// A whole text saved through AtomicFile.
inline PathCheck save_file(const std::string &path, std::string_view text) {
    AtomicFile f;
    PathCheck c = f.open(path);
    if (!c) return c;
    f.write(text);
    return f.commit();
}

// What a save to path would meet now, checked without touching the
// destination: the checks of SaveTarget::open, then a temporary created and
// removed in the directory (so a read-only or full directory, or one without
// write permission, is found before hours of work rather than after).
inline PathCheck check_save_path(const std::string &path) {
    SaveTarget t;
    PathCheck c = t.open(path);
    if (!c) return c;
    for (unsigned long n = 0; n < 100; ++n) {
        // A per-call counter is not needed: a name taken is skipped.
        std::string name = t.temp_name(1000000 + n);
        int fd = t.create(name);
        if (fd >= 0) {
            ::close(fd);
            t.remove(name);
            return {};
        }
        if (errno != EEXIST) {
            return {PathProblem::io, "cannot create a file beside " + quote(path) + " (" + t.shown(name) + "): " +
                                         std::strerror(errno)};
        }
    }
    return {PathProblem::io, "cannot create a file beside " + quote(path) + ": every temporary name is taken"};
}

}  // namespace rover::util
