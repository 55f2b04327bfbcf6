// Names are bytes: a file name, a key or a field of a hostile file may hold
// control characters (a terminal escape sequence) or bytes that are not
// UTF-8. Every message or JSON output that quotes input passes it through
// escape() (or the whole message through sanitize()), so that what is
// printed is always printable, valid UTF-8 and names the same bytes.
//
// Header-only and dependency-free on purpose: the library and the rover-mdp
// command (which links only the public C API) share this one definition.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rover::util {

// Length of the well-formed UTF-8 sequence at p (1 to 4), or 0 when the bytes
// there are not one (overlong forms, surrogates and code points past
// U+10FFFF are not well formed). C1 controls (U+0080..U+009F) count as
// ill-formed here: terminals act on them like ESC sequences.
inline std::size_t utf8_sequence(const unsigned char *p, std::size_t n) noexcept {
    const unsigned char c = p[0];
    if (c < 0x80) return 1;
    std::size_t len;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
        if (c == 0xC2) lo = 0xA0;
    } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else {
        return 0;
    }
    if (n < len) return 0;
    if (p[1] < lo || p[1] > hi) return 0;
    for (std::size_t k = 2; k < len; ++k) {
        if (p[k] < 0x80 || p[k] > 0xBF) return 0;
    }
    return len;
}

// Calls put(data, len) for each unit of s: a printable ASCII byte or a
// well-formed UTF-8 sequence as it is; every control byte (0x00..0x1F,
// 0x7F), every byte of a C1 control and every byte that is not part of
// well-formed UTF-8 as the four characters \xHH; with escape_backslash, "\"
// as "\\", so that the escaped text names exactly one byte string.
template <class Sink>
void escape_to(std::string_view s, bool escape_backslash, Sink &&put) {
    static const char hex[] = "0123456789abcdef";
    const auto *p = reinterpret_cast<const unsigned char *>(s.data());
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = p[i];
        if (c == '\\' && escape_backslash) {
            put("\\\\", 2);
            ++i;
            continue;
        }
        std::size_t len = (c >= 0x20 && c < 0x7F) ? 1 : c >= 0x80 ? utf8_sequence(p + i, n - i) : 0;
        if (len == 0) {
            const char e[4] = {'\\', 'x', hex[c >> 4], hex[c & 0xF]};
            put(e, 4);
            ++i;
            continue;
        }
        put(s.data() + i, len);
        i += len;
    }
}

// The escaped form of a name (file name, key, format string) to quote in a
// message or to put in JSON output: printable, valid UTF-8, one-to-one.
inline std::string escape(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    escape_to(s, true, [&out](const char *d, std::size_t k) { out.append(d, k); });
    return out;
}

// 'name', escaped: how messages quote a file name.
inline std::string quote(std::string_view s) { return "'" + escape(s) + "'"; }

// A whole message made of text that may already hold escapes: control and
// non-UTF-8 bytes are escaped, backslashes are left alone.
inline std::string sanitize(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    escape_to(s, false, [&out](const char *d, std::size_t k) { out.append(d, k); });
    return out;
}

// sanitize() into a fixed buffer (always NUL-terminated, truncated to cap),
// allocating nothing: for the error buffer of the exception barrier.
inline void sanitize_into(char *dst, std::size_t cap, const char *src) noexcept {
    if (cap == 0) return;
    std::size_t w = 0;
    escape_to(std::string_view(src ? src : ""), false, [&](const char *d, std::size_t k) {
        // Whole units only, so that a truncated message stays valid UTF-8.
        if (w + k < cap) {
            for (std::size_t j = 0; j < k; ++j) dst[w++] = d[j];
        } else {
            cap = w + 1;
        }
    });
    dst[w] = '\0';
}

}  // namespace rover::util
