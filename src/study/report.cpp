// The HTML report of a study and its directory of files (docs/study.md "Report").
#include "aramis/study/report.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <iterator>
#include <random>
#include <set>
#include <system_error>

#include "aramis/io/csv.hpp"
#include "aramis/study/box_plot.hpp"
#include "aramis/study/force_plot.hpp"
#include "aramis/study/group_plot.hpp"
#include "aramis/study/svg_png.hpp"

namespace aramis::study {

namespace {

std::string safeStem(const std::string& name) {
  std::string stem;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    const bool ascii_alnum = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
    if (ascii_alnum || c == '.' || c == '_' || c == '-')  // ASCII by hand: std::isalnum follows the locale
      stem += c;
    else if (u < 0x80 || u >= 0xC0)  // a UTF-8 continuation byte adds nothing
      stem += '_';
    if (stem.size() >= 100) break;
  }
  return stem;
}

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

std::string number(const nlohmann::ordered_json& v) {
  if (!v.is_number()) return xmlEscape(v.dump());
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
  return buf;
}

std::string cells(const std::vector<std::string>& values, const char* tag) {
  std::string s = "<tr>";
  for (const std::string& v : values) s += std::string("<") + tag + ">" + v + "</" + tag + ">";
  return s + "</tr>\n";
}

std::string nameList(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + ("<span>" + xmlEscape(names[i]) + "</span>");
  return s;
}

const char* kPageStyle =
    "<style>body{font-family:sans-serif;max-width:60em;margin:1em auto}table{border-collapse:collapse;"
    "margin:0.5em 0}td,th{border:1px solid #999;padding:2px 8px;text-align:right}th{background:#eee}"
    "figure{margin:0.5em 0}</style>\n";

}  // namespace

std::vector<std::string> reportFileStems(const std::vector<std::string>& names) {
  std::vector<std::string> stems;
  std::set<std::string> used;
  for (const std::string& name : names) {
    const std::string base = safeStem(name);
    std::string stem = base;
    for (int i = 2; used.count(lower(stem)); ++i) stem = base + "_" + std::to_string(i);
    used.insert(lower(stem));
    stems.push_back(stem);
  }
  return stems;
}

std::vector<std::string> tableSubjects(const MeasureTable& table) {
  std::vector<std::string> subjects;
  for (const Measure& m : table.measures)
    for (const std::string& s : m.subjects)
      if (std::find(subjects.begin(), subjects.end(), s) == subjects.end()) subjects.push_back(s);
  return subjects;
}

namespace {

std::string fileLink(const std::string& name) {
  const std::string e = xmlEscape(name);
  return "<a href=\"" + e + "\">" + e + "</a>";
}

std::string statsTables(const nlohmann::ordered_json& st) {
  const auto& f = st.at("friedman");
  std::string s = "<table class=\"friedman\">\n";
  s += cells({"Friedman \u03c7\u00b2", "df", "p", "n", "k"}, "th");
  s += cells({number(f.at("statistic")), std::to_string(f.at("k").get<int>() - 1), number(f.at("p")), number(f.at("n")),
              number(f.at("k"))},
             "td");
  s += "</table>\n<table class=\"wilcoxon\">\n";
  s += cells({"a", "b", "statistic", "p", "p_holm", "effect size", "n", "method"}, "th");
  for (const auto& w : st.at("wilcoxon"))
    s += cells({xmlEscape(w.at("a").get<std::string>()), xmlEscape(w.at("b").get<std::string>()),
                number(w.at("statistic")), number(w.at("p")), number(w.at("p_holm")), number(w.at("effect_size")),
                number(w.at("n")), xmlEscape(w.at("method").get<std::string>())},
               "td");
  return s + "</table>\n";
}

// Per group and condition: n, median, mean.
std::string groupTable(const std::vector<GroupCell>& group_cells) {
  std::string s = "<table class=\"groups\">\n" + cells({"group", "condition", "n", "median", "mean"}, "th");
  for (const GroupCell& c : group_cells) {
    const bool any = !c.values.empty();
    s += cells({xmlEscape(c.group), xmlEscape(c.condition), std::to_string(c.values.size()),
                any ? number(boxStats(c.values).median) : "", any ? number(c.mean()) : ""},
               "td");
  }
  return s + "</table>\n";
}

// The files and the page of one report.
class ReportBuilder {
 public:
  ReportBuilder(const MeasureTable& table, const ReportOptions& options)
      : table_(table), options_(options), stats_(studyStats(table)) {}

