#pragma once
// Runs the nefsim command line as a user would, for the tests: `nefsim ARGS 2>&1`.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace nefsim::test {

struct CliResult {
  int code;
  std::string output;  // stdout and stderr
};

/// `env` is prepended to the command line ("NAME=value"), for variables the command reads.
inline CliResult run_cli(const std::string& args, const std::string& env = "") {
  const std::string cmd =
      (env.empty() ? "" : env + " ") + std::string(NEFSIM_CLI) + " " + args + " 2>&1";
  CliResult r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace nefsim::test
