// The report's added figures (docs/study.md "Report"): PNG copies of the SVG figures (decoded with cairo: size,
// signature, pixels where the SVG puts a box), boxes per group and condition against numbers the test computes from
// the values it wrote, force progressions against sessions with known piecewise-constant forces that the test stores
// itself in an SQLite store, and all of it end to end through aramis-cli study report --study --db.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "aramis/io/csv.hpp"
#include "aramis/storage/store.hpp"
#include "aramis/study/force_progression.hpp"
#include "aramis/study/group_plot.hpp"
#include "aramis/study/report.hpp"
#include "aramis/study/svg_png.hpp"
#include "cli_runner.hpp"
#include "study_temp_dir.hpp"

namespace aramis::study {
namespace {

namespace fs = std::filesystem;
using test::runCli;

// ---- PNG ----

std::uint32_t bigEndian(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes.at(at + i));
  return v;
}

// The number attribute `name` of the first element `tag` (with `cls` as its class when given) of an SVG. Plain
// string search: GCC 12's std::regex trips -Wmaybe-uninitialized under the sanitizers' -O1.
double svgAttribute(const std::string& svg, const std::string& tag, const std::string& cls, const std::string& name) {
  const std::string open = "<" + tag + (cls.empty() ? std::string() : " class=\"" + cls + "\"");
  std::size_t at = svg.find(open);
  while (at != std::string::npos && svg[at + open.size()] != ' ' && svg[at + open.size()] != '>' &&
         svg[at + open.size()] != '/')
    at = svg.find(open, at + 1);
  if (at == std::string::npos) return std::nan("");
  const std::string e = svg.substr(at, svg.find('>', at) - at);
  const std::size_t v = e.find(" " + name + "=\"");
  return v == std::string::npos ? std::nan("") : std::stod(e.substr(v + name.size() + 3));
}

// The cells of the first table row of `html` that starts with `lead` (cells after it, up to </tr>).
std::vector<std::string> rowAfter(const std::string& html, const std::string& lead) {
  std::vector<std::string> cells;
  std::size_t at = html.find(lead);
  if (at == std::string::npos) return cells;
  const std::size_t end = html.find("</tr>", at);
  for (at += lead.size(); at < end;) {
    const std::size_t close = html.find("</td>", at);
    cells.push_back(html.substr(at, close - at));
    at = close + std::string("</td><td>").size();
  }
  return cells;
}

// A decoded PNG: its ARGB pixels.
class Png {
 public:
  explicit Png(const fs::path& file) : surface_(cairo_image_surface_create_from_png(file.c_str())) {}
  ~Png() { cairo_surface_destroy(surface_); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  std::uint32_t at(double x, double y) const {
    const int stride = cairo_image_surface_get_stride(surface_);
    const unsigned char* row = cairo_image_surface_get_data(surface_) + static_cast<int>(y) * stride;
    return reinterpret_cast<const std::uint32_t*>(row)[static_cast<int>(x)];
  }

 private:
  cairo_surface_t* surface_;
};

// The PNG beside an SVG: PNG signature, the IHDR's width and height those of the SVG, decodable.
void expectPngOf(const std::string& svg, const fs::path& png_file) {
  std::ifstream in(png_file, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string png = bytes.str();
  ASSERT_GE(png.size(), 24U) << png_file;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png_file;
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(bigEndian(png, 16), static_cast<std::uint32_t>(std::ceil(svgAttribute(svg, "svg", "", "width"))));
  EXPECT_EQ(bigEndian(png, 20), static_cast<std::uint32_t>(std::ceil(svgAttribute(svg, "svg", "", "height"))));
  EXPECT_TRUE(Png(png_file).ok()) << png_file;
}

// The pixel at the centre of the SVG's first q1..q3 box is not the background's (the top left corner).
void expectBoxDrawn(const std::string& svg, const fs::path& png_file) {
  const Png png(png_file);
  ASSERT_TRUE(png.ok());
  const double x = svgAttribute(svg, "rect", "iqr", "x") + svgAttribute(svg, "rect", "iqr", "width") / 2;
  const double y = svgAttribute(svg, "rect", "iqr", "y") + svgAttribute(svg, "rect", "iqr", "height") / 2;
  ASSERT_TRUE(std::isfinite(x) && std::isfinite(y));
  EXPECT_EQ(png.at(1, 1), 0xFFFFFFFFU) << "a white background";
  EXPECT_NE(png.at(x, y), png.at(1, 1)) << "no box at " << x << ", " << y << " in " << png_file;
}

TEST(StudyPng, RendersTheSvgAtItsSizeAndRefusesBrokenSvgNamingTheFile) {
  const std::string svg =
      R"(<svg xmlns="http://www.w3.org/2000/svg" width="120.00" height="80.50" viewBox="0 0 120 80.5">)"
      R"(<rect class="iqr" x="40" y="20" width="30" height="30" style="fill:#102030"/></svg>)";
  const fs::path file = fs::temp_directory_path() / ("aramis_png_" + std::to_string(::getpid()) + ".png");
  const std::string png = svgToPng(svg, "x.png");
  std::ofstream(file, std::ios::binary) << png;
  expectPngOf(svg, file);
  const Png decoded(file);
  EXPECT_EQ(decoded.width(), 120);
  EXPECT_EQ(decoded.height(), 81);
  EXPECT_EQ(decoded.at(55, 35), 0xFF102030U);  // opaque, the rectangle's colour
  expectBoxDrawn(svg, file);
  fs::remove(file);
  for (const char* bad :
       {"<svg", "not svg at all", R"(<svg xmlns="http://www.w3.org/2000/svg" width="0" height="0"/>)"}) {
    try {
      (void)svgToPng(bad, "box_bad.png");
      ADD_FAILURE() << "rendered " << bad;
    } catch (const io::OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("box_bad.png"), std::string::npos) << e.what();
    }
  }
}

// ---- groups ----

// numpy's default percentile (type 7), written out here.
double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  return lo + 1 < v.size() ? v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]) : v[lo];
}

