#include "suggest.hpp"

#include <algorithm>
#include <cstddef>

#include "common.hpp"

namespace rover_cli {

namespace {

// Optimal string alignment distance (Damerau-Levenshtein without
// overlapping edits): a swap of two neighbouring letters counts as one.
std::size_t edit_distance(const std::string &a, const std::string &b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
            }
        }
    }
    return d[n][m];
}

// The part of a name that is typed: "--episodes" and "episodes" compare alike.
std::string bare(const std::string &s) {
    std::size_t i = 0;
    while (i < s.size() && s[i] == '-') ++i;
    return s.substr(i);
}

}  // namespace

std::string nearest_name(const std::string &word, const std::vector<std::string> &candidates) {
    const std::string w = bare(word);
    if (w.empty() || w.size() > 64) return "";
    const std::size_t limit = std::max<std::size_t>(1, w.size() / 3);
    std::string best;
    std::size_t best_d = limit + 1;
    for (const std::string &c : candidates) {
        const std::string b = bare(c);
        if (b == w || b.empty()) continue;
        std::size_t dist = edit_distance(w, b);
        // A word that is the start of exactly one longer name ("--checkpoint"
        // for "--checkpoint-every") is as likely a typo as one edit.
        if (dist > limit && w.size() >= 4 && b.compare(0, w.size(), w) == 0) dist = limit;
        if (dist < best_d) {
            best_d = dist;
            best = c;
        }
    }
    return best;
}

std::string did_you_mean(const std::string &word, const std::vector<std::string> &candidates) {
    const std::string n = nearest_name(word, candidates);
    return n.empty() ? std::string() : "; did you mean " + quoted(n) + "?";
}

}  // namespace rover_cli
