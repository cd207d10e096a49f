// Runs the kickscope executable as a child of a benchmark and reports its exit code, wall and CPU time and peak
// memory.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

namespace kickscope::bench {

struct ChildRun {
  int exit_code = -1;
  double seconds = 0.0;
  double cpu_seconds = 0.0;  ///< user + system time of the child, all its threads
  double peak_mb = 0.0;      ///< the child's maximum resident set size
};

/// Runs KICKSCOPE_EXE with `args` (stdout to /dev/null) and waits for it.
inline ChildRun run_kickscope(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string name = "kickscope";
  argv.push_back(name.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    execv(KICKSCOPE_EXE, argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  ChildRun r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.cpu_seconds = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                  1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.peak_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;
  return r;
}

}  // namespace kickscope::bench
