// Runs the kickscope executable in a test and captures its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_dir.h"

namespace kickscope::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `KICKSCOPE_EXE args` through the shell (args are passed verbatim: quote them yourself); `prefix` goes
/// before the program, e.g. "env TMPDIR=/x ".
inline RunResult run_kickscope(const std::string& args, const std::string& prefix = "") {
  TempDir dir;
  const std::string out = dir.file("stdout");
  const std::string err = dir.file("stderr");
  const std::string cmd = prefix + "'" + KICKSCOPE_EXE + "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace kickscope::testing
