#pragma once
// Running the topomatch binary from the CLI tests: one shell command, its
// exit code and what it printed on each stream.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace topomatch::testing {

struct CliResult {
  int code = -1;
  std::string out, err;
};

/// Quoted for the shell (test paths hold no single quote).
inline std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `command` through the shell with standard input closed and both
/// outputs captured in files of `dir`.
inline CliResult run_shell(const std::string& command, const std::filesystem::path& dir) {
  const std::string full = command + " >" + q(dir / "out.txt") + " 2>" + q(dir / "err.txt") + " </dev/null";
  const int status = std::system(full.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(dir / "out.txt");
  r.err = read_file(dir / "err.txt");
  return r;
}

/// `topomatch ARGS`.
inline CliResult run_topomatch(const std::string& args, const std::filesystem::path& dir) {
  return run_shell("'" + std::string(TOPOMATCH_EXE) + "' " + args, dir);
}

}  // namespace topomatch::testing