std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) rows.push_back(io::splitCsvLine(line));
  return rows;
}

const std::vector<std::string> kGroupSubjects = {"s1", "s2", "s3", "s4", "s5", "s6"};
const std::vector<std::string> kGroupConditions = {"none", "x1"};

// Subject i under condition j: a value the test knows.
double timeOf(std::size_t subject, std::size_t condition) {
  return 30.0 + 7.0 * std::fmod(1.7 * static_cast<double>(subject * subject), 5.0) -
         4.0 * static_cast<double>(condition);
}

// The groups' rows against numbers from the values: n, mean, q1, median, q3 per group and condition.
void expectGroupCsv(const std::string& csv, const std::vector<StudyGroup>& groups) {
  const auto rows = csvRows(csv);
  ASSERT_EQ(rows.size(), 1 + groups.size() * kGroupConditions.size()) << csv;
  EXPECT_EQ(rows[0].size(), 12U);
  std::size_t r = 1;
  for (const StudyGroup& g : groups)
    for (std::size_t c = 0; c < kGroupConditions.size(); ++c, ++r) {
      std::vector<double> v;
      for (const std::string& s : g.subjects)
        v.push_back(timeOf(static_cast<std::size_t>(std::stoi(s.substr(1)) - 1), c));
      ASSERT_EQ(rows[r].at(0), g.name);
      ASSERT_EQ(rows[r].at(1), kGroupConditions[c]);
      EXPECT_EQ(std::stoul(rows[r].at(2)), v.size());
      EXPECT_NEAR(std::stod(rows[r].at(3)), std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()),
                  1e-12);
      EXPECT_NEAR(std::stod(rows[r].at(5)), percentile(v, 0.25), 1e-12) << csv;
      EXPECT_NEAR(std::stod(rows[r].at(6)), percentile(v, 0.5), 1e-12) << csv;
      EXPECT_NEAR(std::stod(rows[r].at(7)), percentile(v, 0.75), 1e-12) << csv;
    }
}

