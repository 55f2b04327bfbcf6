// Fuzz target (d): the sweep file reader (src/sweep/spec.cpp, kinds.cpp),
// which runs in rover-mdp sweep and rover-mdp-sweep-mpi rather than in the
// library: a client of src/sweep, as those programs are.
//
// rover_sweep::parse_spec() over arbitrary bytes, without the validation
// on models (which loads the files a spec names and builds learners of any
// size). A refused file is a SpecError (or SweepError) with a message that
// names the file; anything else (another exception, a crash, a sanitizer
// report) is a finding. On success: the cell index is a bijection (the
// first, middle and last cells decode and re-encode to themselves), a
// cell's identity names its index, the pending order covers every cell
// once at its ends, the canonical dump parses again to the same hash.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sweep.hpp"

namespace {

[[noreturn]] void violated(const char *what, const std::string &detail) {
    std::fprintf(stderr, "fuzz invariant violated: %s: %s\n", what, detail.c_str());
    std::abort();
}

void check(bool ok, const char *what, const std::string &detail = {}) {
    if (!ok) violated(what, detail);
}

bool names_files(const rover_sweep::Spec &spec) {
    if (!spec.model_path.empty()) return true;
    for (const rover_sweep::PolicySpec &p : spec.policies) {
        if (p.kind == "file" || !p.learn.warm_start.empty() || !p.learn.potential.empty() ||
            (!p.learn.warm_start_policy.empty() && p.learn.warm_start_policy.rfind("threshold:", 0) != 0)) {
            return true;
        }
    }
    return false;
}

void check_cells(const rover_sweep::Spec &spec) {
    const std::uint64_t n = spec.cell_count();
    check(n >= 1 && n <= (1ull << 53), "cell count", std::to_string(n));
    for (std::uint64_t i : {std::uint64_t{0}, n / 2, n - 1}) {
        rover_sweep::Cell c = spec.cell(i);
        check(c.index == i && c.policy < spec.policies.size() && c.seed_index < spec.seeds.size(), "cell decodes",
              std::to_string(i));
        std::uint64_t combo = 0;
        for (std::size_t k = 0; k < spec.params.size(); ++k) {
            check(c.value_index[k] < spec.params[k].values.size(), "value index");
            combo = combo * spec.params[k].values.size() + c.value_index[k];
        }
        check(combo == c.combo, "combination re-encodes");
        check((combo * spec.policies.size() + c.policy) * spec.seeds.size() + c.seed_index == i, "index re-encodes",
              std::to_string(i));
        rover_sweep::json id = spec.cell_identity(c);
        check(id["cell"] == i && id["seed"] == c.seed, "identity names the cell");
    }
    rover_sweep::PendingCells pending(spec, {});
    check(pending.size() == n, "every cell pending");
    check(pending.at(0) < n && pending.at(n - 1) < n, "pending ends are cells");
    if (n > 1) {
        rover_sweep::DoneSet done = {pending.at(0)};
        rover_sweep::PendingCells rest(spec, done);
        check(rest.size() == n - 1 && rest.at(0) != pending.at(0), "a done cell is skipped");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    const std::string text(reinterpret_cast<const char *>(data), size);
    rover_sweep::Spec spec;
    try {
        spec = rover_sweep::parse_spec(text, "fuzz.json", "", false);
    } catch (const rover_sweep::SpecError &e) {
        check(std::string(e.what()).rfind("fuzz.json", 0) == 0, "a refusal names the file", e.what());
        return 0;
    } catch (const rover_sweep::SweepError &) {
        return 0;
    }
    check_cells(spec);
    if (!names_files(spec)) {
        const std::string hash = rover_sweep::spec_hash(spec);
        rover_sweep::Spec again = rover_sweep::parse_spec(spec.root().dump(), "fuzz.json", "", false);
        check(rover_sweep::spec_hash(again) == hash, "the canonical dump has the same hash");
        check(again.cell_count() == spec.cell_count(), "the canonical dump has the same cells");
    }
    return 0;
}
