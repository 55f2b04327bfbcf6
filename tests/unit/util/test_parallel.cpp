// ThreadTeam and parallel_blocks (src/util/parallel.hpp): every block runs
// exactly once whatever the thread count, the first exception reaches the
// caller and the team stays usable, and the number of threads changes only
// the time taken.
#include <atomic>
#include <stdexcept>
#include <vector>

#include "util/parallel.hpp"
#include "../unit.hpp"

using rover::ThreadTeam;

static void each_block_once(void **) {
    for (unsigned threads : {1u, 2u, 3u, 8u}) {
        ThreadTeam team(threads);
        for (std::uint64_t blocks : {0ull, 1ull, 2ull, 7ull, 100ull, 1000ull}) {
            std::vector<std::atomic<int>> hits(blocks);
            team.run(blocks, [&](std::uint64_t b) { hits[b].fetch_add(1); });
            for (std::uint64_t b = 0; b < blocks; ++b) assert_int_equal(hits[b].load(), 1);
        }
    }
}

static void rounds_reuse_the_team(void **) {
    ThreadTeam team(2);
    std::atomic<std::uint64_t> sum{0};
    for (int round = 0; round < 500; ++round) team.run(10, [&](std::uint64_t b) { sum += b; });
    assert_int_equal(sum.load(), 500ull * 45ull);
}

static void first_exception_is_rethrown(void **) {
    ThreadTeam team(2);
    bool caught = false;
    try {
        team.run(64, [](std::uint64_t b) {
            if (b == 5) throw std::runtime_error("block 5");
        });
    } catch (const std::runtime_error &e) {
        caught = std::string(e.what()) == "block 5";
    }
    assert_true(caught);
    // The team survives a failed round.
    std::atomic<int> n{0};
    team.run(16, [&](std::uint64_t) { ++n; });
    assert_int_equal(n.load(), 16);
}

static void parallel_blocks_sums_in_any_thread_count(void **) {
    // Per-block results merged in block order: the same bits for any count.
    auto total = [](unsigned threads) {
        std::vector<double> part(37);
        rover::parallel_blocks(part.size(), threads, [&](std::uint64_t b) {
            double s = 0;
            for (int i = 0; i < 1000; ++i) s += 1.0 / (1.0 + b * 1000 + i);
            part[b] = s;
        });
        double t = 0;
        for (double p : part) t += p;
        return t;
    };
    const double one = total(1);
    for (unsigned t : {2u, 3u, 16u}) assert_true(total(t) == one);
}

static void resolve_threads_never_zero(void **) {
    assert_true(rover::resolve_threads(0) >= 1);
    assert_int_equal(rover::resolve_threads(3), 3);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_block_once),
        cmocka_unit_test(rounds_reuse_the_team),
        cmocka_unit_test(first_exception_is_rethrown),
        cmocka_unit_test(parallel_blocks_sums_in_any_thread_count),
        cmocka_unit_test(resolve_threads_never_zero),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
