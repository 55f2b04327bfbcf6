#include "jobs.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

namespace rover_cli {

void run_jobs(std::size_t jobs, unsigned workers, const std::function<void(std::size_t)> &job) {
    std::vector<std::exception_ptr> errors(jobs);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t i = next++; i < jobs; i = next++) {
            try {
                job(i);
            } catch (...) {
                errors[i] = std::current_exception();
            }
        }
    };
    workers = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(workers, jobs)));
    std::vector<std::thread> pool;
    try {
        for (unsigned w = 1; w < workers; ++w) pool.emplace_back(work);
    } catch (const std::system_error &) {
    } catch (const std::bad_alloc &) {
    }
    work();
    for (auto &t : pool) t.join();
    for (auto &e : errors) {
        if (e) std::rethrow_exception(e);
    }
}

}  // namespace rover_cli