  std::vector<ReportFile> build(const std::string& title) {
    files_ = {{"stats.json", stats_.dump(2) + "\n"}};
    std::vector<std::string> names;
    for (const Measure& m : table_.measures) names.push_back(m.name);
    const std::vector<std::string> stems = reportFileStems(names);
    std::string body;
    for (std::size_t i = 0; i < table_.measures.size(); ++i) body += measureSection(table_.measures[i], stems[i]);
    body += forcesSection();
    files_.push_back({"report.html", page(title, body)});
    return std::move(files_);
  }

 private:
  // STEM.svg, STEM.png (the SVG rendered) and STEM.csv; the HTML figure inlining the SVG, linking the three.
  std::string figure(const std::string& stem, const std::string& svg, const std::string& csv) {
    files_.push_back({stem + ".svg", svg});
    files_.push_back({stem + ".png", svgToPng(svg, stem + ".png")});
    files_.push_back({stem + ".csv", csv});
    return "<figure>\n" + svg + "<figcaption>" + fileLink(stem + ".svg") + ", " + fileLink(stem + ".png") + ", " +
           fileLink(stem + ".csv") + "</figcaption>\n</figure>\n";
  }

  std::string measureSection(const Measure& m, const std::string& stem) {
    const nlohmann::ordered_json& st = stats_.at(m.name);
    const BoxPlotInput in{&m, table_.conditions, st.at("friedman").at("statistic").get<double>(),
                          st.at("friedman").at("p").get<double>()};
    std::string s = "<section class=\"measure\">\n<h2>" + xmlEscape(m.name) + "</h2>\n" + statsTables(st);
    s += figure("box_" + stem, boxPlotSvg(in), boxPlotCsv(in));
    if (!options_.groups.empty() && isCompletionTime(m.name)) s += groupPart(m, stem);
    return s + "</section>\n";
  }

  std::string groupPart(const Measure& m, const std::string& stem) {
    const GroupPlotInput in{&m, table_.conditions, options_.groups};
    std::string s = "<h3>By group</h3>\n" + groupTable(groupCells(in));
    return s + figure("groups_" + stem, groupPlotSvg(in), groupPlotCsv(in));
  }

  std::string forcesSection() {
    if (options_.forces.empty()) return "";
    std::vector<std::string> tasks;
    for (const ForceProgression& p : options_.forces)
      if (std::find(tasks.begin(), tasks.end(), p.task) == tasks.end()) tasks.push_back(p.task);
    const std::vector<std::string> stems = reportFileStems(tasks);
    std::string s = "<section class=\"forces\">\n<h2>Force over time</h2>\n";
    s += "<p>Per task, condition and track: |f| of each run held from sample to sample, over normalised time (0 at "
         "the run's first sample, 1 at its last), averaged over the condition's runs; the band spans their minimum "
         "to maximum.</p>\n";
    for (std::size_t i = 0; i < tasks.size(); ++i) s += forceFigure(tasks[i], stems[i]);
    return s + "</section>\n";
  }

  std::string forceFigure(const std::string& task, const std::string& stem) {
    std::vector<ForceProgression> of_task;
    std::copy_if(options_.forces.begin(), options_.forces.end(), std::back_inserter(of_task),
                 [&](const ForceProgression& p) { return p.task == task; });
    const std::string heading = task.empty() ? "" : "<h3>" + xmlEscape(task) + "</h3>\n";
    return heading +
           figure(stem.empty() ? "forces" : "forces_" + stem, forcePlotSvg(task, of_task), forcePlotCsv(of_task));
  }