TEST(StudyGroupPlot, CellsFollowTheGroupsAndTheirNumbersTheValues) {
  Measure m{"knot.completion_time_s", kGroupSubjects, {}};
  for (std::size_t s = 0; s < kGroupSubjects.size(); ++s) m.values.push_back({timeOf(s, 0), timeOf(s, 1)});
  // s4 in no group; "expert" before "novice" though it sorts after: file order.
  const std::vector<StudyGroup> groups = {{"novice", {"s1", "s3", "s5"}}, {"expert", {"s6", "s2"}}};
  const GroupPlotInput in{&m, kGroupConditions, groups};
  const std::vector<GroupCell> cells = groupCells(in);
  ASSERT_EQ(cells.size(), 4U);
  EXPECT_EQ(cells[2].group, "expert");
  EXPECT_EQ(cells[2].subjects, (std::vector<std::string>{"s2", "s6"}));  // the measure's order
  EXPECT_EQ(cells[3].values, (std::vector<double>{timeOf(1, 1), timeOf(5, 1)}));
  // The group's subjects in the measure's order give the same numbers as the file's order.
  expectGroupCsv(groupPlotCsv(in), {{"novice", {"s1", "s3", "s5"}}, {"expert", {"s2", "s6"}}});
  EXPECT_TRUE(isCompletionTime("completion_time_s"));
  EXPECT_TRUE(isCompletionTime("knot.completion_time_s"));
  EXPECT_FALSE(isCompletionTime("xcompletion_time_s"));
  EXPECT_FALSE(isCompletionTime(".completion_time_s_t1"));
  // A group none of whose subjects has the measure: n 0, nothing drawn.
  const GroupPlotInput empty{&m, kGroupConditions, {{"absent", {"s9"}}}};
  EXPECT_EQ(csvRows(groupPlotCsv(empty)).at(1).at(2), "0");
  EXPECT_EQ(groupPlotSvg(empty).find("class=\"box\""), std::string::npos);
}

// ---- force progressions ----

struct Piece {
  double t, fx, fy;
};

storage::Id storeRun(storage::Store& store, const nlohmann::json& tags,
                     const std::map<int, std::vector<Piece>>& tracks) {
  storage::SessionInfo info;
  info.name = "run";
  info.tags_json = tags.dump();
  const storage::Id id = store.startSession(info);
  for (const auto& [track, pieces] : tracks) {
    std::vector<storage::SampleRow> rows;
    for (const Piece& p : pieces) {
      storage::SampleRow r;
      r.track = track;
      r.seq = static_cast<std::int64_t>(rows.size());
      r.t = p.t;
      r.force[0] = p.fx;
      r.force[1] = p.fy;
      rows.push_back(r);
    }
    store.insertSamples(id, rows.data(), rows.size());
  }
  return id;
}

nlohmann::json runTags(const std::string& subject, const std::string& condition, const std::string& task) {
  return {{"study", "f"}, {"subject", subject}, {"condition", condition}, {"task", task}};
}

// Sessions with known forces: under "a", s1's run lasts 4 s from t = 10 s at a constant 2 N on track 1 (track 2
// without force); s2's lasts 2 s, 1 N then 3 N from its second 1 on. Under "b", s1 at (3, 4) N = 5 N. Runs the
// table does not name: another task, a subject outside it, untagged, without samples.
void storeKnownRuns(storage::Store& store) {
  storeRun(store, runTags("s1", "a", "knot"),
           {{1, {{10, 2, 0}, {11.5, 2, 0}, {14, 2, 0}}}, {2, {{10, 0, 0}, {12, 0, 0}, {14, 0, 0}}}});
  storeRun(store, runTags("s2", "a", "knot"), {{1, {{0, 1, 0}, {0.5, 1, 0}, {1, 3, 0}, {2, 3, 0}}}});
  storeRun(store, runTags("s1", "b", "knot"), {{1, {{0, 3, 4}, {3, 3, 4}}}});
  storeRun(store, runTags("s1", "a", "stenosis"), {{1, {{0, 50, 0}, {1, 50, 0}}}});
  storeRun(store, runTags("s9", "a", "knot"), {{1, {{0, 50, 0}, {1, 50, 0}}}});
  storeRun(store, nlohmann::json::object(), {{1, {{0, 50, 0}, {1, 50, 0}}}});
  storeRun(store, runTags("s2", "b", "knot"), {});
}

