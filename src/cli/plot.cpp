// The --plot helpers (plot.hpp).
#include "plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>

#include "../util/save_path.hpp"
#include "common.hpp"

namespace rover_cli {

std::string plot_script(const char *env_var, const std::string &installed) {
    if (const char *env = std::getenv(env_var)) {
        if (!std::filesystem::exists(env)) throw RuntimeError(std::string("cannot find ") + env + " (named by " + env_var + ")");
        return env;
    }
    if (std::filesystem::exists(installed)) return installed;
    const std::string name = std::filesystem::path(installed).filename().string();
    throw RuntimeError("cannot find " + installed + " (set " + env_var + " to scripts/" + name + ")");
}

void run_plot_script(const std::string &script, const std::vector<std::string> &args) {
    std::vector<std::string> words{"python3", script};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char *> argv;
    for (std::string &w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    std::string shown = script;
    for (const std::string &a : args) shown += " " + a;
    pid_t pid = fork();
    if (pid < 0) throw RuntimeError("cannot start /usr/bin/python3");
    if (pid == 0) {
        execv("/usr/bin/python3", argv.data());
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0) {
        if (errno != EINTR) throw RuntimeError("cannot wait for the plotting script");
    }
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        throw RuntimeError("plotting failed (" + shown + "; it needs /usr/bin/python3 with matplotlib)");
    }
}

std::string check_plot_dir(const std::string &dir, const std::string &name) {
    if (dir.empty()) throw UsageError("--plot: expected a directory name, got an empty string");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw RuntimeError("--plot: cannot create the directory " + quoted(dir) + ": " + ec.message() +
                               " (checked before starting; nothing was run)");
    const std::string json = (std::filesystem::path(dir) / (name + ".json")).string();
    const std::string png = (std::filesystem::path(dir) / (name + ".png")).string();
    check_writable("--plot", json);
    check_writable("--plot", png);
    return json;
}

void plot_experiment(const std::string &script, const std::string &dir, const std::string &name, const ojson &doc) {
    const std::string json = check_plot_dir(dir, name);
    const std::string png = (std::filesystem::path(dir) / (name + ".png")).string();
    std::string text = doc.dump(2, ' ', false, ojson::error_handler_t::replace) + "\n";
    if (const rover::util::PathCheck c = rover::util::save_file(json, text); !c) {
        throw RuntimeError("--plot: cannot save " + quoted(json) + ": " + c.message);
    }
    run_plot_script(script, {name, json, png});
}

}  // namespace rover_cli
