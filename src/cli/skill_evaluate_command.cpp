// aramis-cli skill place / skill evaluate (docs/skill.md "Placements" and "Evaluation"): a learned skill placed
// in the set-up the way a researcher lays the patient, and instantiated at N such placements with every
// criterion checked.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "aramis/io/csv.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/skill/evaluation.hpp"
#include "aramis/skill/placement.hpp"
#include "aramis/study/report.hpp"
#include "aramis/study/svg_png.hpp"
#include "aramis/trajectory/planning_config.hpp"
#include "skill_support.hpp"

namespace aramis::cli {

namespace {

// --demo FILE, else the task's first accepted demonstration in the knowledge base.
io::Recording demonstrationOf(const Args& args, storage::Store& store, const skill::Task& task) {
  if (const auto file = args.get("demo")) return readDemo(*file);
  for (const storage::KnowledgeEntry& e : store.listKnowledge())
    if (e.task_name == task.name && e.accepted) return store.loadTrajectory(e.trajectory_id);
  throw UsageError("--db: the knowledge base holds no accepted demonstration of task '" + task.name + "'");
}

skill::PlacementObstacles obstaclesOf(const Args& args, const std::string& fallback) {
  const std::string v = args.get("obstacles").value_or(fallback);
  if (v == "none") return skill::PlacementObstacles::kNone;
  if (v == "alternate") return skill::PlacementObstacles::kAlternate;
  if (v == "all") return skill::PlacementObstacles::kAll;
  throw UsageError("--obstacles must be none, alternate or all, got '" + v + "'");
}

skill::PlacementBase baseOf(const Args& args) {
  const std::string v = args.get("base").value_or("auto");
  if (v == "auto") return skill::PlacementBase::kAuto;
  if (v == "situs") return skill::PlacementBase::kSitus;
  if (v == "demonstration") return skill::PlacementBase::kDemonstration;
  throw UsageError("--base must be auto, situs or demonstration, got '" + v + "'");
}

skill::PlacementOptions placementOptions(const Args& args, double tilt, double shift, const std::string& obstacles) {
  skill::PlacementOptions o;
  o.base = baseOf(args);
  o.tilt_max_deg = args.numberIn("tilt-deg", tilt, 0.0, 90.0);
  o.shift_max_mm = args.numberIn("shift-mm", shift, 0.0, 200.0);
  o.obstacles = obstaclesOf(args, obstacles);
  o.max_draws = static_cast<int>(args.integer("max-draws", o.max_draws, 1, 10000));
  return o;
}

struct Placing {
  skill::Task task;
  std::unique_ptr<storage::Store> store;
  nlohmann::json knowledge;
  model::SetUp setup;
};

Placing placing(const Args& args) {
  Placing p{skill::loadTaskNamed(args.require("task")),
            openDb(args.require("db")),
            {},
            model::SetUp::loadNamed(args.get("setup").value_or("default"))};
  p.knowledge = taskKnowledge(*p.store, p.task);
  return p;
}

skill::PlacementDrawer drawer(const Args& args, const Placing& p, const skill::PlacementOptions& o) {
  const io::Recording demo = demonstrationOf(args, *p.store, p.task);
  try {
    return {p.knowledge, skill::taskStartOf(p.task, demo, p.knowledge, p.setup), p.setup, o,
            static_cast<std::uint64_t>(args.integer("seed", 1, 0, 1LL << 62))};
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string(args.get("demo") ? "--demo" : "--db") + ": " + e.what());
  }
}

skill::Placement drawn(skill::PlacementDrawer& d, int index) {
  for (int i = 0;; ++i) {
    try {
      skill::Placement p = d.next();
      if (i == index) return p;
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }
}

skill::CriteriaLimits limitsOf(const skill::Instantiator& inst, const model::SetUp& setup) {
  skill::CriteriaLimits l;
  l.tip_speed_max_mm_s = trajectory::PlanningConfig::loadNamed(inst.settings().planning).tip_speed_max_mm_s;
  l.max_gap_s = skill::sampleCycle(inst.settings(), setup, inst.task());
  return l;
}

std::string csvField(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string placementsCsv(const skill::Evaluation& e) {
  std::string out = "placement,tilt_deg,shift_mm,obstacles,instantiated,success,duration_s,apply_ms";
  if (!e.outcomes.empty())
    for (const skill::CriterionResult& c : e.outcomes.front().criteria) out.append(",").append(c.name);
  out += ",reason\n";
  for (const skill::PlacementOutcome& o : e.outcomes) {
    char row[256];
    std::snprintf(row, sizeof row, "%d,%.3f,%.3f,%zu,%d,%d,%.4f,%.2f", o.placement.index, o.placement.tilt_deg,
                  o.placement.shift_mm.norm(), o.placement.scene.obstacles.size(), o.instantiated ? 1 : 0,
                  o.success ? 1 : 0, o.duration_s, o.apply_ms);
    out += row;
    for (const skill::CriterionResult& c : o.criteria) out.append(!c.applies ? ",na" : c.passed ? ",pass" : ",fail");
    if (o.criteria.empty() && !e.outcomes.front().criteria.empty())
      for (std::size_t i = 0; i < e.outcomes.front().criteria.size(); ++i) out.append(",");
    out.append(",").append(csvField(o.reason)).append("\n");
  }
  return out;
}

std::string durationsCsv(const skill::Evaluation& e) {
  std::string out = "placement,tasklet,learned_s,instantiated_s\n";
  for (const skill::PlacementOutcome& o : e.outcomes)
    for (const skill::TaskletDuration& d : o.tasklets) {
      char learned[32] = "", row[160];
      if (!std::isnan(d.learned_s)) std::snprintf(learned, sizeof learned, "%.4f", d.learned_s);
      std::snprintf(row, sizeof row, "%d,%s,%s,%.4f\n", o.placement.index, d.id.c_str(), learned, d.instantiated_s);
      out += row;
    }
  return out;
}

std::vector<study::ReportFile> evaluationFiles(const skill::Evaluation& e, const std::string& dir) {
  const std::string svg = skill::evaluationSvg(e);
  std::vector<study::ReportFile> files{{"evaluation.json", skill::evaluationJson(e).dump(2) + "\n"},
                                       {"placements.csv", placementsCsv(e)},
                                       {"durations.csv", durationsCsv(e)},
                                       {"evaluation.svg", svg},
                                       {"evaluation.png", study::svgToPng(svg, dir + "/evaluation.png")}};
  for (const skill::PlacementOutcome& o : e.outcomes) {
    char name[48];
    std::snprintf(name, sizeof name, "scene_%03d.json", o.placement.index);
    files.push_back({name, skill::sceneJson(o.placement.scene).dump(2) + "\n"});
  }
  return files;
}

}  // namespace

int skillPlace(const Args& args) {
  const Placing p = placing(args);
  io::AtomicFile out(args.require("out"));
  skill::PlacementDrawer d = drawer(args, p, placementOptions(args, 0.0, 0.0, "none"));
  const skill::Placement placement = drawn(d, static_cast<int>(args.integer("index", 0, 0, 100000)));
  const std::string text = skill::sceneJson(placement.scene).dump(2) + "\n";
  if (std::fwrite(text.data(), 1, text.size(), out.handle()) != text.size())
    throw io::OutputError(args.require("out") + ": write failed");
  out.commit();
  nlohmann::ordered_json summary;
  summary["placement"] = placement.index;
  summary["tilt_deg"] = placement.tilt_deg;
  summary["shift_mm"] = placement.shift_mm.norm();
  summary["obstacles"] = placement.scene.obstacles.size();
  summary["base"] = placement.from_demonstration ? "demonstration" : "situs";
  summary["out"] = args.require("out");
  printJson(summary);
  return kExitOk;
}

int skillEvaluate(const Args& args) {
  const Placing p = placing(args);
  const skill::InstantiationSettings settings = skill::loadInstantiationSettings(p.task);
  std::unique_ptr<osmesa::OsmesaVobs> gl;
  const skill::Instantiator inst(p.task, settings, vobsBackend(args, gl, settings.threads));
  skill::PlacementDrawer d = drawer(args, p, placementOptions(args, 20.0, 25.0, "alternate"));
  const int count = static_cast<int>(args.integer("placements", 30, 1, 10000));
  skill::Evaluation e;
  try {
    e = skill::evaluateSkill(inst, p.knowledge, d, count, limitsOf(inst, p.setup));
  } catch (const std::runtime_error& err) {
    throw UsageError(err.what());
  }
  if (const auto dir = args.get("out")) study::writeReportDirectory(*dir, evaluationFiles(e, *dir));
  nlohmann::ordered_json summary = skill::evaluationJson(e);
  summary.erase("outcomes");
  printJson(summary);
  return kExitOk;
}

}  // namespace aramis::cli
