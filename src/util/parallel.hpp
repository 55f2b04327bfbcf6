// Runs fn(block) for block = 0..blocks-1 on up to `threads` std::threads.
// Work is split into blocks whose boundaries depend only on the problem
// size, never on the thread count, which is what makes results identical
// for every thread count. The first exception thrown by any block is
// rethrown in the caller after all threads have joined. If threads cannot
// be created, the blocks run on fewer (at least the caller's).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace rover {

unsigned resolve_threads(unsigned requested);  // 0 -> hardware concurrency

// The threads of parallel_blocks, kept for many short rounds (the solver's
// time slices, hundreds per solve): started once, they wait between rounds,
// since starting and joining them in every round costs more than a round's
// own imbalance. In a round any thread takes the next block; the first
// exception stops the round and is rethrown in the caller. One caller at a
// time: a team is not shared between threads.
class ThreadTeam {
public:
    explicit ThreadTeam(unsigned threads);  // fewer if the system cannot start them
    ~ThreadTeam();
    ThreadTeam(const ThreadTeam &) = delete;
    ThreadTeam &operator=(const ThreadTeam &) = delete;

    template <class Fn>
    void run(std::uint64_t blocks, Fn &&fn) {
        if (workers_.empty() || blocks <= 1) {
            for (std::uint64_t b = 0; b < blocks; ++b) fn(b);
            return;
        }
        using F = std::remove_reference_t<Fn>;
        run_erased(blocks, [](void *f, std::uint64_t b) { (*static_cast<F *>(f))(b); },
                   const_cast<void *>(static_cast<const void *>(&fn)));
    }

private:
    using Call = void (*)(void *, std::uint64_t);
    void run_erased(std::uint64_t blocks, Call call, void *fn);
    void work();
    void loop();

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable go_, done_;
    std::uint64_t round_ = 0;  // incremented to start a round
    unsigned busy_ = 0;        // workers still in the current round
    bool quit_ = false;
    // The current round, written under the mutex before it starts.
    std::uint64_t blocks_ = 0;
    Call call_ = nullptr;
    void *fn_ = nullptr;
    std::atomic<std::uint64_t> next_{0};
    std::atomic<bool> stop_{false};
    std::exception_ptr error_;
};

// One round of a team of at most `threads` (no more than the blocks): when
// the system cannot start another thread (EAGAIN: a thread or memory limit;
// bad_alloc for the pool itself) the work runs on the threads already
// started and the caller, so fewer threads change only the time taken.
template <class Fn>
void parallel_blocks(std::uint64_t blocks, unsigned threads, Fn &&fn) {
    if (threads > blocks) threads = static_cast<unsigned>(blocks);
    ThreadTeam team(threads);
    team.run(blocks, fn);
}

}  // namespace rover
