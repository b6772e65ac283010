// aramis-cli study (docs/study.md): the task measures of recorded runs and the statistics of a
// repeated-measures study over them.
//   study stats --in MEASURES.csv --out STATS.json
//   study report --in MEASURES.csv --out DIR [--title TEXT] [--study STUDY.json] [--db URL]
//   study measures --db URL --session ID --subject S --condition C --out MEASURES.csv [--append]
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "aramis/io/csv.hpp"
#include "aramis/io/utf8.hpp"
#include "aramis/storage/store.hpp"
#include "aramis/study/force_progression.hpp"
#include "aramis/study/group_plot.hpp"
#include "aramis/study/measures.hpp"
#include "aramis/study/report.hpp"
#include "aramis/study/run_measures.hpp"
#include "aramis/study/study_design.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

int stats(const Args& args) {
  const study::MeasureTable table = study::readMeasuresCsv(args.require("in"));
  const std::string out = args.require("out");
  io::AtomicFile file(out);
  const std::string text = study::studyStats(table).dump(2) + "\n";
  if (std::fwrite(text.data(), 1, text.size(), file.handle()) != text.size())
    throw io::OutputError(out + ": write failed");
  file.commit();
  nlohmann::ordered_json summary;
  summary["ok"] = true;
  summary["measures"] = table.measures.size();
  summary["conditions"] = table.conditions;
  summary["out"] = out;
  std::printf("%s\n", summary.dump().c_str());
  return kExitOk;
}

// --study: the study file's groups (its subjects and conditions must include the table's); --db: the force
// progressions of the stored runs of the measures.
study::ReportOptions reportOptions(const Args& args, const study::MeasureTable& table, const std::string& in) {
  study::ReportOptions options;
  if (const auto file = args.get("study")) {
    const study::StudyDesign design = study::loadStudy(*file);
    study::checkTableOfStudy(table, design, in, *file);
    options.groups = design.groups;
  }
  if (const auto url = args.get("db")) {
    auto store = storage::openStore(*url);
    options.forces = study::forceProgressions(*store, table);
    if (options.forces.empty())
      throw UsageError("--db " + store->url() +
                       ": no stored session with forces is a run of the measures (tags subject, condition and task "
                       "as in " +
                       in + ", samples with a non-zero force)");
  }
  return options;
}

// study report: stats.json, a box plot per measure (SVG, PNG, CSV), per group (--study) and the force progressions
// (--db), and report.html in DIR, all or nothing.
int report(const Args& args) {
  const std::string in = args.require("in"), out = args.require("out");
  const study::MeasureTable table = study::readMeasuresCsv(in);
  const std::string title =
      args.get("title").value_or("Study report: " + std::filesystem::path(in).filename().string());
  if (!io::validUtf8(title)) throw UsageError("--title: not UTF-8");
  const study::ReportOptions options = reportOptions(args, table, in);
  const std::vector<study::ReportFile> files = study::studyReport(table, title, options);
  study::writeReportDirectory(out, files);
  nlohmann::ordered_json summary;
  summary["ok"] = true;
  summary["measures"] = table.measures.size();
  summary["conditions"] = table.conditions;
  summary["subjects"] = study::tableSubjects(table).size();
  summary["groups"] = options.groups.size();
  summary["force_progressions"] = options.forces.size();
  summary["files"] = files.size();
  summary["out"] = out;
  std::printf("%s\n", summary.dump().c_str());
  return kExitOk;
}

// A subject or condition name as MEASURES.csv can hold it: non-empty UTF-8 without a comma, a line break or a
// leading '#'. From the option, else from the session's tag of that name (a run of a study).
std::string measureName(const Args& args, const std::string& option, const nlohmann::json& tags) {
  std::string v;
  if (args.get(option))
    v = *args.get(option);
  else if (tags.contains(option) && tags.at(option).is_string())
    v = tags.at(option).get<std::string>();
  else
    throw UsageError("--" + option + " is needed: the session has no '" + option + "' tag (not a run of a study)");
  if (!study::csvSafeName(v))
    throw UsageError("--" + option + " '" + v + "': a name in MEASURES.csv is " + study::kCsvNameRule);
  return v;
}

