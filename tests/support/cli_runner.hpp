#pragma once
// Runs the real aramis-cli binary (ARAMIS_CLI, set by CMake) for contract tests:
// exit code, stdout, and stderr captured per test process (ctest runs tests in
// parallel, so each process has its own capture file).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#ifndef ARAMIS_CLI
#error "ARAMIS_CLI must name the aramis-cli binary"
#endif

namespace aramis::test {

struct CliRun {
  int code;
  std::string out;
};

inline std::string cliErrFile() {
  return (std::filesystem::temp_directory_path() / ("aramis_cli_test." + std::to_string(getpid()) + ".err")).string();
}

inline CliRun runCli(const std::string& args) {
  const std::string cmd = std::string(ARAMIS_CLI) + " " + args + " 2>" + cliErrFile();
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

// What the last runCli of this process wrote on stderr.
inline std::string cliStderr() {
  std::ifstream in(cliErrFile());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace aramis::test
