#pragma once
// Task measures of a study as `aramis-cli study stats` reads them (docs/study.md): a CSV with the header
// `subject,condition,measure,value`, one row per subject, condition and measure, and the statistics over them
// (Friedman over the conditions, pairwise Wilcoxon with Holm) as the STATS.json of docs/study.md.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aramis::study {

struct Measure {
  std::string name;
  std::vector<std::string> subjects;        // order of first appearance
  std::vector<std::vector<double>> values;  // values[subject][condition], every block complete
};

struct MeasureTable {
  std::vector<std::string> conditions;  // order of first appearance in the file
  std::vector<Measure> measures;        // order of first appearance
};

// Reads MEASURES.csv. io::CsvError naming the file and the line (bad header or row, a value that is not a
// finite number, a name that is empty or not UTF-8, a row given twice) or the subject and measure whose block
// lacks a condition.
MeasureTable readMeasuresCsv(const std::filesystem::path& file);

// {"MEASURE": {"friedman": {"statistic", "p", "n", "k"}, "wilcoxon": [{"a", "b", "statistic", "p", "p_holm",
// "effect_size", "n", "method"}, ...]}, ...}: measures in table order, pairs (a, b) with a before b.
nlohmann::ordered_json studyStats(const MeasureTable& table);

}  // namespace aramis::study
