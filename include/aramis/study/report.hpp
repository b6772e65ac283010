#pragma once
// The report of a study (`aramis-cli study report`, docs/study.md "Report"): STATS.json, a box plot per measure,
// with a study file's groups a plot of each completion time per group, with a store the force progressions per
// task, every figure as SVG, PNG and CSV, and one self-contained HTML page bundling the design, the tables and the
// plots, written into a directory all at once.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aramis/study/force_progression.hpp"
#include "aramis/study/measures.hpp"
#include "aramis/study/study_design.hpp"

namespace aramis::study {

// File-name stems for measure names, in order: every byte outside [A-Za-z0-9._-] (a UTF-8 character counting
// once) becomes '_', at most 100 bytes; a stem equal to an earlier one (ignoring case) gets "_2", "_3", ...
std::vector<std::string> reportFileStems(const std::vector<std::string>& names);

struct ReportFile {
  std::string name;  // within the report's directory
  std::string text;  // the bytes (a PNG's too)
};

// The subjects of the table, in order of first appearance over its measures.
std::vector<std::string> tableSubjects(const MeasureTable& table);

// What the report adds to the box plots by condition.
struct ReportOptions {
  std::vector<StudyGroup> groups;        // groups_NAME per completion-time measure; none when empty
  std::vector<ForceProgression> forces;  // forces_TASK per task of these; none when empty
};

// stats.json (as `study stats` writes it), box_STEM.svg/.png/.csv per measure, groups_STEM.svg/.png/.csv per
// completion-time measure (with groups), forces[_TASK].svg/.png/.csv per task (with forces), report.html. Every
// PNG is its SVG rendered (svgToPng): io::OutputError naming the PNG when that fails.
std::vector<ReportFile> studyReport(const MeasureTable& table, const std::string& title,
                                    const ReportOptions& options = {});

// Writes the files into `dir`, which must not exist or be an empty directory, through a temporary sibling
// directory renamed onto `dir` at the end: either every file is there or nothing is. io::OutputError naming
// the directory otherwise (its parent missing, `dir` not empty, a write failure).
void writeReportDirectory(const std::filesystem::path& dir, const std::vector<ReportFile>& files);

}  // namespace aramis::study
