// The one reader of JSON input: the library's files (through util/json.hpp,
// which turns its errors into the library's status codes) and the sweep
// runners' files (sweep files, result lines, the state file), which link only
// the public C API and so share this header rather than a compiled function.
//
// Header-only and without library types, as escape.hpp and save_path.hpp.
// Limits, checked before the input costs memory:
//   - kMaxJsonBytes bytes in all (read_json_file() stops reading there, so a
//     device such as /dev/zero is refused after that many bytes);
//   - nesting deeper than kMaxJsonDepth levels (found by a scan before any
//     tree is built: nlohmann-json's copy and destruction recurse);
//   - a key twice in one object;
//   - more than kMaxJsonMembers object members in all;
//   - more than kMaxJsonContainers + (values so far) / 2 arrays and objects
//     at any point (so the tree costs about the same per input byte as a
//     legitimate file: `[{},{},...]` is refused after a few dozen containers
//     instead of growing to 34 times its size).
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "escape.hpp"

namespace rover::util {

inline constexpr std::size_t kMaxJsonBytes = 16u * 1024u * 1024u;
inline constexpr int kMaxJsonDepth = 32;
inline constexpr std::size_t kMaxJsonMembers = 4096;
inline constexpr std::size_t kMaxJsonContainers = 64;

enum class JsonProblem {
    too_large,     // over the byte limit
    too_deep,      // nesting over kMaxJsonDepth
    duplicate_key, // a key twice in one object
    too_many,      // members or containers over their limits
    invalid,       // not JSON (or a number that overflows a double)
    unreadable     // the file could not be opened or read (read_json_file)
};

// The message is complete ("ORIGIN: ..."), escaped and printable. byte is the
// 1-based offset where the reader stopped (0 when it does not apply); detail
// is the JSON library's own text for `invalid` ("parse error at line 2,
// column 15: ..."), for readers that format their own message.
struct JsonError : std::runtime_error {
    JsonError(JsonProblem p, std::size_t at, const std::string &message, std::string why = {})
        : std::runtime_error(message), problem(p), byte(at), detail(std::move(why)) {}
    JsonProblem problem;
    std::size_t byte;
    std::string detail;
};

// Frees a tree without allocating (children first, then the emptied
// containers); its depth is bounded by kMaxJsonDepth (or by the writer's
// formats). For nlohmann::json and nlohmann::ordered_json.
template <class Json>
void json_teardown(Json &j) noexcept {
    if (j.is_array()) {
        auto &a = j.template get_ref<typename Json::array_t &>();
        for (auto &c : a) json_teardown(c);
        a.clear();  // every element is now a scalar or an empty container
    } else if (j.is_object()) {
        auto &o = j.template get_ref<typename Json::object_t &>();
        for (auto &kv : o) json_teardown(kv.second);
        o.clear();
    }
}

// A parsed document. Its destructor takes the tree apart from the leaves up
// first: nlohmann-json's own destructor moves a container's children into
// a std::vector it allocates, inside a noexcept path, so destroying a large
// tree when memory is exhausted (the unwinding of a bad_alloc) would call
// std::terminate. Taken apart this way, destruction allocates nothing.
template <class Json>
class JsonDocument {
public:
    JsonDocument() = default;
    JsonDocument(JsonDocument &&) = default;
    JsonDocument &operator=(JsonDocument &&) = delete;
    JsonDocument(const JsonDocument &) = delete;
    ~JsonDocument() { json_teardown(root_); }
    const Json &root() const { return root_; }
    Json &root() { return root_; }
    // Frees the tree now (before a second parse of the same file, say).
    void clear() noexcept {
        json_teardown(root_);
        root_ = nullptr;
    }

private:
    Json root_;
};

namespace json_detail {

// A scan that skips strings: the DOM parser has no depth limit of its own.
inline void check_depth(std::string_view text, const std::string &origin) {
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
                throw JsonError(JsonProblem::too_deep, i + 1,
                                origin + ": nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels at byte " +
                                    std::to_string(i + 1));
            }
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

// Builds the tree from nlohmann's SAX events (its SAX parser is iterative),
// so that the root is ours to take apart when the parse fails (out of memory
// included), and refuses what no rover-mdp file contains before it costs
// memory.
template <class Json>
class Builder {
public:
    Builder(Json &root, const std::string &origin) : root_(root), origin_(origin) {}

