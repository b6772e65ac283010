// aramis-cli: the headless command line of ARAMIS (formats.md 3).
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "aramis/model/config_error.hpp"
#include "cli.hpp"

namespace aramis::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {ikCommand(), obbCommand(), reachCommand(), keyframesCommand()};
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
    return c.run(args);
  }
  throw UsageError("unknown command '" + argv[0] + "' (aramis-cli --help lists them)");
}

}  // namespace

}  // namespace aramis::cli

int main(int argc, char** argv) {
  using namespace aramis::cli;
  try {
    return dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::cerr << "aramis-cli: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const aramis::ConfigError& e) {
    std::cerr << "aramis-cli: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "aramis-cli: error: " << e.what() << "\n";
    return 1;
  }
}
