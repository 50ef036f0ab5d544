// Runs the stickslip program for end-to-end tests: exit status, stdout, stderr.
#pragma once

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>
#include <unistd.h>

namespace stickslip::testing {

struct Run {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh temporary file name, "stickslip-test-PID-N.what".
inline std::filesystem::path temp_name(const std::string& what) {
  return std::filesystem::temp_directory_path() /
         ("stickslip-test-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()) + "." + what);
}

// Runs the program with `args` through the shell; stdout is captured, or sent to `stdout_path`
// (e.g. /dev/full) when given.
inline Run run_cli_to(const std::string& args, const std::string& stdout_path) {
  const auto out = temp_name("out"), err = temp_name("err");
  const std::string cmd = std::string(STICKSLIP_BINARY) + " " + args + " > " + (stdout_path.empty() ? out.string() : stdout_path) +
                          " 2> " + err.string();
  const int raw = std::system(cmd.c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  if (stdout_path.empty()) r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

inline Run run_cli(const std::string& args) { return run_cli_to(args, ""); }

// Runs the program with `args` (split at spaces; no quoting), sends it SIGINT after `delay`
// seconds, and waits. `seconds` is the time from the signal to its exit.
struct Interrupted {
  int status = -1;
  bool signalled = false;  // killed by a signal instead of exiting
  double seconds = 0.0;
  std::string out, err;
};

inline Interrupted run_and_interrupt(const std::string& args, double delay) {
  std::vector<std::string> words{STICKSLIP_BINARY};
  std::stringstream ss(args);
  for (std::string w; ss >> w;) words.push_back(w);
  const auto out = temp_name("out"), err = temp_name("err");
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  Interrupted r;
  ::usleep(static_cast<useconds_t>(delay * 1e6));
  ::kill(pid, SIGINT);
  const auto t0 = std::chrono::steady_clock::now();
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.signalled = WIFSIGNALED(raw);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace stickslip::testing
