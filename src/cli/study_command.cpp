// aramis-cli study (docs/study.md): the statistics of a repeated-measures study.
//   study stats --in MEASURES.csv --out STATS.json
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "aramis/io/csv.hpp"
#include "aramis/study/measures.hpp"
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

int runStudy(const Args& args) {
  static const std::map<std::string, int (*)(const Args&)> verbs = {{"stats", stats}};
  if (args.positional().size() != 1) throw UsageError("study needs one verb: stats (aramis-cli study --help)");
  const auto it = verbs.find(args.positional()[0]);
  if (it == verbs.end()) throw UsageError("unknown study verb '" + args.positional()[0] + "' (known: stats)");
  return it->second(args);
}

}  // namespace

Command studyCommand() {
  return {
      "study",
      "statistics of a study: Friedman over the conditions, pairwise Wilcoxon with Holm",
      "usage:\n"
      "  aramis-cli study stats --in MEASURES.csv --out STATS.json\n\n"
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
      "block (a subject missing a condition); nothing is written then.\n",
      {"in", "out"},
      {},
      runStudy,
  };
}

}  // namespace aramis::cli
