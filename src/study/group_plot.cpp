// Boxes per group and condition (include/aramis/study/group_plot.hpp), drawn with svg_plot's pieces.
#include "aramis/study/group_plot.hpp"

#include <algorithm>
#include <numeric>
#include <set>

#include "aramis/io/csv.hpp"
#include "aramis/study/box_plot.hpp"
#include "aramis/study/report.hpp"
#include "svg_plot.hpp"

namespace aramis::study {

bool isCompletionTime(const std::string& measure) {
  static const std::string kName = "completion_time_s";
  if (measure == kName) return true;
  return measure.size() > kName.size() + 1 &&
         measure.compare(measure.size() - kName.size(), kName.size(), kName) == 0 &&
         measure[measure.size() - kName.size() - 1] == '.';
}

namespace {

// "MEASURES.csv: subject 's7' is not a subject of the study STUDY.json"
io::CsvError notInStudy(const std::string& measures_file, const char* what, const std::string& name,
                        const std::string& study_file) {
  std::string message = measures_file;
  message.append(": ").append(what).append(" '").append(name).append("' is not a ").append(what);
  return io::CsvError(message.append(" of the study ").append(study_file));
}

}  // namespace

void checkTableOfStudy(const MeasureTable& table, const StudyDesign& design, const std::string& measures_file,
                       const std::string& study_file) {
  const std::set<std::string> subjects(design.subjects.begin(), design.subjects.end());
  for (const std::string& s : tableSubjects(table))
    if (!subjects.count(s)) throw notInStudy(measures_file, "subject", s, study_file);
  std::set<std::string> conditions;
  for (const StudyCondition& c : design.conditions) conditions.insert(c.name);
  for (const std::string& c : table.conditions)
    if (!conditions.count(c)) throw notInStudy(measures_file, "condition", c, study_file);
}

double GroupCell::mean() const {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

namespace {

GroupCell cell(const GroupPlotInput& in, const StudyGroup& g, std::size_t condition) {
  GroupCell c{g.name, in.conditions.at(condition), {}, {}};
  const std::set<std::string> members(g.subjects.begin(), g.subjects.end());
  for (std::size_t i = 0; i < in.measure->subjects.size(); ++i)
    if (members.count(in.measure->subjects[i])) {
      c.subjects.push_back(in.measure->subjects[i]);
      c.values.push_back(in.measure->values[i].at(condition));
    }
  return c;
}

}  // namespace

std::vector<GroupCell> groupCells(const GroupPlotInput& in) {
  std::vector<GroupCell> cells;
  for (const StudyGroup& g : in.groups)
    for (std::size_t j = 0; j < in.conditions.size(); ++j) cells.push_back(cell(in, g, j));
  return cells;
}

std::string groupPlotCsv(const GroupPlotInput& in) {
  std::string text = "group,condition,n,mean,min,q1,median,q3,max,whisker_lo,whisker_hi,outliers\n";
  for (const GroupCell& c : groupCells(in)) {
    text.append(c.group).append(",").append(c.condition).append(",");
    if (c.values.empty()) {
      text.append("0,,,,,,,,,\n");
      continue;
    }
    const std::string box = boxStatsCells(boxStats(c.values));
    const std::size_t n_end = box.find(',');
    text.append(box.substr(0, n_end)).append(",").append(io::formatNumber(c.mean())).append(box.substr(n_end));
    text.append("\n");
  }
  return text;
}

namespace {

// Condition j's slot, group g's box within it: the centre and the width.
std::pair<double, double> boxPlace(const svg::Frame& f, std::size_t j, std::size_t g, std::size_t groups) {
  const double inner = f.slot * 0.85, start = f.left + static_cast<double>(j) * f.slot + f.slot * 0.075;
  const double each = inner / static_cast<double>(std::max<std::size_t>(groups, 1));
  return {start + (static_cast<double>(g) + 0.5) * each, each * 0.7};
}

std::string groupBox(const svg::Frame& f, const GroupCell& c, std::pair<double, double> place, std::size_t g) {
  std::string s = "<g class=\"box\" data-group=\"" + xmlEscape(c.group) + "\" data-condition=\"";
  s.append(xmlEscape(c.condition)).append("\">\n");
  s += svg::boxGlyph(f, place.first, place.second, c.values, c.subjects, svg::paletteColour(g));
  return s + "</g>\n";
}

std::string groupBoxes(const svg::Frame& f, const GroupPlotInput& in) {
  const std::vector<GroupCell> cells = groupCells(in);
  const std::size_t k = in.conditions.size(), groups = in.groups.size();
  std::string s;
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (!cells[i].values.empty()) s += groupBox(f, cells[i], boxPlace(f, i % k, i / k, groups), i / k);
  for (std::size_t j = 0; j < k; ++j)
    s += svg::text(f.x(j), f.height - f.bottom + 20.0, "middle", xmlEscape(in.conditions[j]), " class=\"condition\"");
  return s;
}

std::vector<double> groupedValues(const GroupPlotInput& in) {
  std::vector<double> all;
  for (const GroupCell& c : groupCells(in)) all.insert(all.end(), c.values.begin(), c.values.end());
  return all;
}

}  // namespace

std::string groupPlotSvg(const GroupPlotInput& in) {
  svg::Frame f;
  const std::size_t k = in.conditions.size(), groups = in.groups.size();
  f.right = 170.0;
  f.slot = std::max(110.0, 40.0 * static_cast<double>(groups) + 30.0);
  f.width = f.left + f.right + f.slot * static_cast<double>(std::max<std::size_t>(k, 1));
  const auto [lo, hi] = svg::valueRange({groupedValues(in)});
  const std::vector<double> ticks = axisTicks(lo, hi, 6);
  f.lo = ticks.front();
  f.hi = ticks.back();
  std::vector<std::string> names, colours;
  for (std::size_t g = 0; g < groups; ++g) {
    names.push_back(in.groups[g].name);
    colours.push_back(svg::paletteColour(g));
  }
  std::string s = svg::open(f, ".iqr{fill-opacity:0.55}");
  s += svg::text(f.width / 2, 22.0, "middle", xmlEscape(in.measure->name), " class=\"title\"");
  s += svg::text(f.width / 2, 42.0, "middle", "by group and condition");
  s += svg::valueAxis(f, ticks, axisName(in.measure->name));
  s += groupBoxes(f, in) + svg::legend(f, names, colours);
  return s + "</svg>\n";
}

}  // namespace aramis::study
