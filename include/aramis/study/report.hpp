#pragma once
// The report of a study (`aramis-cli study report`, docs/study.md "Report"): STATS.json, a box plot per measure
// (SVG and CSV) and one self-contained HTML page bundling the design, the tables and the plots, written into a
// directory all at once.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aramis/study/measures.hpp"

namespace aramis::study {

// File-name stems for measure names, in order: every byte outside [A-Za-z0-9._-] (a UTF-8 character counting
// once) becomes '_', at most 100 bytes; a stem equal to an earlier one (ignoring case) gets "_2", "_3", ...
std::vector<std::string> reportFileStems(const std::vector<std::string>& names);

struct ReportFile {
  std::string name;  // within the report's directory
  std::string text;
};

// The subjects of the table, in order of first appearance over its measures.
std::vector<std::string> tableSubjects(const MeasureTable& table);

// The HTML page: title, conditions, subjects, per measure the Friedman row, the Wilcoxon table and the inlined
// box plot (svgs[i], linked to box_STEM.svg / .csv). Every name escaped.
std::string reportHtml(const MeasureTable& table, const nlohmann::ordered_json& stats, const std::string& title,
                       const std::vector<std::string>& stems, const std::vector<std::string>& svgs);

// stats.json (as `study stats` writes it), box_STEM.svg and box_STEM.csv per measure, report.html.
std::vector<ReportFile> studyReport(const MeasureTable& table, const std::string& title);

// Writes the files into `dir`, which must not exist or be an empty directory, through a temporary sibling
// directory renamed onto `dir` at the end: either every file is there or nothing is. io::OutputError naming
// the directory otherwise (its parent missing, `dir` not empty, a write failure).
void writeReportDirectory(const std::filesystem::path& dir, const std::vector<ReportFile>& files);

}  // namespace aramis::study