// study measures: the task measures of one recorded session as rows of MEASURES.csv, appended to what the file
// holds (a study collects run after run); a row that is there already is refused.
int measures(const Args& args) {
  const long long id = args.integer("session", 0, 1, std::numeric_limits<storage::Id>::max());
  study::MeasureOptions options;
  options.force_threshold_n = args.numberIn("force-threshold", options.force_threshold_n, 0.0, 1000.0);
  const std::string out = args.require("out");
  std::vector<study::MeasureRow> rows;
  if (args.flag("append") && std::filesystem::exists(out)) rows = study::readMeasureRows(out);
  auto store = storage::openStore(args.require("db"));
  const std::vector<storage::SessionInfo> sessions = store->listSessions();
  const auto session = std::find_if(sessions.begin(), sessions.end(), [&](const auto& s) { return s.id == id; });
  if (session == sessions.end()) throw UsageError("--session " + std::to_string(id) + ": no such session in the store");
  const nlohmann::json tags = nlohmann::json::parse(session->tags_json);
  const std::string subject = measureName(args, "subject", tags), condition = measureName(args, "condition", tags);
  // A run of a study with several tasks: its measures are named per task ("knot.completion_time_s").
  const std::string prefix =
      tags.contains("task") && tags.at("task").is_string() ? measureName(args, "task", tags) + "." : "";
  const auto samples = study::loadSessionSamples(*store, id);
  if (samples.empty()) throw UsageError("--session " + std::to_string(id) + ": the session has no samples");
  auto values = study::runMeasures(samples, options);
  if (tags.contains("entries") && tags.at("entries").is_object())
    for (const auto& [name, value] : tags.at("entries").items())
      if (value.is_number()) values.emplace_back("entry_" + name, value.get<double>());
  for (auto& v : values) v.first = prefix + v.first;
  const auto there = std::find_if(rows.begin(), rows.end(), [&](const study::MeasureRow& r) {
    return r.subject == subject && r.condition == condition &&
           std::any_of(values.begin(), values.end(), [&](const auto& v) { return v.first == r.measure; });
  });
  if (there != rows.end())
    throw UsageError(out + ":" + std::to_string(there->line) + ": subject '" + subject + "', condition '" + condition +
                     "', measure '" + there->measure + "' is there already (nothing written)");
  for (const auto& [name, value] : values) rows.push_back({subject, condition, name, value, 0});
  io::AtomicFile file(out);
  if (!study::writeMeasureRows(file.handle(), rows)) throw io::OutputError(out + ": write failed");
  file.commit();
  nlohmann::ordered_json summary;
  summary["ok"] = true;
  summary["session"] = id;
  summary["measures"] = values.size();
  summary["rows"] = rows.size();
  summary["out"] = out;
  std::printf("%s\n", summary.dump().c_str());
  return kExitOk;
}

// study enter: what the operator enters after a run (knot quality, breaking force, detection errors, CFF before
// and after, ...), numbers by name, stored with the session (its tags' "entries"); study measures reports them.
int enter(const Args& args) {
  const long long id = args.integer("session", 0, 1, std::numeric_limits<storage::Id>::max());
  const model::JsonReader entries = model::JsonReader::fromText(args.require("entries"), "--entries");
  if (!entries.isObject() || entries.raw().empty())
    entries.fail("expected an object of numbers by name, e.g. {\"knot_quality\": 4, \"breaking_force_n\": 12.5}");
  auto store = storage::openStore(args.require("db"));
  const std::vector<storage::SessionInfo> sessions = store->listSessions();
  const auto session = std::find_if(sessions.begin(), sessions.end(), [&](const auto& s) { return s.id == id; });
  if (session == sessions.end()) throw UsageError("--session " + std::to_string(id) + ": no such session in the store");
  nlohmann::json tags = nlohmann::json::parse(session->tags_json);
  for (const auto& [name, value] : entries.raw().items()) {
    if (name.empty() || name.find_first_of(",\r\n ") != std::string::npos || !io::validUtf8(name))
      entries.fail("'" + name + "': an entry's name is non-empty UTF-8 without commas, spaces or line breaks");
    tags["entries"][name] = entries.numberIn(name, -1e12, 1e12);
  }
  store->setSessionTags(id, tags.dump());
  nlohmann::ordered_json summary;
  summary["ok"] = true;
  summary["session"] = id;
  summary["entries"] = tags["entries"];
  std::printf("%s\n", summary.dump().c_str());
  return kExitOk;
}

// study schedule: the seeded, counter-balanced order of a study's runs (docs/study.md "Study files").
int scheduleRuns(const Args& args) {
  const study::StudyDesign design = study::loadStudy(args.require("study"));
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, std::numeric_limits<long long>::max()));
  const std::vector<study::ScheduledRun> runs = study::schedule(design, seed);
  const std::string out = args.require("out");
  std::string text = "# aramis study '" + design.name + "' schedule, seed " + std::to_string(seed) + "\n" +
                     "run,subject,task,condition,repetition\n";
  for (const study::ScheduledRun& r : runs)
    text += std::to_string(r.run) + "," + r.subject + "," + r.task + "," + r.condition + "," +
            std::to_string(r.repetition) + "\n";
  io::AtomicFile file(out);
  if (std::fwrite(text.data(), 1, text.size(), file.handle()) != text.size())
    throw io::OutputError(out + ": write failed");
  file.commit();
  nlohmann::ordered_json summary;
  summary["ok"] = true;
  summary["study"] = design.name;
  summary["seed"] = seed;
  summary["runs"] = runs.size();
  summary["out"] = out;
  std::printf("%s\n", summary.dump().c_str());
  return kExitOk;
}

