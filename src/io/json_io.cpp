#include "io/json_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "model/error.hpp"
#include "model/params.hpp"

namespace rover::io {

std::string read_file(const std::string &path) {
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) fail(ROVER_E_IO, "cannot open '" + path + "': " + std::strerror(errno));
    std::string text;
    char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
        if (text.size() + n > kMaxFileBytes) {
            std::fclose(f);
            fail(ROVER_E_LIMIT, "'" + path + "' is larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes");
        }
        text.append(buf, n);
    }
    bool bad = std::ferror(f) != 0;
    int err = errno;
    std::fclose(f);
    if (bad) fail(ROVER_E_IO, "cannot read '" + path + "': " + std::strerror(err));
    return text;
}

namespace {

// A scan that skips strings: the DOM parser has no depth limit of its own.
void check_depth(std::string_view text, const std::string &origin) {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) {
                fail(ROVER_E_PARSE, origin + ": nesting deeper than " + std::to_string(kMaxJsonDepth) +
                                        " levels at byte " + std::to_string(i + 1));
            }
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

}  // namespace

nlohmann::json parse(std::string_view text, const std::string &origin) {
    if (text.size() > kMaxFileBytes) {
        fail(ROVER_E_LIMIT, origin + ": document larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes");
    }
    check_depth(text, origin);
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::exception &e) {
        // parse_error, and out_of_range for a number that overflows a double
        // ("1e400"): both are a bad document, not a library bug.
        // e.what() carries nlohmann's id prefix; keep its position and reason.
        std::string what = e.what();
        auto pos = what.find("] ");
        fail(ROVER_E_PARSE, origin + ": invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
    }
}

void write_atomic(const std::string &path, const std::string &text, std::size_t max_bytes) {
    // Never write a file that its reader would refuse (a tabular policy of a
    // few million abstract states exceeds the JSON limit); the old file stays.
    if (text.size() > max_bytes) {
        fail(ROVER_E_LIMIT, "'" + path + "' would have " + std::to_string(text.size()) +
                                " bytes, over the limit of " + std::to_string(max_bytes) +
                                " bytes that the loaders accept; nothing was written");
    }
    // The temporary is created exclusively (O_EXCL, never through a symlink
    // planted at its predictable name) and its name is unique per call, so
    // that two threads saving to the same path do not write into one file.
    static std::atomic<unsigned long> counter{0};
    std::string tmp;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." +
              std::to_string(counter.fetch_add(1, std::memory_order_relaxed));
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) fail(ROVER_E_IO, "cannot create '" + tmp + "': " + std::strerror(errno));
    std::FILE *f = ::fdopen(fd, "wb");
    if (!f) {
        int err = errno;
        ::close(fd);
        std::remove(tmp.c_str());
        fail(ROVER_E_IO, "cannot create '" + tmp + "': " + std::strerror(err));
    }
    // Report the first failure's errno, not a later call's.
    int err = 0;
    auto step = [&err](bool done) {
        if (!done && err == 0) err = errno ? errno : EIO;
    };
    step(std::fwrite(text.data(), 1, text.size(), f) == text.size());
    step(std::fflush(f) == 0);
    step(::fsync(::fileno(f)) == 0);
    step(std::fclose(f) == 0);
    bool ok = err == 0;
    if (!ok) {
        std::remove(tmp.c_str());
        fail(ROVER_E_IO, "cannot write '" + tmp + "': " + std::strerror(err));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        err = errno;
        std::remove(tmp.c_str());
        fail(ROVER_E_IO, "cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(err));
    }
}

const nlohmann::json &get_member(const nlohmann::json &obj, const char *key, nlohmann::json::value_t type,
                                 const std::string &origin) {
    auto it = obj.find(key);
    if (it == obj.end()) fail(ROVER_E_PARSE, origin + ": missing field \"" + key + "\"");
    bool ok = it->type() == type ||
              (type == nlohmann::json::value_t::number_float && it->is_number()) ||
              (type == nlohmann::json::value_t::number_unsigned && it->is_number_unsigned());
    if (!ok) fail(ROVER_E_PARSE, origin + ": field \"" + key + "\" has the wrong type (" + it->type_name() + ")");
    return *it;
}

double get_number(const nlohmann::json &obj, const char *key, const std::string &origin) {
    double v = get_member(obj, key, nlohmann::json::value_t::number_float, origin).get<double>();
    if (!std::isfinite(v)) fail(ROVER_E_PARSE, origin + ": field \"" + key + "\" is not finite");
    return v;
}

std::uint64_t get_uint(const nlohmann::json &obj, const char *key, const std::string &origin) {
    return get_member(obj, key, nlohmann::json::value_t::number_unsigned, origin).get<std::uint64_t>();
}

}  // namespace rover::io