// What the definition gives for the sessions above at normalised time u, under "a": s1 2 N throughout; s2 1 N before
// half its duration, 3 N from then on.
double s2ForceAt(double u) { return u * 2.0 >= 1.0 ? 3.0 : 1.0; }

void expectConditionA(const ForceProgression& p, std::size_t points) {
  EXPECT_EQ(p.task, "knot");
  EXPECT_EQ(p.condition, "a");
  EXPECT_EQ(p.track, 1);
  EXPECT_EQ(p.runs, 2U);
  ASSERT_EQ(p.u.size(), points);
  for (std::size_t i = 0; i < points; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(points - 1);
    EXPECT_DOUBLE_EQ(p.u[i], u);
    EXPECT_DOUBLE_EQ(p.mean[i], (2.0 + s2ForceAt(u)) / 2.0) << "u " << u;
    EXPECT_DOUBLE_EQ(p.min[i], std::min(2.0, s2ForceAt(u))) << "u " << u;
    EXPECT_DOUBLE_EQ(p.max[i], std::max(2.0, s2ForceAt(u))) << "u " << u;
  }
}

MeasureTable knotTable() {
  MeasureTable t;
  t.conditions = {"a", "b"};
  t.measures.push_back({"knot.completion_time_s", {"s1", "s2"}, {{4, 3}, {2, 1}}});
  t.measures.push_back({"knot.peak_force_n_t1", {"s1", "s2"}, {{2, 5}, {3, 1}}});
  return t;
}

class StudyForces : public StudyTempDir {};

TEST_F(StudyForces, ProgressionsAverageKnownRunsOverNormalisedTime) {
  const auto store = storage::openStore("sqlite:" + (dir_ / "f.db").string());
  storeKnownRuns(*store);
  const RunSelection selection = runSelection(knotTable());
  ASSERT_EQ(selection.tasks.size(), 1U);
  EXPECT_EQ(selection.tasks[0].name, "knot");
  const std::vector<ForceRun> runs = loadForceRuns(*store, selection);
  ASSERT_EQ(runs.size(), 3U);  // the three runs of the table's subjects, conditions and task with samples
  EXPECT_DOUBLE_EQ(runs[0].duration, 4.0);
  ASSERT_EQ(runs[0].tracks.size(), 1U);  // track 2 has no force
  EXPECT_EQ(runs[0].tracks[0].t, (std::vector<double>{0.0, 1.5, 4.0}));
  const std::vector<ForceProgression> p = forceProgressions(*store, knotTable(), 9);
  ASSERT_EQ(p.size(), 2U);
  expectConditionA(p[0], 9);
  EXPECT_EQ(p[1].condition, "b");
  EXPECT_EQ(p[1].runs, 1U);
  for (double f : p[1].mean) EXPECT_DOUBLE_EQ(f, 5.0);  // a constant 5 N: a flat curve
  expectConditionA(forceProgressions(runs, selection, 200)[0], 200);
  // Measures without a task prefix take the sessions without a task tag.
  MeasureTable untagged = knotTable();
  untagged.measures[0].name = "completion_time_s";
  EXPECT_EQ(runSelection(untagged).tasks.at(0).name, "");
  EXPECT_TRUE(forceProgressions(*store, untagged).empty());
  EXPECT_THROW((void)forceProgressions(runs, selection, 1), std::invalid_argument);
}

// ---- end to end ----

