#pragma once
// Task measures of a study as `aramis-cli study stats` reads them (docs/study.md): a CSV with the header
// `subject,condition,measure,value`, one row per subject, condition and measure, and the statistics over them
// (Friedman over the conditions, pairwise Wilcoxon with Holm) as the STATS.json of docs/study.md.
#include <cstdio>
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

// One row of MEASURES.csv.
struct MeasureRow {
  std::string subject, condition, measure;
  double value = 0.0;
  int line = 0;  // in the file it was read from (0: not read)
};

// The rows of MEASURES.csv, each checked (header, cells, names, value, no row given twice), in file order; blocks
// need not be complete (a file that collects run after run). io::CsvError naming the file and the line.
std::vector<MeasureRow> readMeasureRows(const std::filesystem::path& file);
// Writes MEASURES.csv (header, then the rows; shortest round-trip numbers). False on a write error.
bool writeMeasureRows(std::FILE* out, const std::vector<MeasureRow>& rows);

// Whether a subject, condition, task or measure name can stand in MEASURES.csv (and a schedule) as it is:
// non-empty UTF-8 without commas, line breaks, a leading '#' or surrounding spaces.
bool csvSafeName(const std::string& name);
inline constexpr const char* kCsvNameRule =
    "non-empty UTF-8 without commas, line breaks, a leading '#' or surrounding spaces";

// Reads MEASURES.csv. io::CsvError naming the file and the line (bad header or row, a value that is not a
// finite number, a name that is empty or not UTF-8, a row given twice) or the subject and measure whose block
// lacks a condition.
MeasureTable readMeasuresCsv(const std::filesystem::path& file);

// {"MEASURE": {"friedman": {"statistic", "p", "n", "k"}, "wilcoxon": [{"a", "b", "statistic", "p", "p_holm",
// "effect_size", "n", "method"}, ...]}, ...}: measures in table order, pairs (a, b) with a before b.
nlohmann::ordered_json studyStats(const MeasureTable& table);

}  // namespace aramis::study
