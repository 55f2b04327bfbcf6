// Running cells: one cell from the C API, and the cells of one process on
// threads (docs/sweep.md, "Cells and their index").
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "kinds.hpp"
#include "sweep.hpp"

namespace rover_sweep {

namespace {

void check(int rc, const std::string &what) {
    if (rc != ROVER_OK) throw SweepError(what + ": " + rover_last_error());
}


}  // namespace

Model base_model(const Spec &spec) {
    rover_model *m = nullptr;
    if (spec.model_path.empty()) {
        check(rover_model_create(&m), "cannot create the model");
    } else {
        check(rover_model_create_from_file(&m, spec.model_path.c_str()), spec.source + ": at /model");
    }
    return Model(m);
}

json run_cell(const Spec &spec, const rover_model *base, const Cell &cell, std::uint32_t eval_threads) {
    const auto start = std::chrono::steady_clock::now();
    const std::string where = "cell " + std::to_string(cell.index);
    rover_model *mp = nullptr;
    check(rover_model_clone(&mp, base), where + ": cannot copy the model");
    Model model(mp);
    for (std::size_t k = 0; k < spec.params.size(); ++k) {
        const Param &p = spec.params[k];
        check(rover_model_set(model.get(), p.name.c_str(), p.values[cell.value_index[k]]), where);
    }
    const PolicySpec &ps = spec.policies[cell.policy];
    json line = spec.cell_identity(cell);
    Policy policy = make_policy(ps, model.get(), cell, eval_threads, line, where);
    rover_evaluate_options eo = ROVER_EVALUATE_OPTIONS_INIT;
    eo.seed = cell.seed;
    eo.threads = eval_threads;
    rover_summary s{};
    check(rover_evaluate_ext(model.get(), policy.get(), spec.episodes, &eo, &s), where + ": evaluation");
    line["mean"] = s.mean;
    line["sd"] = s.sd;
    line["se"] = s.se;
    line["min"] = s.min;
    line["max"] = s.max;
    if (ps.kind == "solve") line["lower"] = s.mean;  // the bracket: a policy's value is a lower bound
    line["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return line;
}

void run_local(const Spec &spec, const PendingCells &pending, unsigned workers, Appender &out,
               const std::function<void(std::uint64_t)> &progress) {
    Model base = base_model(spec);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    std::exception_ptr error;
    std::uint64_t finished = 0;
    auto work = [&] {
        try {
            for (;;) {
                if (stop.load()) return;
                std::size_t k = next.fetch_add(1);
                if (k >= pending.size()) return;
                json line = run_cell(spec, base.get(), spec.cell(pending.at(k)), 1);
                const std::string text = line.dump();
                std::lock_guard<std::mutex> lock(mutex);
                out.append(text);
                ++finished;
                if (progress) progress(finished);
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex);
            if (!error) error = std::current_exception();
            stop.store(true);
        }
    };
    workers = std::max(1u, std::min<unsigned>(workers, static_cast<unsigned>(std::max<std::size_t>(pending.size(), 1))));
    std::vector<std::thread> threads;
    for (unsigned w = 1; w < workers; ++w) threads.emplace_back(work);
    work();
    for (auto &t : threads) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace rover_sweep
