// Test helpers for the programs that need an X display: spawning processes, and an Xvfb of the
// test process's own.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace test {

inline pid_t spawn(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
    return pid;
}

inline int wait_for(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// One Xvfb per test process, on the first display number from 90 up without a lock file,
// ready once a client can connect. CTest runs these tests under one RESOURCE_LOCK, so two of them
// never race for the same number.
class Xvfb {
  public:
    Xvfb() {
        for (int number = 90; number < 190 && display_.empty(); ++number) {
            const std::string digits = std::to_string(number);
            if (std::filesystem::exists("/tmp/.X" + digits + "-lock")) continue;
            const std::string display = std::string(":").append(digits);
            posix_spawn_file_actions_t actions;
            posix_spawn_file_actions_init(&actions);
            posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
            posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
            // -noreset: root window properties a test sets (Xft.dpi) outlive the client that
            // set them.
            std::vector<std::string> args{"Xvfb",         display,     "-screen", "0",
                                          "1600x1000x24", "-nolisten", "tcp",     "-noreset"};
            std::vector<char*> argv;
            for (std::string& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            if (posix_spawnp(&pid_, "Xvfb", &actions, nullptr, argv.data(), environ) != 0)
                pid_ = -1;
            posix_spawn_file_actions_destroy(&actions);
            if (pid_ <= 0) return;
            const std::string probe =
                "DISPLAY=" + display + " xdotool getdisplaygeometry >/dev/null 2>&1";
            for (int i = 0; i < 100; ++i) {
                if (waitpid(pid_, nullptr, WNOHANG) == pid_) {  // it died: try the next number
                    pid_ = -1;
                    break;
                }
                if (std::system(probe.c_str()) == 0) {
                    display_ = display;
                    break;
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
        }
    }
    ~Xvfb() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            wait_for(pid_);
        }
    }
    const std::string& display() const { return display_; }

  private:
    pid_t pid_ = -1;
    std::string display_;
};

}  // namespace test
