#pragma once
// aramis-cli plumbing: exit codes of docs/cli.md, argument parsing, and the
// command table. Each subcommand lives in its own *_command.cpp.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace aramis::storage {
class StoreError;
}

namespace aramis::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 2,  // bad arguments or malformed input
  kExitRejected = 3,  // a demonstration that is not an instance of the task
  kExitUnsafe = 4,    // no safe plan or instantiation (collision, speed, reach)
  kExitLinkLost = 5,  // a controller stopped answering
};

// Bad arguments or malformed input: printed on stderr, exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `--key value` options and `--flag`s, parsed against what a command declares.
class Args {
 public:
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& options,
       const std::vector<std::string>& flags);
  bool help() const { return help_; }
  bool flag(const std::string& name) const;
  std::optional<std::string> get(const std::string& name) const;
  std::string require(const std::string& name) const;
  double number(const std::string& name, double fallback) const;
  // A number within [lo, hi] (UsageError naming the option, the value and the range).
  double numberIn(const std::string& name, double fallback, double lo, double hi) const;
  // A whole number within [lo, hi], written as digits (no sign, fraction or exponent); the message quotes the
  // text as given ("99999999999999999999", not an overflowed value).
  long long integer(const std::string& name, long long fallback, long long lo, long long hi) const;
  const std::vector<std::string>& positional() const { return positional_; }
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> flags_set_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

struct Command {
  std::string name;
  std::string summary;
  std::string usage;  // full help text
  std::vector<std::string> options;
  std::vector<std::string> flags;
  int (*run)(const Args&);
};

const std::vector<Command>& commands();

// Command definitions (one per file).
Command ikCommand();
Command obbCommand();
Command reachCommand();
Command teleopCommand();
Command consoleCommand();
Command dbCommand();  // db_command.cpp; storeExitCode maps a StoreError to the exit code
int storeExitCode(const storage::StoreError& e);
Command robotCommand();
Command rtBenchCommand();
unsigned maxLost(const Args& args);  // --max-lost, --reply-timeout-ms of robot and rt-bench (robot_command.cpp)
long long replyTimeoutMs(const Args& args);
Command vobsCommand();
Command skillCommand();
Command keyframesCommand();
Command studyCommand();

}  // namespace aramis::cli
