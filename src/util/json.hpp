// Reading, parsing and atomically writing the library's JSON files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "util/error.hpp"

namespace rover {
// Limit on parameter and policy files, protecting memory.
inline constexpr std::size_t kMaxFileBytes = 16u * 1024u * 1024u;
}  // namespace rover

namespace rover::io {

// Whole file, refusing files over kMaxFileBytes; throws Error(ROVER_E_IO / ROVER_E_LIMIT).
std::string read_file(const std::string &path);

// Frees a tree without allocating (children first, then the emptied
// containers); depth is bounded by kMaxJsonDepth (or by the writer's
// formats). For nlohmann::json and nlohmann::ordered_json.
template <class Json>
void teardown(Json &j) noexcept {
    if (j.is_array()) {
        auto &a = j.template get_ref<typename Json::array_t &>();
        for (auto &c : a) teardown(c);
        a.clear();  // every element is now a scalar or an empty container
    } else if (j.is_object()) {
        auto &o = j.template get_ref<typename Json::object_t &>();
        for (auto &kv : o) teardown(kv.second);
        o.clear();
    }
}

// Takes a tree the code builds (a file being saved) apart when it goes out
// of scope, so that an exception (bad_alloc) never reaches nlohmann's
// allocating destructor with a large tree.
template <class Json>
class TeardownGuard {
public:
    explicit TeardownGuard(Json &j) : j_(j) {}
    TeardownGuard(const TeardownGuard &) = delete;
    TeardownGuard &operator=(const TeardownGuard &) = delete;
    ~TeardownGuard() { teardown(j_); }

private:
    Json &j_;
};

// A parsed document. Its destructor takes the tree apart from the leaves up
// first: nlohmann::json's own destructor moves a container's children into
// a std::vector it allocates, inside a noexcept path, so destroying a large
// tree when memory is exhausted (the unwinding of a bad_alloc) would call
// std::terminate. Taken apart this way, destruction allocates nothing.
class Document {
public:
    Document() = default;
    Document(Document &&) = default;
    Document &operator=(Document &&) = delete;
    Document(const Document &) = delete;
    ~Document();
    const nlohmann::json &root() const { return root_; }
    nlohmann::json &root() { return root_; }
    // Frees the tree now (before a second parse of the same file, say).
    void clear() noexcept {
        teardown(root_);
        root_ = nullptr;
    }

private:
    nlohmann::json root_;
};

// Parse with the position of the first problem in the message; refuses
// nesting deeper than kMaxJsonDepth before building anything, a key that
// appears twice in one object, more than kMaxJsonMembers object members in
// all, and more than kMaxJsonContainers + (values so far) / 2 arrays and
// objects at any point of the parse (so the tree costs about the same per
// input byte as a legitimate file: `[{},{},...]` is refused after a few
// dozen containers instead of growing to 34 times its size).
Document parse(std::string_view text, const std::string &origin);

// Write to a new ".rover-tmp.<pid>.<n>.<name>" in the destination's
// directory (util/save_path.hpp: created with O_EXCL | O_NOFOLLOW, unique per
// call, its name within NAME_MAX), flush and fsync, then rename over path,
// so that an interrupted or failed save never replaces a good file. A
// destination that exists and is not a regular file (or a symlink to one)
// is refused with ROVER_E_IO, an empty path with ROVER_E_INVALID_ARGUMENT.
// max_bytes: the largest file its reader accepts (the JSON readers' limit
// unless a format says otherwise); a larger text is refused, nothing written.
void write_atomic(const std::string &path, const std::string &text, std::size_t max_bytes = kMaxFileBytes);

inline constexpr int kMaxJsonDepth = 32;
inline constexpr std::size_t kMaxJsonMembers = 4096;
inline constexpr std::size_t kMaxJsonContainers = 64;

// Accessors that name the field in their errors.
double get_number(const nlohmann::json &obj, const char *key, const std::string &origin);
std::uint64_t get_uint(const nlohmann::json &obj, const char *key, const std::string &origin);
const nlohmann::json &get_member(const nlohmann::json &obj, const char *key, nlohmann::json::value_t type,
                                 const std::string &origin);

}  // namespace rover::io
