// aramis-cli console (docs/cli.md, docs/teleop.md "The live console"): the live master console without the GUI.
// The set-up's devices through the Launcher -- robots (simulated or real), the PHANToMs of links.phantoms and the
// pedal device of links.pedals -- and a control::LiveConsole on them for --seconds of operation or until the
// session ends (the startstop pedal retracts, the estop pedal stops). Prints the console loop's latency and
// period, writes the operating run (format 1, 100 Hz) to --out.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include "aramis/control/launcher.hpp"
#include "aramis/control/live_console.hpp"
#include "aramis/hal/simulated_pedals.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "cli.hpp"
#include "skill_support.hpp"

namespace aramis::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void onSignal(int) { g_interrupted = 1; }

void printPeriod(const char* key, const control::PeriodSummary& s) {
  std::printf(",\"%s\":{\"p50\":%.4f,\"p99\":%.4f,\"max\":%.4f,\"count\":%llu}", key, s.p50_ms, s.p99_ms, s.max_ms,
              static_cast<unsigned long long>(s.count));
}

// --connect: press the startstop pedal once the instruments are in (for a console without a pedal).
void pressWhenReady(control::LiveConsole& live, hal::MemoryFootPedals& pedals, bool& pressed) {
  const teleop::SessionPhase phase = live.loop().snapshot().out.phase;
  if (!pressed && phase == teleop::SessionPhase::Ready) {
    pedals.set(hal::kPedalStartStop, true);
    pressed = true;
  } else if (pressed && phase == teleop::SessionPhase::Operating) {
    pedals.set(hal::kPedalStartStop, false);
  }
}

// --db: the program's skill on the skill pedal, with the store's knowledge of its task (docs/teleop.md "The knot on
// a foot switch"); its status lines go to stderr.
std::optional<control::SkillBinding> skillBinding(const Args& args, const teleop::Program& program,
                                                  const model::SetUp& setup) {
  const std::optional<std::string> url = args.get("db");
  if (!url) return std::nullopt;
  if (program.skill.task.empty()) throw UsageError("--db: program '" + program.name + "' names no skill");
  control::SkillBinding b;
  b.task = skill::loadTaskNamed(program.skill.task);  // ConfigError: exit 2
  b.knowledge = taskKnowledge(*openDb(*url), b.task);
  b.settings = skill::loadInstantiationSettings(b.task);
  b.setup = setup;
  return b;
}