int runStudy(const Args& args) {
  static const std::map<std::string, int (*)(const Args&)> verbs = {
      {"stats", stats}, {"report", report}, {"measures", measures}, {"schedule", scheduleRuns}, {"enter", enter}};
  if (args.positional().size() != 1)
    throw UsageError("study needs one verb: schedule, enter, measures, stats or report (aramis-cli study --help)");
  const auto it = verbs.find(args.positional()[0]);
  if (it == verbs.end())
    throw UsageError("unknown study verb '" + args.positional()[0] +
                     "' (known: schedule, enter, measures, stats, report)");
  return it->second(args);
}

}  // namespace

Command studyCommand() {
  return {
      "study",
      "statistics of a study: Friedman over the conditions, pairwise Wilcoxon with Holm",
      "usage:\n"
      "  aramis-cli study schedule --study STUDY.json --seed N --out SCHEDULE.csv\n"
      "  aramis-cli study enter --db URL --session ID --entries '{\"knot_quality\": 4, ...}'\n"
      "  aramis-cli study stats --in MEASURES.csv --out STATS.json\n"
      "  aramis-cli study report --in MEASURES.csv --out DIR [--title TEXT] [--study STUDY.json] [--db URL]\n"
      "  aramis-cli study measures --db URL --session ID [--subject S --condition C] --out MEASURES.csv [--append]\n"
      "                            [--force-threshold N]\n\n"
      "schedule (docs/study.md \"Study files\"): the runs of the study in order, one row run,subject,task,\n"
      "condition,repetition each: condition orders from a Williams design, subjects assigned to its rows by a\n"
      "shuffle seeded by N (the same N gives the same schedule), task orders rotated across subjects.\n"
      "stats (docs/study.md): MEASURES.csv has the header subject,condition,measure,value and one row per\n"
      "subject, condition and measure. Per measure: the Friedman test over the conditions (in order of first\n"
      "appearance) and the Wilcoxon signed-rank test of every pair of conditions, its p-values adjusted by\n"
      "Holm's method, with the matched-pairs rank-biserial correlation as effect size; exact p-values up to 50\n"
      "pairs without zero or tied differences, the normal approximation otherwise. STATS.json:\n"
      "{\"MEASURE\": {\"friedman\": {\"statistic\",\"p\",\"n\",\"k\"}, \"wilcoxon\": "
      "[{\"a\",\"b\",\"statistic\",\"p\",\n"
      "\"p_holm\",\"effect_size\",\"n\",\"method\"},...]},...}. stdout: "
      "{\"ok\":true,\"measures\",\"conditions\",\"out\"}.\n"
      "Exit 2 naming the file and line (or the subject) on a malformed file, a repeated row or an incomplete\n"
      "block (a subject missing a condition); nothing is written then.\n"
      "report (docs/study.md \"Report\"): DIR (new, or an empty directory; anything else is exit 2) gets\n"
      "stats.json (what stats writes), per measure box_NAME.svg, .png and .csv (the box by condition: n, min,\n"
      "q1, median, q3, max, whiskers within 1.5 IQR, outliers; quartiles by linear interpolation) and report.html\n"
      "(the design, the Friedman and Wilcoxon tables, the plots). With --study (its groups): per completion-time\n"
      "measure groups_NAME.svg/.png/.csv, a box per group and condition, and a table of n, median, mean; every\n"
      "subject and condition of MEASURES.csv must be the study's. With --db: per task forces[_TASK].svg/.png/.csv,\n"
      "per condition and track the mean |f| of its stored runs over normalised time (0 .. 1, 200 points) with a\n"
      "min .. max band. NAME: the measure's name, anything outside [A-Za-z0-9._-] as '_'. Written into a\n"
      "temporary sibling renamed at the end: all or nothing. stdout: {\"ok\":true,\"measures\",\"conditions\",\n"
      "\"subjects\",\"groups\",\"force_progressions\",\"files\",\"out\"}. Exit 2 as stats, on a bad study file, a\n"
      "subject or condition not in it, and a store without runs of the measures.\n"
      "measures (docs/study.md \"Task measures\"): the task measures of one recorded session (completion time,\n"
      "per track path length, peak and mean force, time above --force-threshold (2 N), per activity code how\n"
      "often and how long) as MEASURES.csv rows of subject S under condition C (default: the session's tags, a\n"
      "run of a study recorded by teleop --study; its task tag prefixes the measure names, \"knot.\"); --append\n"
      "keeps the rows the file has (a row there already is refused); the operator's entries (study enter) come as\n"
      "entry_NAME rows.\n"
      "enter: numbers the operator gives after a run, stored with the session (tags \"entries\"), merged by name.\n"
      "stdout: {\"ok\":true,\"session\",\"measures\",\"rows\",\"out\"}.\n",
      {"in", "out", "db", "session", "subject", "condition", "task", "force-threshold", "study", "seed", "entries",
       "title"},
      {"append"},
      runStudy,
  };
}

}  // namespace aramis::cli