class StudyFigures : public StudyTempDir {
 protected:
  fs::path measures() {
    std::string csv = "subject,condition,measure,value\n";
    for (std::size_t s = 0; s < kGroupSubjects.size(); ++s)
      for (std::size_t c = 0; c < kGroupConditions.size(); ++c)
        csv += kGroupSubjects[s] + "," + kGroupConditions[c] + ",knot.completion_time_s," +
               io::formatNumber(timeOf(s, c)) + "\n";
    return write("m.csv", csv);
  }
  fs::path study(const std::string& groups, const std::string& name = "study.json") {
    return write(name, R"({"schema": "aramis.study/1", "name": "f", "tasks": ["knot"],
      "subjects": {"count": 6}, "conditions": [{"name": "none"}, {"name": "x1"}, {"name": "x2"}],
      "groups": )" + groups +
                           "}");
  }
  // Under "none": s1's run 2 N throughout, s2's 1 N then 3 N (as storeKnownRuns' "a").
  std::string store() {
    const fs::path db = dir_ / "runs.db";
    const auto s = storage::openStore("sqlite:" + db.string());
    storeRun(*s, runTags("s1", "none", "knot"), {{1, {{10, 2, 0}, {14, 2, 0}}}});
    storeRun(*s, runTags("s2", "none", "knot"), {{1, {{0, 1, 0}, {1, 3, 0}, {2, 3, 0}}}});
    storeRun(*s, runTags("s3", "x1", "knot"), {{2, {{0, 0, 1}, {5, 0, 1}}}});
    return "sqlite:" + db.string();
  }
  nlohmann::json structure(const std::vector<fs::path>& files) {
    std::string cmd = std::string("/usr/bin/python3 ") + ARAMIS_STUDY_SVG_CHECK + " " + (dir_ / "check.json").string();
    for (const fs::path& f : files) cmd += " '" + f.string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    return nlohmann::json::parse(read(dir_ / "check.json"));
  }
};

void expectForceCsv(const std::string& csv) {
  const auto rows = csvRows(csv);
  ASSERT_EQ(rows.size(), 1U + 200U + 200U);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"condition", "track", "runs", "u", "mean_n", "min_n", "max_n"}));
  for (std::size_t i = 0; i < 200; ++i) {
    const auto& a = rows[1 + i];
    const double u = static_cast<double>(i) / 199.0;
    ASSERT_EQ(a.at(0), "none");
    EXPECT_EQ(a.at(1), "1");
    EXPECT_EQ(a.at(2), "2");
    EXPECT_DOUBLE_EQ(std::stod(a.at(3)), u);
    EXPECT_DOUBLE_EQ(std::stod(a.at(4)), (2.0 + s2ForceAt(u)) / 2.0);
    EXPECT_DOUBLE_EQ(std::stod(a.at(5)), std::min(2.0, s2ForceAt(u)));
    const auto& b = rows[201 + i];
    EXPECT_EQ(b.at(0), "x1");
    EXPECT_EQ(b.at(1), "2");
    EXPECT_DOUBLE_EQ(std::stod(b.at(4)), 1.0);
  }
}

