// aramis-cli skill (docs/cli.md "skill"): learning demonstrations into the knowledge base.
// One command, dispatched on its first positional word: learn, list, knowledge,
// import-jigsaws, apply (docs/skill.md "Instantiation", instantiation.hpp).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "aramis/control/launcher.hpp"
#include "aramis/fluid/virtual_obstacles.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/osmesa/vobs_osmesa.hpp"
#include "aramis/skill/instantiation.hpp"
#include "aramis/skill/jigsaws.hpp"
#include "aramis/skill/knowledge_base.hpp"
#include "aramis/skill/learner.hpp"
#include "aramis/skill/skill_preview.hpp"
#include "aramis/storage/store.hpp"
#include "aramis/trajectory/recorded_plan.hpp"
#include "cli.hpp"
#include "robot_execution.hpp"
#include "skill_support.hpp"

namespace aramis::cli {

namespace {

int learn(const Args& args) {
  const skill::Task task = skill::loadTaskNamed(args.require("task"));  // ConfigError: exit 2
  const std::string demo_file = args.require("demo");
  const std::string url = args.require("db");
  try {
    storage::StoreUrl::parse(url);
  } catch (const storage::StoreError& e) {
    throw UsageError(std::string("--db: ") + e.what());
  }  // a malformed URL is exit 2 even when the demonstration is rejected
  const io::Recording recording = readDemo(demo_file);
  const skill::LearnOutcome outcome = skill::learnDemonstration(task, recording);
  if (!outcome.accepted) {
    nlohmann::ordered_json out;
    out["accepted"] = false;
    out["reason"] = outcome.reason;
    printJson(out);
    return kExitRejected;
  }
  const auto store = openDb(url);
  skill::KnowledgeBase kb(*store);
  const std::string name = args.get("name").value_or(std::filesystem::path(demo_file).stem().string());
  const storage::Id id = kb.save(task, name, recording, outcome);
  nlohmann::ordered_json out;
  out["accepted"] = true;
  out["demonstration"] = id;
  out["primitives"] = skill::primitivesJson(outcome.decomposition);
  if (outcome.retry > 0) out["retry"] = outcome.retry;  // accepted with the task's retry N (docs/formats/task.md)
  printJson(out);
  return kExitOk;
}

int list(const Args& args) {
  const auto store = openDb(args.require("db"));
  skill::KnowledgeBase kb(*store);
  nlohmann::ordered_json out;
  out["demonstrations"] = kb.list();
  printJson(out);
  return kExitOk;
}

int knowledge(const Args& args) {
  const skill::Task task = skill::loadTaskNamed(args.require("task"));
  const auto store = openDb(args.require("db"));
  skill::KnowledgeBase kb(*store);
  printJson(kb.knowledge(task));
  return kExitOk;
}

int importJigsaws(const Args& args) {
  skill::JigsawsOptions o;
  o.rate_hz = args.numberIn("rate", o.rate_hz, 1.0, 10000.0);
  if (args.get("grip-closed-below")) o.grip_closed_below_rad = args.numberIn("grip-closed-below", 0.0, -3.2, 3.2);
  o.grip_close_fraction = args.numberIn("grip-close-fraction", o.grip_close_fraction, 0.0, 1.0);
  o.grip_open_fraction = args.numberIn("grip-open-fraction", o.grip_open_fraction, 0.0, 1.0);
  io::Recording rec;
  try {
    rec = skill::importJigsaws(args.require("in"), o);
  } catch (const io::CsvError& e) {
    throw UsageError(e.what());
  }
  const std::string out = args.require("out");
  io::writeTrajectoryCsv(out, rec);
  nlohmann::ordered_json summary;
  summary["rows"] = rec.rowCount();
  summary["tracks"] = rec.tracks.size();
  summary["out"] = out;
  printJson(summary);
  return kExitOk;
}

// skill apply --execute: the instantiated skill as a key-frame program through the planner's checks, then on the
// robots like keyframes --execute. Exit 4 when the checks refuse it, 5 when a robot cannot be used.
int executeSkill(const skill::SkillResult& result, const model::Scene& scene,
                 const skill::InstantiationSettings& settings, const std::string& where,
                 nlohmann::ordered_json& summary) {
  const bool simulated = simulatedExecution(where, "--execute");
  collision::CollisionRules rules;
  rules.instrument_wrist_contacts = settings.instrument_contacts;  // the contacts the instantiation allowed
  const trajectory::PlanCheck check = trajectory::checkRecording(scene.setup, result.recording, rules);
  if (!check.ok()) {
    summary["executed"] = {{"ok", false}, {"reason", check.problems().front()}};
    return kExitUnsafe;
  }
  int exit_code = kExitOk;
  try {
    summary["executed"] = executeOnRobots(scene.setup, check, simulated, exit_code, rules);
  } catch (const control::LaunchError& e) {
    std::fprintf(stderr, "aramis-cli: %s\n", e.what());
    return kExitLinkLost;
  }
  return exit_code;
}

int apply(const Args& args) {
  const skill::Task task = skill::loadTaskNamed(args.require("task"));  // ConfigError: exit 2
  if (const auto where = args.get("execute")) simulatedExecution(*where, "--execute");
  const skill::InstantiationSettings settings = skill::loadInstantiationSettings(task);
  const std::string url = args.require("db");
  const model::Scene scene = model::Scene::load(args.require("scene"));
  // Both outputs are opened (and so checked) before any work, and committed together after it: an unwritable
  // --preview costs no skill file, and nothing is written when the instantiation fails.
  io::AtomicFile out(args.require("out"));
  std::optional<io::AtomicFile> preview;
  if (const auto png = args.get("preview")) preview.emplace(*png);
  std::unique_ptr<osmesa::OsmesaVobs> gl;
  const skill::VobsBackend vobs = vobsBackend(args, gl, settings.threads);
  const auto store = openDb(url);
  const nlohmann::json knowledge = taskKnowledge(*store, task);
  const skill::SkillResult result = skill::Instantiator(task, settings, vobs).apply(knowledge, scene);
  if (!result.ok) {
    printJson(skill::resultJson(result));
    return kExitUnsafe;
  }
  if (!io::writeTrajectoryCsv(out.handle(), result.recording))
    throw io::OutputError(args.require("out") + ": write failed");
  if (preview) {
    const std::vector<std::uint8_t> png = skill::encodePng(skill::renderSkillPreview(result, scene));
    if (std::fwrite(png.data(), 1, png.size(), preview->handle()) != png.size())
      throw io::OutputError(*args.get("preview") + ": write failed");
  }
  out.commit();
  if (preview) preview->commit();
  auto summary = skill::resultJson(result);
  const int code = args.get("execute") ? executeSkill(result, scene, settings, *args.get("execute"), summary) : kExitOk;
  printJson(summary);
  return code;
}

int runSkill(const Args& args) {
  static const std::map<std::string, int (*)(const Args&)> verbs = {
      {"learn", learn}, {"list", list},        {"knowledge", knowledge},   {"import-jigsaws", importJigsaws},
      {"apply", apply}, {"place", skillPlace}, {"evaluate", skillEvaluate}};
  if (args.positional().size() != 1)
    throw UsageError(
        "skill needs one verb: learn, list, knowledge, import-jigsaws, apply, place or evaluate (aramis-cli skill "
        "--help)");
  const auto it = verbs.find(args.positional()[0]);
  if (it == verbs.end()) throw UsageError("unknown skill verb '" + args.positional()[0] + "'");
  return it->second(args);
}

}  // namespace

Command skillCommand() {
  return {
      "skill",
      "learn demonstrations against a task, list the knowledge base, import JIGSAWS",
      "usage:\n"
      "  aramis-cli skill learn --task TASK.json|knot-tying --demo DEMO.csv --db URL [--name NAME]\n"
      "  aramis-cli skill list --db URL\n"
      "  aramis-cli skill knowledge --task TASK.json|NAME --db URL\n"
      "  aramis-cli skill import-jigsaws --in KINEMATICS.csv --out DEMO.csv [--rate 30]\n"
      "                         [--grip-close-fraction 0.25] [--grip-open-fraction 0.6] [--grip-closed-below RAD]\n"
      "  aramis-cli skill apply --task TASK.json|NAME --db URL --scene SCENE.json --out SKILL.csv\n"
      "                         [--preview FILE.png] [--backend cpu|osmesa] [--execute sim|setup]\n"
      "  aramis-cli skill place --task TASK --db URL --out SCENE.json [--demo DEMO.csv] [--seed 1] [--index 0]\n"
      "                         [--tilt-deg 0] [--shift-mm 0] [--obstacles none|alternate|all]\n"
      "                         [--base auto|situs|demonstration]\n"
      "  aramis-cli skill evaluate --task TASK --db URL [--out DIR] [--demo DEMO.csv] [--setup default]\n"
      "                         [--placements 30] [--seed 1] [--tilt-deg 20] [--shift-mm 25]\n"
      "                         [--obstacles alternate|none|all] [--base auto|situs|demonstration]\n"
      "                         [--backend cpu|osmesa]\n\n"
      "learn (docs/cli.md): checks the demonstration (format 1) against the task, decomposes it into\n"
      "primitives, extracts their features and stores them in the knowledge base (URL: sqlite:PATH or\n"
      "mysql://USER[:PASSWORD]@HOST[:PORT]/DB). Exit 0 with {\"accepted\":true,\"demonstration\":ID,\n"
      "\"primitives\":[{\"track\",\"index\",\"type\",\"t0\",\"t1\"},...]} (t0/t1 in the CSV's time base); exit 3 with\n"
      "{\"accepted\":false,\"reason\":\"...\"} naming track, tasklet and what failed, nothing stored; exit 2 on\n"
      "bad arguments, a malformed task or CSV (file:line named).\n"
      "list: every stored demonstration. knowledge: the task's knowledge combined over its demonstrations\n"
      "(linear/force averaged, 2d from the best plane fit, sync fitted on all points).\n"
      "import-jigsaws: a JIGSAWS kinematics file (76 columns, no time column) into format 1: SLAVE_RIGHT ->\n"
      "track 1, SLAVE_LEFT -> track 2, m -> mm, rotation matrix -> quaternion, t = row / --rate; grip from each\n"
      "arm's gripper angle range over the trial: closed below min + close-fraction * range, open again above\n"
      "min + open-fraction * range; --grip-closed-below RAD: a fixed threshold instead (docs/skill.md).\n"
      "apply (docs/skill.md): instantiates the learned task in the scene (task frame from the scene's initial\n"
      "poses, 2d tasklets by the fluid with virtual and scene obstacles, relations with waiting times), checks\n"
      "IK, speeds and collisions, and writes every track in format 1 at the robot cycle from t=0. Exit 0 with\n"
      "{\"ok\":true,\"duration\",\"primitives\",\"timing_ms\"}; exit 4 with {\"ok\":false,\"reason\"} and no file;\n"
      "exit 2 on bad input (file and key named). --preview: a PNG of the tip paths, obstacles and ports.\n"
      "--execute sim|setup: then runs it on the robots as keyframes --execute does (the instantiated tips as a\n"
      "linear key-frame program every 20 ms, through the planner's reach, speed and collision checks, streamed\n"
      "through the ControlUnit; the summary gets \"executed\"); exit 4 when the checks refuse it, 5 when a robot\n"
      "cannot be connected, stands elsewhere than the skill's start or stops.\n"
      "place: a scene for apply, the demonstration's initial condition (--demo, else the task's first accepted\n"
      "demonstration) as it lay where it was made on this set-up, else carried into the set-up's situs\n"
      "(situs_center, situs_task_x) (--base), then placement --index\n"
      "of the seeded sequence (tilt about a random axis, shift, obstacles on a learned 2d path); the defaults give\n"
      "the situs placement itself. evaluate (thesis 6.2): apply at --placements such placements, every criterion\n"
      "of docs/skill.md checked at each, durations against the learned ones, the sync mapping's held-out errors;\n"
      "the summary on stdout, and with --out a new directory with evaluation.json, placements.csv, durations.csv,\n"
      "evaluation.svg and every placement's scene_NNN.json (docs/skill.md \"Placements and evaluation\").\n",
      {"task",
       "demo",
       "db",
       "name",
       "in",
       "out",
       "rate",
       "grip-closed-below",
       "grip-close-fraction",
       "grip-open-fraction",
       "scene",
       "preview",
       "backend",
       "setup",
       "seed",
       "index",
       "tilt-deg",
       "shift-mm",
       "obstacles",
       "max-draws",
       "placements",
       "execute"},
      {},
      runSkill};
}

}  // namespace aramis::cli