  std::string page(const std::string& title, const std::string& body) const {
    const std::vector<std::string> subjects = tableSubjects(table_);
    std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>" +
                    xmlEscape(title) + "</title>\n" + kPageStyle + "</head>\n<body>\n<h1>" + xmlEscape(title) +
                    "</h1>\n";
    s += "<p class=\"conditions\">Conditions (" + std::to_string(table_.conditions.size()) +
         "): " + nameList(table_.conditions) + "</p>\n";
    s += "<p class=\"subjects\">Subjects (" + std::to_string(subjects.size()) + "): " + nameList(subjects) + "</p>\n";
    s += groupsLine();
    s += "<p>Per measure: the Friedman test over the conditions, pairwise Wilcoxon signed-rank tests with "
         "Holm's adjustment and the matched-pairs rank-biserial correlation as effect size (stats.json). Boxes: "
         "quartiles by linear interpolation (numpy's default), whiskers to the most extreme value within 1.5 IQR, "
         "circles beyond them outliers, one dot per subject.</p>\n";
    return s + body + "</body>\n</html>\n";
  }

  std::string groupsLine() const {
    std::string s;
    for (const StudyGroup& g : options_.groups)
      s.append("<p class=\"group\">Group ")
          .append(xmlEscape(g.name))
          .append(": ")
          .append(nameList(g.subjects))
          .append("</p>\n");
    return s;
  }

  const MeasureTable& table_;
  const ReportOptions& options_;
  nlohmann::ordered_json stats_;
  std::vector<ReportFile> files_;
};

}  // namespace

std::vector<ReportFile> studyReport(const MeasureTable& table, const std::string& title, const ReportOptions& options) {
  return ReportBuilder(table, options).build(title);
}

namespace {

// A temporary directory that is removed unless released.
struct TempDir {
  std::filesystem::path path;
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) std::filesystem::remove_all(path, ec);
  }
};

void writeFile(const std::filesystem::path& file, const std::string& text) {
  std::FILE* f = std::fopen(file.c_str(), "wbx");
  const bool ok = f && std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 &&
                  ::fsync(::fileno(f)) == 0;
  if ((f && std::fclose(f) != 0) || !ok) throw io::OutputError(file.string() + ": write failed");
}

// DIR.<random>.tmp beside DIR (as io::AtomicFile names its temporaries), made by mkdir, which never follows a
// link and fails on a name that is there: no other writer holds it. Its mode is what mkdir gives under the
// umask. Empty when none could be made.
std::filesystem::path temporaryBeside(const std::filesystem::path& dir) {
  std::random_device device;
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, ".%08x.tmp", device());
    std::filesystem::path temp = dir;
    temp += suffix;
    if (::mkdir(temp.c_str(), 0777) == 0) return temp;
    if (errno != EEXIST) break;
  }
  return {};
}

}  // namespace

void writeReportDirectory(const std::filesystem::path& out, const std::vector<ReportFile>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = out.filename().empty() ? out.parent_path() : out;  // "DIR/" is DIR
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  if (dir.empty() || !fs::is_directory(parent, ec)) throw io::OutputError(out.string() + ": its folder does not exist");
  const fs::file_status there = fs::symlink_status(dir, ec);
  if (fs::exists(there) && (!fs::is_directory(there) || !fs::is_empty(dir, ec)))
    throw io::OutputError(out.string() + ": exists and is not an empty directory (nothing written)");
  TempDir temp{temporaryBeside(dir)};
  if (temp.path.empty()) throw io::OutputError(out.string() + ": cannot create a temporary directory beside it");
  for (const ReportFile& f : files) writeFile(temp.path / f.name, f.text);
  fs::rename(temp.path, dir, ec);
  if (ec) throw io::OutputError(out.string() + ": " + ec.message() + " (nothing written)");
  temp.path.clear();
}

}  // namespace aramis::study
