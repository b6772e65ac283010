// aramis-cli: the headless command line of ARAMIS (docs/cli.md).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "aramis/io/csv.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/sim/sim_robot_process.hpp"
#include "aramis/storage/store_error.hpp"
#include "cli.hpp"

namespace aramis::cli {

const std::vector<Command>& commands() {
  // clang-format off
  static const std::vector<Command> all = {
      ikCommand(),
      obbCommand(),
      reachCommand(),
      vobsCommand(),
      teleopCommand(),
      consoleCommand(),
      dbCommand(),
      robotCommand(),
      rtBenchCommand(),
      skillCommand(),
      keyframesCommand(),
      studyCommand(),
  };
  // clang-format on
  return all;
}

namespace {

void printOverview(std::FILE* out) {
  std::fprintf(out,
               "usage: aramis-cli <command> [options]   (aramis-cli <command> --help for details)\n\n"
               "Headless ARAMIS: kinematics, planning and skill transfer against simulated robots.\n"
               "Units: mm, s, rad, N. Exit codes: 0 ok, 2 bad arguments or input, 3 rejected,\n"
               "4 no safe solution, 5 controller link lost.\n\ncommands:\n");
  for (const Command& c : commands()) std::fprintf(out, "  %-10s %s\n", c.name.c_str(), c.summary.c_str());
}

// The options that name files this run writes; every other value that names an existing file, and the SQLite
// file of a --db URL, is an input that no output may replace (io::protectFromOutput).
const std::vector<std::string> kOutputOptions = {"out", "preview", "spool"};

void protectIfFile(const std::string& value) {
  std::error_code ec;
  if (value.rfind("sqlite:", 0) == 0) {
    const std::string path = value.substr(7);
    if (path.empty() || path == ":memory:") return;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) aramis::io::protectFromOutput(path + suffix);
  } else if (!value.empty() && std::filesystem::is_regular_file(value, ec)) {
    aramis::io::protectFromOutput(value);
  }
}

void protectInputs(const Args& args) {
  for (const auto& [name, value] : args.values())
    if (std::find(kOutputOptions.begin(), kOutputOptions.end(), name) == kOutputOptions.end()) protectIfFile(value);
  for (const std::string& p : args.positional()) protectIfFile(p);
}

int dispatch(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h" || argv[0] == "help") {
    printOverview(stdout);
    return argv.empty() ? kExitBadInput : kExitOk;
  }
  for (const Command& c : commands()) {
    if (c.name != argv[0]) continue;
    const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), c.options, c.flags);
    if (args.help()) {
      std::printf("%s", c.usage.c_str());
      return kExitOk;
    }
    protectInputs(args);
    return c.run(args);
  }
  throw UsageError("unknown command '" + argv[0] + "' (aramis-cli --help lists them)");
}

}  // namespace

}  // namespace aramis::cli

int main(int argc, char** argv) {
  using namespace aramis::cli;
  aramis::io::removeTemporariesOnSignal();
  try {
    return dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::cerr << "aramis-cli: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const aramis::model::ConfigError& e) {
    std::cerr << "aramis-cli: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const aramis::io::CsvError& e) {
    std::cerr << "aramis-cli: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const aramis::io::OutputError& e) {
    std::cerr << "aramis-cli: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const aramis::storage::StoreError& e) {
    std::cerr << "aramis-cli: " << e.what() << "\n";
    return storeExitCode(e);
  } catch (const aramis::sim::SimulatorUnavailable& e) {
    std::cerr << "aramis-cli: simulated robots: " << e.what() << "\n";
    return kExitLinkLost;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "aramis-cli: " << e.path1().string() << ": " << e.code().message() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "aramis-cli: out of memory (an input asks for more than this machine has)\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "aramis-cli: error: " << e.what() << "\n";
    return 1;
  }
}