    bool null() { return put(Json(nullptr)); }
    bool boolean(bool v) { return put(Json(v)); }
    bool number_integer(typename Json::number_integer_t v) { return put(Json(v)); }
    bool number_unsigned(typename Json::number_unsigned_t v) { return put(Json(v)); }
    bool number_float(typename Json::number_float_t v, const typename Json::string_t &) { return put(Json(v)); }
    bool string(typename Json::string_t &v) { return put(Json(std::move(v))); }
    bool binary(typename Json::binary_t &) { return put(Json(nullptr)); }  // not produced by the JSON reader
    bool start_object(std::size_t) { return open(Json::value_t::object); }
    bool start_array(std::size_t) { return open(Json::value_t::array); }
    bool end_object() { return close(); }
    bool end_array() { return close(); }
    bool key(typename Json::string_t &k) {
        auto &obj = stack_.back()->template get_ref<typename Json::object_t &>();
        if (++members_ > kMaxJsonMembers) {
            throw JsonError(JsonProblem::too_many, 0,
                            origin_ + ": more than " + std::to_string(kMaxJsonMembers) +
                                " object members in all; no rover-mdp file has that many");
        }
        auto [it, inserted] = obj.emplace(k, Json());
        if (!inserted) {
            throw JsonError(JsonProblem::duplicate_key, 0,
                            origin_ + ": duplicate key \"" + escape(k) + "\" in one object (each key may appear once)");
        }
        slot_ = &it->second;
        return true;
    }
    bool parse_error(std::size_t position, const std::string &, const nlohmann::detail::exception &e) {
        // parse_error, and out_of_range for a number that overflows a double
        // ("1e400"): both are a bad document, not a library bug.
        // e.what() carries nlohmann's id prefix; keep its position and reason.
        std::string what = e.what();
        auto pos = what.find("] ");
        std::string why = sanitize(pos == std::string::npos ? what : what.substr(pos + 2));
        throw JsonError(JsonProblem::invalid, position, origin_ + ": invalid JSON: " + why, why);
    }

private:
    Json *place(Json &&v) {
        if (stack_.empty()) {
            root_ = std::move(v);
            return &root_;
        }
        Json &top = *stack_.back();
        if (top.is_array()) return &top.template get_ref<typename Json::array_t &>().emplace_back(std::move(v));
        *slot_ = std::move(v);
        return slot_;
    }
    bool put(Json &&v) {
        ++values_;
        place(std::move(v));
        return true;
    }
    bool open(typename Json::value_t t) {
        // A container costs tens of bytes, a scalar 16: a tree of mostly
        // empty or one-element containers is the expensive kind.
        if (++containers_ > kMaxJsonContainers + values_ / 2 + stack_.size()) {
            throw JsonError(JsonProblem::too_many, 0,
                            origin_ + ": more arrays and objects than values (" + std::to_string(containers_) +
                                " containers for " + std::to_string(values_) +
                                " values so far); no rover-mdp file is shaped like that");
        }
        stack_.push_back(place(Json(t)));
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }

    Json &root_;
    const std::string &origin_;
    std::vector<Json *> stack_;
    Json *slot_ = nullptr;
    std::size_t members_ = 0, containers_ = 0, values_ = 0;
};

}  // namespace json_detail

// Parses text under the limits above; throws JsonError (or bad_alloc).
// origin names the input in the messages.
template <class Json = nlohmann::json>
JsonDocument<Json> read_json(std::string_view text, const std::string &origin, std::size_t max_bytes = kMaxJsonBytes) {
    if (text.size() > max_bytes) {
        throw JsonError(JsonProblem::too_large, max_bytes + 1,
                        origin + ": document larger than the limit of " + std::to_string(max_bytes) + " bytes");
    }
    json_detail::check_depth(text, origin);
    JsonDocument<Json> doc;
    json_detail::Builder<Json> b(doc.root(), origin);
    // Exceptions (ours, bad_alloc) leave through sax_parse; doc's destructor
    // frees the partial tree without allocating.
    Json::sax_parse(text.begin(), text.end(), &b);
    return doc;
}

// The bytes of a file, at most max_bytes (one more is an error: reading
// stops there, so /dev/zero or an endless FIFO is refused at once). The
// messages give the OS's reason ("No such file or directory"). A FIFO is
// read as a stream (`<(...)` in a shell), a directory refused.
inline std::string read_json_file(const std::string &path, std::size_t max_bytes = kMaxJsonBytes,
                                  const char *what = "the file") {
    int fd;
    do {
        fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) {
        throw JsonError(JsonProblem::unreadable, 0,
                        std::string("cannot read ") + what + " " + quote(path) + ": " + std::strerror(errno));
    }
    struct stat st;
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        ::close(fd);
        throw JsonError(JsonProblem::unreadable, 0,
                        std::string("cannot read ") + what + " " + quote(path) + ": it is a directory");
    }
    std::string text;
    char buf[65536];
    for (;;) {
        ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            int err = errno;
            ::close(fd);
            throw JsonError(JsonProblem::unreadable, 0,
                            std::string("cannot read ") + what + " " + quote(path) + ": " + std::strerror(err));
        }
        if (n == 0) break;
        if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
            ::close(fd);
            throw JsonError(JsonProblem::too_large, max_bytes + 1,
                            quote(path) + " is larger than the limit of " + std::to_string(max_bytes) + " bytes");
        }
        text.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return text;
}

}  // namespace rover::util
