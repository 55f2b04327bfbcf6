// Runs fn(block) for block = 0..blocks-1 on up to `threads` std::threads.
// Work is split into blocks whose boundaries depend only on the problem
// size, never on the thread count, which is what makes results identical
// for every thread count. The first exception thrown by any block is
// rethrown in the caller after all threads have joined.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rover {

unsigned resolve_threads(unsigned requested);  // 0 -> hardware concurrency

template <class Fn>
void parallel_blocks(std::uint64_t blocks, unsigned threads, Fn &&fn) {
    if (threads > blocks) threads = static_cast<unsigned>(blocks);
    if (threads <= 1) {
        for (std::uint64_t b = 0; b < blocks; ++b) fn(b);
        return;
    }
    std::atomic<std::uint64_t> next{0};
    std::atomic<bool> stop{false};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        try {
            for (;;) {
                if (stop.load(std::memory_order_relaxed)) return;
                std::uint64_t b = next.fetch_add(1, std::memory_order_relaxed);
                if (b >= blocks) return;
                fn(b);
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
            stop = true;
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    try {
        for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
    } catch (...) {
        stop = true;
        for (auto &th : pool) th.join();
        throw;
    }
    worker();
    for (auto &th : pool) th.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace rover
