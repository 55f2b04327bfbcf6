// The --plot helpers (plot.hpp).
#include "plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>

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

void plot_experiment(const std::string &script, const std::string &dir, const std::string &name, const ojson &doc) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw RuntimeError("cannot create " + dir + ": " + ec.message());
    const std::string json = (std::filesystem::path(dir) / (name + ".json")).string();
    const std::string png = (std::filesystem::path(dir) / (name + ".png")).string();
    {
        std::ofstream f(json, std::ios::binary | std::ios::trunc);
        f << doc.dump(2, ' ', false, ojson::error_handler_t::replace) << "\n";
        f.close();
        if (!f) throw RuntimeError("cannot write " + json);
    }
    run_plot_script(script, {name, json, png});
}

}  // namespace rover_cli