TEST_F(StudyFigures, ReportWithStudyAndStoreDrawsGroupsAndForcesAsSvgPngAndCsv) {
  const fs::path in = measures(), out = dir_ / "report";
  const fs::path st = study(R"({"novice": ["s1", "s3", "s5"], "expert": ["s2", "s6"]})");
  const auto run = runCli("study report --in " + in.string() + " --out " + out.string() + " --study " + st.string() +
                          " --db " + store());
  ASSERT_EQ(run.code, 0) << test::cliStderr();
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary.at("groups"), 2);
  EXPECT_EQ(summary.at("force_progressions"), 2);
  EXPECT_EQ(summary.at("files"), 1 + 3 + 3 + 3 + 1);  // stats, box, groups, forces (svg, png, csv), page
  expectGroupCsv(read(out / "groups_knot.completion_time_s.csv"),
                 {{"novice", {"s1", "s3", "s5"}}, {"expert", {"s2", "s6"}}});
  expectForceCsv(read(out / "forces_knot.csv"));
  for (const std::string stem : {"box_knot.completion_time_s", "groups_knot.completion_time_s", "forces_knot"})
    expectPngOf(read(out / (stem + ".svg")), out / (stem + ".png"));
  for (const std::string stem : {"box_knot.completion_time_s", "groups_knot.completion_time_s"})
    expectBoxDrawn(read(out / (stem + ".svg")), out / (stem + ".png"));
  const fs::path groups = out / "groups_knot.completion_time_s.svg", forces = out / "forces_knot.svg";
  const nlohmann::json s = structure({groups, forces, out / "report.html"});
  EXPECT_EQ(s.at(groups.string()).at("group_boxes"),
            nlohmann::json::parse(R"([["novice", "none", 3], ["novice", "x1", 3], ["expert", "none", 2],
                                      ["expert", "x1", 2]])"));
  EXPECT_EQ(s.at(forces.string()).at("curves"), nlohmann::json::parse(R"([["none", 1, 2, 200, 400],
                                                                          ["x1", 2, 1, 200, 400]])"));
  const nlohmann::json& page = s.at((out / "report.html").string());
  EXPECT_EQ(page.at("group_boxes").size(), 4U);
  EXPECT_EQ(page.at("curves").size(), 2U);
  const std::string html = read(out / "report.html");
  for (const std::string link :
       {"href=\"box_knot.completion_time_s.png\"", "href=\"groups_knot.completion_time_s.png\"",
        "href=\"forces_knot.png\"", "href=\"forces_knot.csv\"", "<table class=\"groups\">"})
    EXPECT_NE(html.find(link), std::string::npos) << link;
}

// The group table of the page: n, median, mean per group and condition, from the values.
TEST_F(StudyFigures, PageTableAndRefusalsOfStudyAndStore) {
  const fs::path in = measures(), out = dir_ / "report";
  ASSERT_EQ(runCli("study report --in " + in.string() + " --out " + out.string() + " --study " +
                   study(R"({"g": ["s4", "s2"]})").string())
                .code,
            0)
      << test::cliStderr();
  const std::string html = read(out / "report.html");
  const std::vector<std::string> cells = rowAfter(html, "<tr><td>g</td><td>x1</td><td>");
  ASSERT_EQ(cells.size(), 3U) << html;
  const std::vector<std::string> row = {"", cells[0], cells[1], cells[2]};
  const std::vector<double> v = {timeOf(1, 1), timeOf(3, 1)};  // s2, s4 under x1
  EXPECT_EQ(row[1], "2");
  EXPECT_NEAR(std::stod(row[2]), percentile(v, 0.5), 1e-5 * percentile(v, 0.5));  // 6 significant digits
  EXPECT_NEAR(std::stod(row[3]), (v[0] + v[1]) / 2.0, 1e-5 * percentile(v, 0.5));
  EXPECT_FALSE(fs::exists(out / "forces.svg"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" --study " + study(R"({"g": ["s1", "s7"]})", "a.json").string(), "'s7' is not a subject of the study"},
      {" --study " + study(R"({"g": ["s1"], "h": ["s1"]})", "b.json").string(), "'s1' is in group 'g' already"},
      {" --study " + study(R"({"g": "s1"})", "c.json").string(), "c.json.groups.g: expected an array"},
      {" --study " + write("small.json", R"({"schema": "aramis.study/1", "name": "f", "tasks": ["knot"],
          "subjects": {"count": 5}, "conditions": [{"name": "none"}, {"name": "x1"}]})")
                         .string(),
       "subject 's6' is not a subject of the study"},
      {" --db sqlite:" + (dir_ / "empty.db").string(), "no stored session with forces is a run of the measures"},
  };
  for (const auto& [options, needle] : cases) {
    const fs::path fresh = dir_ / "refused";
    EXPECT_EQ(runCli("study report --in " + in.string() + " --out " + fresh.string() + options).code, 2) << needle;
    EXPECT_NE(test::cliStderr().find(needle), std::string::npos) << test::cliStderr();
    EXPECT_FALSE(fs::exists(fresh)) << needle;
  }
}

}  // namespace
}  // namespace aramis::study