int runConsole(const Args& args) {
  const double seconds = args.number("seconds", -1);
  if (!(seconds > 0 && seconds <= 86400)) throw UsageError("--seconds must be in (0, 86400]");
  const model::SetUp setup = model::SetUp::loadNamed(args.get("setup").value_or("default"));
  const teleop::Program program = teleop::Program::loadNamed(args.get("program").value_or("two-arms-manual"));
  const std::string robots = args.get("robots").value_or("setup");
  if (robots != "setup" && robots != "sim") throw UsageError("--robots must be setup or sim");
  const std::optional<std::string> out = args.get("out");
  std::optional<control::SkillBinding> skill = skillBinding(args, program, setup);
  control::TeleopLinkOptions lo;
  lo.initial = teleop::TeleopSession(setup, program, 1000.0).startPostures();
  lo.simulated = robots == "sim";
  lo.masters = lo.pedals = true;
  lo.forces = program.options.measure_forces;
  hal::MemoryFootPedals own(hal::consolePedals());
  std::unique_ptr<control::TeleopLink> link;
  std::unique_ptr<control::LiveConsole> live;
  try {
    link = std::make_unique<control::TeleopLink>(setup, std::move(lo));
    control::LiveConsoleOptions co;
    co.pedals = {&own};
    if (link->launcher()->pedals()) co.pedals.push_back(link->launcher()->pedals());
    co.loop.record_every_s = 0.01;
    co.skill = std::move(skill);
    co.skill_log = [](const std::string& line) { std::fprintf(stderr, "aramis-cli: %s\n", line.c_str()); };
    live = std::make_unique<control::LiveConsole>(setup, program, link->unit(), std::move(co));
  } catch (const control::LaunchError& e) {
    std::fprintf(stderr, "aramis-cli: %s\n", e.what());
    return kExitLinkLost;
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // SIGINT / SIGTERM end the session as the time does: the loop stops, the devices go to their safe state.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  live->start();
  const bool connect = args.flag("connect");
  bool pressed = false;
  std::optional<std::chrono::steady_clock::time_point> operating;  // the clock runs from the connection
  while (!live->loop().ended() && !link->unit().emergencyStopped() && !g_interrupted) {
    if (connect) pressWhenReady(*live, own, pressed);
    const auto now = std::chrono::steady_clock::now();
    if (!operating && live->loop().snapshot().out.phase == teleop::SessionPhase::Operating) operating = now;
    if (operating && std::chrono::duration<double>(now - *operating).count() >= seconds) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  live->finish();
  const control::ConsoleSnapshot last = live->loop().snapshot();
  const bool stopped = link->linkLost();
  const std::string reason = link->stopReason();
  link->stop();
  if (out) io::writeTrajectoryCsv(*out, live->loop().run());
  std::printf("{\"ok\":%s,\"program\":\"%s\",\"final_phase\":\"%s\",\"cycles\":%llu", stopped ? "false" : "true",
              program.name.c_str(), teleop::toString(last.out.phase),
              static_cast<unsigned long long>(live->loop().cycles()));
  printPeriod("latency_ms", live->loop().latency());
  printPeriod("period_ms", live->loop().periods());
  if (const control::SkillTrigger* trigger = live->skill())
    std::printf(",\"skill\":%s", nlohmann::json{{"task", program.skill.task},
                                                {"instantiations", trigger->instantiations()},
                                                {"last_end", teleop::toString(last.out.skill.last_end)},
                                                {"status", trigger->status()}}
                                     .dump()
                                     .c_str());
  std::printf("}\n");
  if (stopped) {
    std::fprintf(stderr, "aramis-cli: robots stopped: %s\n", reason.c_str());
    return kExitLinkLost;
  }
  return kExitOk;
}

}  // namespace

Command consoleCommand() {
  return {"console",
          "the live master console on the set-up's devices, without the GUI (docs/teleop.md)",
          "usage: aramis-cli console --seconds S [--setup SETUP] [--program NAME|FILE] [--robots setup|sim]\n"
          "                          [--out RUN.csv] [--connect] [--db URL]\n\n"
          "Connects the devices the set-up file's links name (robots, the PHANToMs of links.phantoms, the pedal\n"
          "device of links.pedals; --robots sim: every robot simulated) and runs the program's session in the\n"
          "console loop (1 kHz): the instruments move in, the masters connect on the startstop pedal (--connect:\n"
          "at once when the instruments are in), the session runs S seconds from the connection (or until the\n"
          "startstop pedal retracted, the estop pedal stopped it, or SIGINT/SIGTERM). stdout: "
          "{\"ok\":..,\"final_phase\":..,\"cycles\":..,\n"
          "\"latency_ms\":{\"p50\":..,\"p99\":..,\"max\":..,\"count\":..},\"period_ms\":{..}}: latency from a stylus\n"
          "sample to the joint command, over the cycles a master drives. --out: the operating run (format 1).\n"
          "--db URL: the program's skill on the skill pedal with the store's knowledge (its lines on stderr; stdout\n"
          "gains \"skill\":{\"task\",\"instantiations\",\"last_end\",\"status\"}).\n"
          "Exit 5 when a device cannot be connected (the message names it and its set-up key) or a robot stops.\n",
          {"seconds", "setup", "program", "robots", "out", "db"},
          {"connect"},
          runConsole};
}

}  // namespace aramis::cli
