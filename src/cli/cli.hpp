#pragma once
// aramis-cli plumbing: exit codes of docs/cli.md, argument parsing (io::CommandLine), and the
// command table. Each subcommand lives in its own *_command.cpp.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aramis/io/command_line.hpp"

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
using UsageError = io::UsageError;

// `--key value` (or `--key=value`) options and `--flag`s, parsed against what a command declares.
using Args = io::CommandLine;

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
