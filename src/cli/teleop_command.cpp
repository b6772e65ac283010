// aramis-cli teleop (formats.md 4): plays a master-console script through the
// same TeleopSession the GUI runs, against the set-up's robots, and writes what
// the instruments did in format 1.
#include <algorithm>
#include <cstdio>

#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/teleop/script_player.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

teleop::ConsoleScript loadScript(const std::string& file) {
  try {
    return teleop::readConsoleScript(file);
  } catch (const io::CsvError& e) {
    throw UsageError(e.what());
  }
}

void printSummary(const teleop::PlayReport& r, const std::string& program) {
  const std::size_t rows = r.run.rowCount();
  std::printf(
      "{\"ok\":true,\"program\":\"%s\",\"rows\":%zu,\"cycles\":%zu,\"auto_connected\":%s,\"final_phase\":\"%s\","
      "\"collision_blocked_cycles\":%zu,\"unreachable_cycles\":%zu,\"estop_at\":",
      program.c_str(), rows, r.cycles, r.auto_connected ? "true" : "false", teleop::toString(r.final_phase),
      r.collision_blocked_cycles, r.unreachable_cycles);
  if (r.estop_at_s >= 0.0) {
    std::printf("%.6f", r.estop_at_s);
  } else {
    std::printf("null");
  }
  std::printf(",\"step_us\":{\"p50\":%.2f,\"p99\":%.2f}}\n", percentile(r.step_us, 0.5), percentile(r.step_us, 0.99));
}

int runTeleop(const Args& args) {
  const teleop::ConsoleScript script = loadScript(args.require("script"));
  const SetUp setup = SetUp::loadNamed(args.get("setup").value_or("default"));
  const teleop::Program program = teleop::Program::loadNamed(args.get("program").value_or("two-arms-manual"));
  teleop::PlayOptions options;
  options.output_rate_hz = args.number("rate", options.output_rate_hz);
  if (!(options.output_rate_hz > 0.0 && options.output_rate_hz <= options.session_rate_hz))
    throw UsageError("--rate must lie in (0, 1000] Hz");
  teleop::PlayReport report;
  try {
    teleop::TeleopSession session(setup, program, options.session_rate_hz);
    report = teleop::playScript(session, script, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  io::writeTrajectoryCsv(args.require("out"), report.run);
  printSummary(report, program.name);
  return kExitOk;
}

}  // namespace

Command teleopCommand() {
  return {"teleop",
          "play a master-console script against the set-up's robots (formats.md 4)",
          "usage: aramis-cli teleop --script SCRIPT.csv --setup SETUP --out RUN.csv [--program NAME|FILE]\n"
          "                         [--rate HZ] [--db URL]\n\n"
          "SCRIPT.csv: t,device,x,y,z,qw,qx,qy,qz,button with device phantom-left, phantom-right or\n"
          "pedal-NAME; stylus poses in the PHANToM frame P (mm). The instruments move into the situs before\n"
          "the script's first row; the masters connect on the startstop pedal (at the first row when the\n"
          "script never presses it). The stylus button closes the driven instrument's gripper. Default\n"
          "program: two-arms-manual (phantom-right -> track 1, phantom-left -> track 2).\n"
          "RUN.csv: format 1, every track of the set-up, at --rate (1000) Hz in the script's time base.\n"
          "stdout: {\"ok\":true,\"rows\":N,\"cycles\":C,...,\"step_us\":{\"p50\":..,\"p99\":..}}.\n",
          {"script", "setup", "out", "program", "rate", "db"},
          {},
          runTeleop};
}

}  // namespace aramis::cli
