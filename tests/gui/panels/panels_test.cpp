// QTest GUI tests of the panels (docs/gui-panels.md), in real windows under Xvfb. Each test drives a panel the
// way a user does (buttons, the timeline, drag and drop) and checks the result against the core library's own
// models: key-frames reach the preview hook and the overlay, the PlanChecker's message for a too-fast plan,
// learning a synthesized demonstration (skill::demo_synth ground truth), a task built by drag and drop read
// back by skill::loadTask, and a scripted teleoperation session. Screenshots: panel_<test>.png.
#include <Inventor/SoDB.h>
#include <Inventor/nodes/SoSeparator.h>
#include <unistd.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMimeData>
#include <QPushButton>
#include <QTableWidget>
#include <QToolTip>
#include <QtCharts/QAreaSeries>
#include <QtCharts/QBoxPlotSeries>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <QtTest/QtTest>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "aramis/model/config_error.hpp"
#include "aramis/skill/demo_synth.hpp"
#include "aramis/skill/learner.hpp"
#include "aramis/study/force_progression.hpp"
#include "aramis/study/group_plot.hpp"
#include "aramis/study/run_measures.hpp"
#include "background_task.hpp"
#include "panels/box_plot_widget.hpp"
#include "panels/decomposition_timeline.hpp"
#include "panels/force_progression_chart.hpp"
#include "panels/group_box_chart.hpp"
#include "panels/keyframe_editor.hpp"
#include "panels/learning_panel.hpp"
#include "panels/online_panel.hpp"
#include "panels/plot_widget.hpp"
#include "panels/study_figures.hpp"
#include "panels/study_panel.hpp"
#include "panels/task_editor.hpp"
#include "plan_support.hpp"

using namespace aramis;
using aramis::gui::KeyFrameEditor;
using aramis::gui::KeyFrameRef;

namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("aramis_panels_" + std::to_string(::getpid()) + "_" + name);
}

void screenshot(QWidget& w, const QString& name) {
  w.repaint();
  QCoreApplication::processEvents();
  const QImage image = w.grab().toImage();
  QVERIFY(!image.isNull());
  QVERIFY(image.save("panel_" + name + ".png"));
}

// The set-up, a fresh store and an overlay, with hooks that record what the panels show.
struct Fixture {
  model::SetUp setup = model::SetUp::loadNamed("default");
  std::filesystem::path db = temp("store.sqlite");
  std::unique_ptr<storage::Store> store;
  SoSeparator* overlay = new SoSeparator;
  std::map<int, kinematics::ArmJoints> shown;  // last joints per track
  std::size_t show_calls = 0;
  std::optional<kinematics::Pose> next_tip;

  Fixture() {
    std::filesystem::remove(db);
    store = storage::openStore("sqlite:" + db.string());
    overlay->ref();
  }
  ~Fixture() {
    overlay->unref();
    store.reset();
    std::filesystem::remove(db);
  }
  gui::PanelContext context() {
    gui::PanelContext c{setup, *store, nullptr, {}, {}, {}};
    c.overlay = overlay;
    c.show_joints = [this](int track, const kinematics::ArmJoints& j) {
      shown[track] = j;
      ++show_calls;
    };
    c.current_tip = [this](int) { return next_tip; };
    return c;
  }
};

QDoubleSpinBox* spinNamed(QWidget& w, const char* name) {
  auto* s = w.findChild<QDoubleSpinBox*>(name);
  if (!s) qFatal("no spin box %s", name);
  return s;
}

QPushButton* buttonNamed(QWidget& w, const char* name) {
  auto* b = w.findChild<QPushButton*>(name);
  if (!b) qFatal("no button %s", name);
  return b;
}

// The spin boxes hold milliseconds.
trajectory::KeyFramePlan roundTimes(trajectory::KeyFramePlan plan) {
  for (trajectory::KeyFrame& k : plan.keyframes) k.t = std::round(k.t * 1000.0) / 1000.0;
  return plan;
}

// Adds the key-frames of `plan` through the editor's controls: time spin box, current tip (the hook), Add.
void addThroughUi(KeyFrameEditor& editor, Fixture& f, const trajectory::KeyFramePlan& plan) {
  editor.setEditTrack(plan.track);
  for (const trajectory::KeyFrame& k : plan.keyframes) {
    f.next_tip = k.pose;
    spinNamed(editor, "new_time")->setValue(k.t);
    QTest::mouseClick(buttonNamed(editor, "add_keyframe"), Qt::LeftButton);
  }
}

// A synthesized demonstration (two learned tracks) as one stored trajectory.
storage::Id storeDemo(storage::Store& store, std::uint64_t seed, skill::SynthDemo* out) {
  skill::SynthOptions o;
  o.seed = seed;
  *out = skill::synthesizeKnotDemo(o);
  return store.importTrajectory("synth-" + std::to_string(seed), out->recording);
}

// Pixels of an image that satisfy `is`.
template <class Pred>
long countPixels(const QImage& image, Pred is) {
  long n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += is(QColor(image.pixel(x, y))) ? 1 : 0;
  return n;
}

bool isPassedGreen(const QColor& c) { return c.hueF() > 0.36 && c.hueF() < 0.45 && c.saturation() > 150; }
bool isStopRed(const QColor& c) { return (c.hue() <= 3 || c.hue() >= 357) && c.saturation() > 200 && c.value() > 170; }

// The time line's lanes, without the legend above them (it shows every mark).
QImage lanesImage(gui::DecompositionTimeline& timeline) {
  const QImage image = timeline.grab().toImage();
  const int top = timeline.eventY(0) - 12;
  return image.copy(0, top, image.width(), image.height() - top);
}

// A screenshot of the panel that is worth looking at: the panel's size, many colours, not mostly one colour.
void checkedScreenshot(QWidget& w, const QString& name) {
  screenshot(w, name);
  const QImage image("panel_" + name + ".png");
  QCOMPARE(image.size(), w.size());
  std::map<QRgb, long> count;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) ++count[image.pixel(x, y) & 0xffffffu];
  long most = 0;
  for (const auto& [rgb, n] : count) most = std::max(most, n);
  QVERIFY2(count.size() >= 64, qPrintable(QString::number(count.size())));
  QVERIFY(most < static_cast<long>(image.width()) * image.height() * 3 / 4);
}

// The time line shows the learner's outcome: a lane per learned track, its events, every candidate the search
// weighed, the chosen ends at the primitives' ends; a candidate's tool tip and a click on it give its figures.
void checkTimeline(gui::LearningPanel& panel, const skill::LearnOutcome& o) {
  gui::DecompositionTimeline& timeline = *panel.timeline();
  const gui::TimelineModel& m = timeline.model();
  QVERIFY(m.learned);
  QCOMPARE(m.accepted, o.accepted);
  std::size_t learned = 0;
  for (const skill::TrackDef& t : panel.task().tracks) learned += t.learned ? 1 : 0;
  QCOMPARE(m.lanes.size(), learned);
  QVERIFY(o.prepared_ok);
  for (std::size_t l = 0; l < m.lanes.size(); ++l) {
    const gui::TimelineLane& lane = m.lanes[l];
    QCOMPARE(lane.events.size(), o.prepared.events.at(lane.track).size());
    QVERIFY(lane.span.has_value());
    QCOMPARE(lane.span->t0, o.prepared.spans.at(lane.track).t0);
    QVERIFY(timeline.eventY(l) > 0 && timeline.eventY(l) < timeline.height());
    for (const skill::Event& e : lane.events) QVERIFY(timeline.xOf(e.t) > 0 && timeline.xOf(e.t) < timeline.width());
  }
  QVERIFY(m.eventCount() > 0);
  std::size_t weighed = 0;
  for (const skill::TaskletTrace& t : o.decomposition.trace.tasklets) {
    weighed += t.candidates.size();
    const gui::TimelineRow* row = m.row(t.id);
    QVERIFY2(row, t.id.str().c_str());
    QCOMPARE(row->candidates.size(), t.candidates.size());
    QCOMPARE(row->chosen.has_value(), t.chosen);
    if (t.chosen) QCOMPARE(row->chosen->t1, t.chosen_t1);
  }
  QCOMPARE(m.candidateCount(), weighed);
  QVERIFY(weighed > 0);
  // The chosen ends are the primitives' ends, one per primitive.
  std::set<std::pair<std::string, double>> chosen, ends;
  for (const gui::TimelineLane& lane : m.lanes)
    for (const gui::TimelineRow& row : lane.rows)
      if (row.chosen) chosen.insert({row.id.str(), row.chosen->t1});
  for (const skill::PrimitiveSpan& p : o.decomposition.primitives) ends.insert({p.id.str(), p.t1});
  QVERIFY(chosen == ends);
  // A candidate under the mouse: its figures in the tool tip and, clicked, under the time line.
  for (const gui::TimelineLane& lane : m.lanes)
    for (const gui::TimelineRow& row : lane.rows) {
      if (row.candidates.empty()) continue;
      const gui::TimelineCandidate& c = row.candidates.front();
      const QPoint at(timeline.xOf(c.t), timeline.rowY(row.id));
      QVERIFY2(timeline.explain(at).contains(QString::fromStdString(c.detail)), qPrintable(timeline.explain(at)));
      QTest::mouseClick(&timeline, Qt::LeftButton, {}, at);
      QVERIFY(panel.timelineDetail().contains(QString::fromStdString(c.detail)));
      QHelpEvent help(QEvent::ToolTip, at, timeline.mapToGlobal(at));
      QApplication::sendEvent(&timeline, &help);
      QVERIFY2(QToolTip::text().contains(QString::fromStdString(c.detail)), qPrintable(QToolTip::text()));
    }
  QToolTip::hideText();
}

void writeScript(const std::filesystem::path& file, double seconds) {
  std::ofstream out(file);
  out << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-left,0,0,0,1,0,0,0,0\n";
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double t = i / 100.0;
    out << t << ",phantom-right," << 10.0 * std::sin(1.3 * t) << "," << 6.0 * std::sin(0.7 * t) << ","
        << 8.0 * std::cos(0.9 * t) - 8.0 << ",1,0,0,0," << (t >= 1.0 ? 1 : 0) << "\n";
  }
}

// Makes `window` the active window, so that its shortcuts take keys.
bool activate(QWidget& window) {
  window.activateWindow();
  QApplication::setActiveWindow(&window);
  return QTest::qWaitForWindowActive(&window);
}

// The operator presses `key` with the focus on `focus` (a widget of the active window).
void pressKey(QWidget* focus, Qt::Key key) {
  focus->setFocus(Qt::OtherFocusReason);
  QTest::keyClick(focus, key);
}

// Pixels of `image` within `box` that are `colour` (within 8 per channel: antialiasing).
long pixelsOf(const QImage& image, const QRect& box, const QColor& colour) {
  return countPixels(image.copy(box), [&](const QColor& c) {
    return std::abs(c.red() - colour.red()) <= 8 && std::abs(c.green() - colour.green()) <= 8 &&
           std::abs(c.blue() - colour.blue()) <= 8;
  });
}

// The value axis of a chart (the one titled `title`).
QtCharts::QValueAxis* valueAxisTitled(QtCharts::QChart& chart, const QString& title) {
  for (QtCharts::QAbstractAxis* a : chart.axes())
    if (a->titleText() == title) return qobject_cast<QtCharts::QValueAxis*>(a);
  return nullptr;
}

// The box-plot chart of the hand-worked MEASURES.csv of studyRun (`values` per condition, subjects in order):
// one box per condition with the hand-worked quartiles, every subject's value as a point beside its box, the one
// outlier ringed, the value axis titled with the measure and its unit, and the Friedman line worked by hand.
void checkBoxChart(gui::BoxPlotWidget& plot, const std::vector<std::vector<double>>& values) {
  QtCharts::QBoxPlotSeries* boxes = plot.boxSeries();
  QVERIFY(boxes && plot.chart()->series().contains(boxes));
  QCOMPARE(boxes->count(), 3);
  const QStringList names{"none", "x1", "x2"};
  for (int c = 0; c < 3; ++c) QCOMPARE(boxes->boxSets()[c]->label(), names[c]);
  const QtCharts::QBoxSet& x1 = *boxes->boxSets()[1];  // 10, 12, 14, 16, 30: whiskers 10..16, box 12..16
  const double expected[] = {10.0, 12.0, 14.0, 16.0, 16.0};
  for (int k = 0; k < 5; ++k) QCOMPARE(x1.at(k), expected[k]);
  QCOMPARE(boxes->boxSets()[0]->at(QtCharts::QBoxSet::Median), 21.0);
  const QVector<QPointF> points = plot.subjectPoints()->pointsVector();
  QCOMPARE(points.size(), 15);
  for (int c = 0, i = 0; c < 3; ++c)
    for (double v : values[static_cast<std::size_t>(c)]) {
      QVERIFY(std::abs(points[i].x() - c) <= 0.2);
      QCOMPARE(points[i++].y(), v);
    }
  const QVector<QPointF> outliers = plot.outlierPoints()->pointsVector();
  QCOMPARE(outliers.size(), 1);
  QCOMPARE(outliers[0].y(), 30.0);
  QVERIFY(std::abs(outliers[0].x() - 1.0) <= 0.2);
  QtCharts::QValueAxis* axis = valueAxisTitled(*plot.chart(), "knot.completion_time_s [s]");
  QVERIFY(axis);
  QVERIFY(axis->min() <= 7.0 && axis->max() >= 30.0);
  // Ranks within subjects: none 3,3,3,3,2; x1 2,2,2,2,3; x2 1 each: sums 14, 11, 5, so chi2 = 0.2 * 342 - 60 =
  // 8.4 with 2 degrees of freedom, p = exp(-4.2).
  QVERIFY(plot.friedman().has_value());
  QVERIFY(std::abs(plot.friedman()->statistic - 8.4) < 1e-12);
  QVERIFY(std::abs(plot.friedman()->p - std::exp(-4.2)) < 1e-12);
  QVERIFY2(plot.chart()->title().contains(QString::fromUtf8("Friedman χ²(2) = 8.4, p = 0.0149956")),
           qPrintable(plot.chart()->title()));
}

// The labels of the legend's visible markers.
QStringList visibleLegend(QtCharts::QChart& chart) {
  QStringList labels;
  for (QtCharts::QLegendMarker* m : chart.legend()->markers())
    if (m->isVisible()) labels << m->label();
  return labels;
}

// Three conditions' force progressions of one task and track over normalized time, each band a different width.
std::vector<study::ForceProgression> threeProgressions() {
  std::vector<study::ForceProgression> curves;
  for (int c = 0; c < 3; ++c) {
    study::ForceProgression k;
    k.task = "knot";
    k.condition = std::vector<std::string>{"none", "x1", "x2"}[static_cast<std::size_t>(c)];
    k.track = 1;
    k.runs = 5;
    for (int i = 0; i <= 20; ++i) {
      const double u = i / 20.0, mean = 0.5 + (c + 1) * std::sin(std::acos(-1.0) * u);
      k.u.push_back(u);
      k.mean.push_back(mean);
      k.min.push_back(mean - 0.3);
      k.max.push_back(mean + 0.2 * (c + 1));
    }
    curves.push_back(k);
  }
  return curves;
}

// The points of a line series equal (t[i], y[i]).
void checkPoints(const QtCharts::QLineSeries* line, const std::vector<double>& t, const std::vector<double>& y) {
  QVERIFY(line);
  const QVector<QPointF> p = line->pointsVector();
  QCOMPARE(static_cast<std::size_t>(p.size()), t.size());
  for (int i = 0; i < p.size(); ++i) {
    QCOMPARE(p[i].x(), t[static_cast<std::size_t>(i)]);
    QCOMPARE(p[i].y(), y[static_cast<std::size_t>(i)]);
  }
}

// The operator annotates a run on the online panel's keys (operating, its window active): suture (2) for 0.5 s,
// knot (3) for 0.7 s, then none (0) for 0.3 s; `pressed_at` gets the panel's time at each key by code.
void annotateByKeys(gui::OnlinePanel& online, std::map<int, double>& pressed_at) {
  const std::tuple<Qt::Key, int, double> presses[] = {{Qt::Key_2, 2, 0.5}, {Qt::Key_3, 3, 0.7}, {Qt::Key_0, 0, 0.3}};
  for (const auto& [key, code, hold] : presses) {
    pressKey(buttonNamed(online, "stop"), key);
    QCOMPARE(online.activity(), code);
    pressed_at[code] = online.time();
    online.advance(hold);
  }
}

// The keys' annotation (annotateByKeys) is in the stored samples: each code entered once, held from its key to
// the next; code 1 never chosen.
void checkActivityMeasures(const std::vector<std::pair<std::string, double>>& measures,
                           const std::map<int, double>& pressed_at) {
  const std::map<std::string, double> by_name(measures.begin(), measures.end());
  QCOMPARE(by_name.count("activity_count_c2"), std::size_t{1});
  QCOMPARE(by_name.at("activity_count_c2"), 1.0);
  QCOMPARE(by_name.at("activity_count_c3"), 1.0);
  QVERIFY(std::abs(by_name.at("activity_time_s_c2") - (pressed_at.at(3) - pressed_at.at(2))) < 0.011);
  QVERIFY(std::abs(by_name.at("activity_time_s_c3") - (pressed_at.at(0) - pressed_at.at(3))) < 0.011);
  QCOMPARE(by_name.count("activity_count_c1"), std::size_t{0});
}

// Where `w` lies within `panel`.
QRect geometryIn(QWidget& panel, QWidget& w) { return {w.mapTo(&panel, QPoint(0, 0)), w.size()}; }

// panel_study.png is worth looking at and shows the schedule, the current run and the box plot with the boxes'
// colours.
void checkStudyScreenshot(gui::StudyPanel& study) {
  checkedScreenshot(study, "study");
  const QImage shot("panel_study.png");
  QVERIFY(study.findChild<QTableWidget*>("schedule")->isVisible());
  QVERIFY(!study.findChild<QLabel*>("current_run")->text().isEmpty());
  for (std::size_t c = 0; c < 3; ++c)
    QVERIFY(pixelsOf(shot, geometryIn(study, *study.boxPlot()), gui::chartColor(c).lighter(160)) > 100);
}

// Each of three bands, translucent (alpha 60) over the white plot area, is seen in the screenshot.
void checkBandsShown(const QImage& shot) {
  for (std::size_t c = 0; c < 3; ++c) {
    const QColor line = gui::chartColor(c);
    const auto over_white = [](int v) { return (v * 60 + 255 * 195) / 255; };
    const QColor band(over_white(line.red()), over_white(line.green()), over_white(line.blue()));
    QVERIFY2(pixelsOf(shot, shot.rect(), band) > 200, qPrintable(band.name()));
  }
}

// Curves of unequal length or with u out of order are refused; the chart keeps the curves it had.
void checkRefusedCurves(gui::ForceProgressionChart& chart, const std::vector<study::ForceProgression>& curves) {
  std::vector<study::ForceProgression> bad = curves;
  bad[1].min.pop_back();
  QVERIFY_EXCEPTION_THROWN(chart.setProgressions("bad", bad), std::invalid_argument);
  bad = curves;
  std::swap(bad[2].u[3], bad[2].u[4]);
  QVERIFY_EXCEPTION_THROWN(chart.setProgressions("bad", bad), std::invalid_argument);
  QCOMPARE(chart.curveCount(), curves.size());
  checkPoints(chart.meanLine(2), curves[2].u, curves[2].mean);
}

// A recorded run of task knot stored directly, its track 1 holding the force (fx, 0, 0) of each piece from its
// time to the next piece's.
struct ForcePiece {
  double t, fx;
};
void storeForceRun(storage::Store& store, const nlohmann::json& tags, const std::vector<ForcePiece>& pieces) {
  storage::SessionInfo info;
  info.name = "figures run";
  info.tags_json = tags.dump();
  const storage::Id id = store.startSession(info);
  std::vector<storage::SampleRow> rows;
  for (const ForcePiece& p : pieces) {
    storage::SampleRow r;
    r.track = 1;
    r.seq = static_cast<std::int64_t>(rows.size());
    r.t = p.t;
    r.force[0] = p.fx;
    rows.push_back(r);
  }
  store.insertSamples(id, rows.data(), rows.size());
}

nlohmann::json knotTags(const std::string& subject, const std::string& condition, const std::string& task = "knot") {
  return {{"study", "figures"}, {"subject", subject}, {"condition", condition}, {"task", task}};
}

// Under none: s1 2 N throughout, s2 1 N for the first half of its run, then 3 N; under x1: s3 4 N, s4 3 N; under
// x2: s5 0.5 N, s6 1.5 N. Not the table's: another task, an untagged session.
void storeFigureRuns(storage::Store& store) {
  storeForceRun(store, knotTags("s1", "none"), {{10, 2}, {12, 2}, {14, 2}});
  storeForceRun(store, knotTags("s2", "none"), {{0, 1}, {1, 3}, {2, 3}});
  storeForceRun(store, knotTags("s3", "x1"), {{0, 4}, {3, 4}});
  storeForceRun(store, knotTags("s4", "x1"), {{0, 3}, {2, 3}});
  storeForceRun(store, knotTags("s5", "x2"), {{0, 0.5}, {1, 0.5}});
  storeForceRun(store, knotTags("s6", "x2"), {{0, 1.5}, {5, 1.5}});
  storeForceRun(store, knotTags("s1", "none", "stenosis"), {{0, 50}, {1, 50}});
  storeForceRun(store, nlohmann::json::object(), {{0, 50}, {1, 50}});
}

// A study of six subjects, task knot, conditions none, x1, x2, with `groups` (a JSON member) or without.
std::filesystem::path figuresStudy(const std::string& name, const std::string& groups) {
  const auto file = temp(name);
  std::ofstream(file) << R"({"schema": "aramis.study/1", "name": "figures", "tasks": ["knot"],
    "subjects": {"count": 6, "prefix": "s"}, "conditions": [{"name": "none"}, {"name": "x1"}, {"name": "x2"}])"
                      << groups << "}";
  return file;
}

// knot.completion_time_s of s1 .. s6 under none, x1, x2, and a measure that is not a completion time.
study::MeasureTable figuresTable() {
  study::MeasureTable t;
  t.conditions = {"none", "x1", "x2"};
  const std::vector<std::string> subjects{"s1", "s2", "s3", "s4", "s5", "s6"};
  t.measures.push_back({"knot.completion_time_s",
                        subjects,
                        {{30, 20, 18}, {12, 10, 9}, {34, 25, 21}, {14, 11, 8}, {40, 28, 19}, {11, 9, 10}}});
  t.measures.push_back(
      {"knot.peak_force_n_t1", subjects, {{2, 3, 4}, {1, 2, 3}, {2, 2, 2}, {3, 3, 3}, {1, 1, 1}, {2, 4, 6}}});
  return t;
}

// The force chart draws study::forceProgressions of the same store and table, curve for curve and point for
// point; the hand-worked values of condition none (s1 2 N; s2 1 N, then 3 N): 1.5 N before half time, 2.5 N after.
void checkForceFigure(gui::StudyFigures& figures, storage::Store& store, const study::MeasureTable& table) {
  const std::vector<study::ForceProgression> p = study::forceProgressions(store, table);
  QCOMPARE(p.size(), std::size_t{3});
  QCOMPARE(figures.tasks(), std::vector<std::string>{"knot"});
  gui::ForceProgressionChart& chart = *figures.forceChart();
  QCOMPARE(chart.curveCount(), p.size());
  for (std::size_t c = 0; c < p.size(); ++c) {
    checkPoints(chart.meanLine(c), p[c].u, p[c].mean);
    checkPoints(chart.band(c)->upperSeries(), p[c].u, p[c].max);
    checkPoints(chart.band(c)->lowerSeries(), p[c].u, p[c].min);
    QCOMPARE(chart.meanLine(c)->name(), QString::fromStdString(p[c].condition));
  }
  const QVector<QPointF> none = chart.meanLine(0)->pointsVector();
  QCOMPARE(none.front().y(), 1.5);
  QCOMPARE(none.back().y(), 2.5);
  QCOMPARE(chart.band(0)->upperSeries()->pointsVector().back().y(), 3.0);
  QTRY_COMPARE(visibleLegend(*chart.chart()), (QStringList{"none", "x1", "x2"}));
}

// The group chart's boxes are the study layer's: study::groupCells of the completion time and the study's groups,
// study::boxStats of each; a series per group named in the legend.
void checkGroupFigure(gui::GroupBoxChart& chart, const study::MeasureTable& table, const study::StudyDesign& design) {
  const std::vector<study::GroupCell> cells = study::groupCells({&table.measures[0], table.conditions, design.groups});
  QCOMPARE(chart.groupCount(), std::size_t{2});
  QCOMPARE(chart.cells().size(), cells.size());
  for (std::size_t g = 0; g < 2; ++g) {
    QtCharts::QBoxPlotSeries* series = chart.groupSeries(g);
    QCOMPARE(series->name(), QString::fromStdString(design.groups[g].name));
    QCOMPARE(series->count(), 3);
    for (std::size_t j = 0; j < 3; ++j) {
      const study::BoxStats b = study::boxStats(cells[g * 3 + j].values);
      const QtCharts::QBoxSet& set = *series->boxSets()[static_cast<int>(j)];
      QCOMPARE(set.label(), QString::fromStdString(table.conditions[j]));
      const double expected[] = {b.whisker_lo, b.q1, b.median, b.q3, b.whisker_hi};
      for (int k = 0; k < 5; ++k) QCOMPARE(set.at(k), expected[k]);
    }
  }
  QCOMPARE(chart.groupSeries(0)->boxSets()[0]->at(QtCharts::QBoxSet::Median), 34.0);  // novice none: 30, 34, 40
  QCOMPARE(chart.groupSeries(1)->boxSets()[2]->at(QtCharts::QBoxSet::Median), 9.0);   // expert x2: 9, 8, 10
  QTRY_COMPARE(visibleLegend(*chart.chart()), (QStringList{"novice", "expert"}));
}

// Each tab of the figures in a screenshot worth looking at (panel_study_TAB.png), its chart's colours in it.
void checkFigureScreenshots(gui::StudyPanel& study) {
  gui::StudyFigures& figures = *study.figures();
  figures.setCurrentIndex(0);
  checkedScreenshot(study, "study_boxes");
  figures.setCurrentIndex(1);
  checkedScreenshot(study, "study_forces");
  checkBandsShown(QImage("panel_study_forces.png"));
  figures.setCurrentIndex(2);
  checkedScreenshot(study, "study_groups");
  const QImage shot("panel_study_groups.png");
  for (std::size_t g = 0; g < 2; ++g)
    QVERIFY(pixelsOf(shot, geometryIn(study, *figures.groupChart()), gui::chartColor(g).lighter(160)) > 100);
}
}  // namespace

class PanelsTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() { SoDB::init(); }

  // Key-frames added through the buttons, with the pose of the 3D view's tip, reach the preview: the overlay
  // line has one vertex per checked sample, the robots are driven to the first key-frame, and the speed
  // profile stays under the tip limit the plot shows.
  void keyframesAddAndPreview() {
    Fixture f;
    KeyFrameEditor editor(f.context());
    editor.resize(900, 700);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    test::Random rnd(101);
    for (int round = 0; round < 3; ++round) {
      const model::Track& track = f.setup.tracks.at(static_cast<std::size_t>(round) % f.setup.tracks.size());
      if (!track.instrument.has_wrist) continue;
      const trajectory::KeyFramePlan plan = roundTimes(test::reachablePlan(
          rnd, track, test::homeTip(track), 4, trajectory::Interpolation::Spline, trajectory::Mode::NonStop));
      for (const model::Track& t : f.setup.tracks) editor.setIncluded(t.id, t.id == track.id);
      editor.deleteKeyFrame({track.id, 0});
      while (!editor.plans().at(track.id).keyframes.empty()) editor.deleteKeyFrame({track.id, 0});
      addThroughUi(editor, f, plan);
      const trajectory::KeyFramePlan& got = editor.plans().at(track.id);
      QCOMPARE(got.keyframes.size(), plan.keyframes.size());
      for (std::size_t i = 0; i < got.keyframes.size(); ++i) {
        QCOMPARE(got.keyframes[i].t, plan.keyframes[i].t);
        QVERIFY((got.keyframes[i].pose.position_mm - plan.keyframes[i].pose.position_mm).norm() < 1e-9);
      }
      // Only the included robot is in the program, though other tracks kept their key-frames.
      QCOMPARE(editor.program().plans.size(), std::size_t{1});
      QCOMPARE(editor.program().plans[0].track, track.id);
      f.show_calls = 0;
      QTest::mouseClick(buttonNamed(editor, "preview"), Qt::LeftButton);
      QVERIFY2(editor.lastCheck() && editor.lastCheck()->ok(), qPrintable(editor.message()));
      QVERIFY(editor.message().startsWith("ok"));
      const trajectory::PlanCheck& check = *editor.lastCheck();
      QCOMPARE(editor.overlay().vertexCount(), check.times.size());
      QCOMPARE(editor.overlay().markerCount(), plan.keyframes.size());
      QVERIFY(f.overlay->getNumChildren() > 0);
      QVERIFY(f.show_calls >= f.setup.tracks.size());
      // The shown joints put the tip on the first key-frame (forward kinematics, independent of the planner).
      const kinematics::Vector3 tip = track.kinematics().tipPose(f.shown.at(track.id)).translation();
      QVERIFY2((tip - plan.keyframes.front().pose.position_mm).norm() < 0.5,
               qPrintable(QString::number((tip - plan.keyframes.front().pose.position_mm).norm())));
      // Speed profile: one series, its peak within the limit it is drawn against.
      const gui::PlotWidget* plot = editor.speedPlot();
      QCOMPARE(plot->series().size(), std::size_t{1});
      QCOMPARE(plot->series()[0].x.size(), check.times.size());
      const double peak = *std::max_element(plot->series()[0].y.begin(), plot->series()[0].y.end());
      QVERIFY(peak > 0.0);
      QVERIFY(peak <= plot->limits().at(0).y);
    }
    screenshot(editor, "keyframes");
    // Play walks the robots along the preview.
    const std::size_t before = f.show_calls;
    editor.play();
    QVERIFY(editor.playing());
    QTRY_VERIFY_WITH_TIMEOUT(f.show_calls > before + 5 * f.setup.tracks.size(), 5000);
  }

  // A plan whose key-frames are far apart in little time is refused with the checker's speed-limit message,
  // which names the segment.
  void keyframesTooFast() {
    Fixture f;
    KeyFrameEditor editor(f.context());
    editor.resize(900, 700);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    test::Random rnd(202);
    const model::Track& track = f.setup.tracks.front();
    for (const model::Track& t : f.setup.tracks) editor.setIncluded(t.id, t.id == track.id);
    trajectory::KeyFramePlan plan = roundTimes(test::reachablePlan(
        rnd, track, test::homeTip(track), 3, trajectory::Interpolation::Linear, trajectory::Mode::Stop, 12.0));
    plan.keyframes[1].t = plan.keyframes[0].t + 0.05;  // ~12 mm in 50 ms, ramped: beyond 150 mm/s
    plan.keyframes[1].pose.position_mm = plan.keyframes[0].pose.position_mm + kinematics::Vector3(12.0, 0.0, 0.0);
    plan.keyframes[1].pose.orientation = plan.keyframes[0].pose.orientation;
    addThroughUi(editor, f, plan);
    QTest::mouseClick(buttonNamed(editor, "preview"), Qt::LeftButton);
    QVERIFY(editor.lastCheck().has_value());
    QVERIFY(!editor.lastCheck()->ok());
    // The message is what an independent checker says about the same program.
    trajectory::PlanChecker reference(f.setup, trajectory::PlanningConfig::loadNamed("default"));
    const trajectory::PlanCheck ref = reference.check(editor.program());
    QVERIFY(!ref.ok());
    QStringList lines;
    for (const std::string& p : ref.problems()) lines << QString::fromStdString(p);
    QCOMPARE(editor.message(), lines.join('\n'));
    QVERIFY(ref.segments.at(0).problem() == trajectory::Problem::TooFast);
    QVERIFY(editor.message().contains("segment 0..1"));
    QVERIFY(editor.message().contains("% of its limit"));
    QVERIFY(editor.findChild<QLabel*>("check_message")->isVisible());
    screenshot(editor, "keyframes_too_fast");
  }

  // Dragging a marker on the timeline moves its key-frame (kept between its neighbours); interpolation and
  // mode, save and load of a format-5 file, saving to the store and inserting a stored part.
  void keyframesDragSaveLoadInsert() {
    Fixture f;
    KeyFrameEditor editor(f.context());
    editor.resize(900, 700);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    test::Random rnd(303);
    const model::Track& track = f.setup.tracks.front();
    const trajectory::KeyFramePlan plan = roundTimes(test::reachablePlan(
        rnd, track, test::homeTip(track), 4, trajectory::Interpolation::Spline, trajectory::Mode::NonStop));
    addThroughUi(editor, f, plan);
    gui::KeyFrameTimeline* timeline = editor.timeline();
    for (int k = 0; k < 10; ++k) {
      const std::size_t index = 1 + static_cast<std::size_t>(rnd.uniform(0.0, 1.999));
      const QPoint from = timeline->markerPosition({track.id, index});
      const QPoint to = from + QPoint(static_cast<int>(rnd.uniform(-200.0, 200.0)), 0);
      const std::vector<trajectory::KeyFrame> before = editor.plans().at(track.id).keyframes;
      QTest::mousePress(timeline, Qt::LeftButton, {}, from);
      QTest::mouseMove(timeline, to);
      QTest::mouseRelease(timeline, Qt::LeftButton, {}, to);
      const std::vector<trajectory::KeyFrame>& after = editor.plans().at(track.id).keyframes;
      QCOMPARE(after.size(), before.size());
      QVERIFY(editor.timeline()->selection() == (KeyFrameRef{track.id, index}));
      for (std::size_t i = 0; i + 1 < after.size(); ++i) QVERIFY(after[i + 1].t - after[i].t >= 0.01 - 1e-9);
      for (std::size_t i = 0; i < after.size(); ++i)
        if (i != index) QCOMPARE(after[i].t, before[i].t);
      // Moved towards the mouse: the new time is where the mouse is, unless a neighbour stops it.
      const double wanted = timeline->timeAt(to.x());
      const double lo = before[index - 1].t + 0.01, hi = before[index + 1].t - 0.01;
      QVERIFY(std::abs(after[index].t - std::clamp(wanted, lo, hi)) < 0.02);
    }
    editor.setInterpolation(trajectory::Interpolation::Linear);
    editor.setMode(trajectory::Mode::Stop);
    const auto file = temp("kf.json");
    editor.save(file);
    const trajectory::KeyFrameProgram saved = trajectory::loadKeyFrames(file);
    QCOMPARE(saved.plans.size(), std::size_t{1});
    QVERIFY(saved.plans[0].interpolation == trajectory::Interpolation::Linear);
    QVERIFY(saved.plans[0].mode == trajectory::Mode::Stop);
    Fixture g;
    KeyFrameEditor other(g.context());
    other.load(file);
    const trajectory::KeyFramePlan& loaded = other.plans().at(track.id);
    QCOMPARE(loaded.keyframes.size(), editor.plans().at(track.id).keyframes.size());
    for (std::size_t i = 0; i < loaded.keyframes.size(); ++i) {
      QVERIFY(std::abs(loaded.keyframes[i].t - editor.plans().at(track.id).keyframes[i].t) < 1e-6);
      QVERIFY(
          (loaded.keyframes[i].pose.position_mm - editor.plans().at(track.id).keyframes[i].pose.position_mm).norm() <
          1e-4);
    }
    std::filesystem::remove(file);
    // Store and insert: the stored plan's middle part goes into the plan at its end.
    const storage::Id id = editor.saveToStore("part");
    const trajectory::KeyFramePlan into = editor.plans().at(track.id);
    const double from_s = into.keyframes[1].t, to_s = into.keyframes[2].t, at_s = into.keyframes.back().t + 1.0;
    editor.insertFromStore(id, from_s, to_s, at_s, 1.0);
    const trajectory::KeyFramePlan expect = trajectory::insertPart(into, into, from_s, to_s, at_s, 1.0);
    QCOMPARE(editor.plans().at(track.id).keyframes.size(), expect.keyframes.size());
    QCOMPARE(editor.plans().at(track.id).keyframes.size(), into.keyframes.size() + 2);
    screenshot(editor, "keyframes_timeline");
  }

  // Get Primitives on a synthesized demonstration selected in the table: learned off the GUI thread, the
  // primitives appear in the table with ends inside the generator's ground-truth windows, the demonstration
  // lands in the knowledge base; selecting primitives highlights them, hints show the events.
  void learnFromTable() {
    Fixture f;
    skill::SynthDemo demo;
    const storage::Id id = storeDemo(*f.store, 7, &demo);
    gui::LearningPanel panel(f.context());
    panel.resize(800, 800);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QCOMPARE(panel.trajectoryTable()->rowCount(), 1);
    QTest::mouseClick(panel.trajectoryTable()->viewport(), Qt::LeftButton, {},
                      panel.trajectoryTable()->visualItemRect(panel.trajectoryTable()->item(0, 1)).center());
    QCOMPARE(panel.selectedTrajectories(), std::vector<storage::Id>{id});
    // The spline of every track follows the recorded tip path (within the tremor and the low-pass).
    const std::size_t line_vertices = panel.overlay().vertexCount();
    const std::vector<gui::OverlayLine>& lines = panel.overlay().lines();
    QCOMPARE(lines.size(), demo.recording.tracks.size());
    std::size_t line = 0;
    double worst = 0.0;
    for (const auto& [track, samples] : demo.recording.tracks) {
      QVERIFY(lines[line].points.size() > 100);
      for (std::size_t v = 0; v < lines[line].points.size(); v += 7) {
        double nearest = 1e300;
        for (const io::TrajectorySample& s : samples)
          nearest = std::min(nearest, (s.position - lines[line].points[v]).norm());
        worst = std::max(worst, nearest);
      }
      ++line;
    }
    QVERIFY2(worst < 3.0, qPrintable(QString::number(worst)));
    QTest::mouseClick(buttonNamed(panel, "get_primitives"), Qt::LeftButton);
    QVERIFY(panel.learning());
    QTRY_VERIFY_WITH_TIMEOUT(!panel.learning(), 120000);
    const gui::LearnResult& r = panel.results().at(id);
    QVERIFY2(r.outcome.accepted, r.outcome.reason.c_str());
    QVERIFY(r.demonstration.has_value());
    const std::size_t n = r.outcome.decomposition.primitives.size();
    QCOMPARE(static_cast<std::size_t>(panel.primitiveTable()->rowCount()), n);
    // Every learned tasklet's end in its true window (demo_synth ground truth).
    for (const skill::TruthWindow& w : demo.truth) {
      bool found = false;
      for (int row = 0; row < panel.primitiveTable()->rowCount(); ++row)
        if (panel.primitiveTable()->item(row, 1)->text().toStdString() == w.id.str()) {
          const double t1 = panel.primitiveTable()->item(row, 4)->text().toDouble();
          QVERIFY2(t1 >= w.lo - 0.01 && t1 <= w.hi + 0.01, qPrintable(QString::fromStdString(w.id.str())));
          found = true;
        }
      QVERIFY2(found, w.id.str().c_str());
    }
    // The knowledge base holds the demonstration against the stored trajectory (not a copy of it).
    const std::vector<storage::DemonstrationRecord> kb = f.store->loadKnowledge(panel.task().name);
    QCOMPARE(kb.size(), std::size_t{1});
    QCOMPARE(kb[0].trajectory_id, id);
    QCOMPARE(kb[0].primitives.size(), n);
    QCOMPARE(f.store->listTrajectories().size(), std::size_t{1});
    // Multi-selection highlights the selected primitives' stretch of the path.
    panel.selectPrimitives({0, 2});
    QCOMPARE(panel.primitiveTable()->selectionModel()->selectedRows().size(), 2);
    QVERIFY(panel.overlay().vertexCount() > line_vertices);
    panel.displayHints(true);
    QVERIFY(panel.overlay().markerCount() > 0);
    QVERIFY(!panel.hintsText().isEmpty());
    screenshot(panel, "learning");
    // Replay drives the robots.
    f.show_calls = 0;
    panel.replay();
    QTRY_VERIFY_WITH_TIMEOUT(f.show_calls > 10, 5000);
    panel.stopReplay();
  }

  // The time line shows why: an accepted and a rejected synthesized demonstration (the left gripper never closes
  // on the thread, 2.3) learned together; whichever is selected, the time line holds the learner's outcome
  // (checkTimeline), the rejected one still shows its events and candidates, its stop mark is at the trace's
  // stopped_at (a tasklet the generator says the reason must name) with the reason under the time line.
  // Screenshots panel_learning_timeline_{accepted,rejected}.png.
  void learnTimeline() {
    Fixture f;
    skill::SynthDemo good;
    const storage::Id good_id = storeDemo(*f.store, 7, &good);
    skill::SynthOptions faulty;
    faulty.seed = 8;
    faulty.missing_grasp = true;
    const skill::SynthDemo bad = skill::synthesizeKnotDemo(faulty);
    QVERIFY(!bad.valid);
    const storage::Id bad_id = f.store->importTrajectory("synth-missing-grasp", bad.recording);
    gui::LearningPanel panel(f.context());
    panel.resize(900, 1000);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.selectTrajectories({good_id});
    QVERIFY(!panel.timeline()->model().learned);  // not learned yet: the lanes, empty
    QVERIFY(!panel.timeline()->model().lanes.empty());
    QCOMPARE(panel.timeline()->model().eventCount(), std::size_t{0});
    panel.selectTrajectories({good_id, bad_id});
    QTest::mouseClick(buttonNamed(panel, "get_primitives"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!panel.learning(), 120000);
    QCOMPARE(panel.results().size(), std::size_t{2});

    panel.selectTrajectories({good_id});
    const skill::LearnOutcome& accepted = panel.results().at(good_id).outcome;
    QVERIFY2(accepted.accepted, accepted.reason.c_str());
    checkTimeline(panel, accepted);
    if (QTest::currentTestFailed()) return;
    QVERIFY(!panel.timeline()->model().stop);
    QVERIFY(panel.whyText().startsWith("accepted"));
    checkedScreenshot(panel, "learning_timeline_accepted");
    QVERIFY(countPixels(lanesImage(*panel.timeline()), isPassedGreen) > 50);
    QCOMPARE(countPixels(lanesImage(*panel.timeline()), isStopRed), 0L);

    panel.selectTrajectories({bad_id});
    const skill::LearnOutcome& rejected = panel.results().at(bad_id).outcome;
    QVERIFY(!rejected.accepted);
    checkTimeline(panel, rejected);
    if (QTest::currentTestFailed()) return;
    const gui::TimelineModel& m = panel.timeline()->model();
    const skill::SearchTrace& trace = rejected.decomposition.trace;
    QVERIFY(m.stop.has_value());
    QVERIFY(m.stop->id == trace.stopped_at);
    QCOMPARE(m.stop->t, trace.stopped_from_t);
    QVERIFY2(std::find(bad.expect_reason.begin(), bad.expect_reason.end(), m.stop->id.str()) != bad.expect_reason.end(),
             m.stop->id.str().c_str());
    QVERIFY(panel.whyText().contains(QString::fromStdString(rejected.reason)));
    const QPoint stop(panel.timeline()->xOf(m.stop->t), panel.timeline()->rowY(m.stop->id));
    QVERIFY(panel.timeline()->explain(stop).contains("search stopped at " + QString::fromStdString(m.stop->id.str())));
    checkedScreenshot(panel, "learning_timeline_rejected");
    QVERIFY(countPixels(lanesImage(*panel.timeline()), isStopRed) > 30);
  }

  // A demonstration refused before decomposition (a learned track missing): the time line still has the task's
  // lanes, learned but without events, candidates or a stop mark, and the text under it says so.
  void timelinePrepareRefused() {
    Fixture f;
    skill::SynthDemo demo = skill::synthesizeKnotDemo({});
    demo.recording.tracks.erase(2);
    const storage::Id id = f.store->importTrajectory("synth-no-left", demo.recording);
    gui::LearningPanel panel(f.context());
    panel.show();
    panel.selectTrajectories({id});
    QVERIFY(panel.getPrimitives());
    QTRY_VERIFY_WITH_TIMEOUT(!panel.learning(), 120000);
    const skill::LearnOutcome& o = panel.results().at(id).outcome;
    QVERIFY(!o.accepted && !o.prepared_ok);
    const gui::TimelineModel& m = panel.timeline()->model();
    QVERIFY(m.learned && !m.accepted && !m.stop);
    QCOMPARE(m.lanes.size(), std::size_t{2});
    for (const gui::TimelineLane& lane : m.lanes) QVERIFY(!lane.span);
    QCOMPARE(m.eventCount(), std::size_t{0});
    QCOMPARE(m.candidateCount(), std::size_t{0});
    QVERIFY(panel.whyText().startsWith("rejected before decomposition"));
    QVERIFY(panel.whyText().contains(QString::fromStdString(o.reason)));
  }

  // Over-detected events stay readable: a learned outcome with 40 more failed candidates per tasklet and a
  // cluster every 0.25 s keeps the time line's height (a row per tasklet, whatever the count), and every
  // candidate is still explained at its mark. Screenshot panel_timeline_crowded.png.
  void timelineCrowded() {
    Fixture f;
    skill::SynthDemo demo;
    const storage::Id id = storeDemo(*f.store, 7, &demo);
    const skill::Task task = skill::loadTaskNamed("knot-tying");
    skill::LearnOutcome o = skill::learnDemonstration(task, f.store->loadTrajectory(id));
    QVERIFY2(o.accepted, o.reason.c_str());
    gui::DecompositionTimeline timeline;
    timeline.resize(900, 300);
    timeline.setModel(gui::timelineModel(task, &o, 0.0, 1.0));
    const int height = timeline.minimumHeight();
    for (skill::TaskletTrace& t : o.decomposition.trace.tasklets) {
      const skill::TrackSpan span = o.prepared.spans.at(t.id.track);
      for (int i = 0; i < 40; ++i)
        t.candidates.push_back({span.t0 + (span.t1 - span.t0) * (i + 0.5) / 40.0, skill::EventType::kCluster, false,
                                0.0, "crowd " + std::to_string(i) + " of " + t.id.str()});
    }
    for (auto& [track, events] : o.prepared.events)
      for (double t = o.prepared.spans.at(track).t0; t < o.prepared.spans.at(track).t1; t += 0.25)
        events.push_back({skill::EventType::kCluster, t, t + 0.05, 0.0});
    timeline.setModel(gui::timelineModel(task, &o, 0.0, 1.0));
    QCOMPARE(timeline.minimumHeight(), height);
    timeline.resize(900, height);
    timeline.show();
    QVERIFY(QTest::qWaitForWindowExposed(&timeline));
    std::size_t crowd = 0;
    for (const gui::TimelineLane& lane : timeline.model().lanes)
      for (const gui::TimelineRow& row : lane.rows)
        for (const gui::TimelineCandidate& c : row.candidates) {
          if (c.detail.rfind("crowd ", 0) != 0) continue;
          ++crowd;
          const QString text = timeline.explain({timeline.xOf(c.t), timeline.rowY(row.id)});
          QVERIFY2(text.contains(QString::fromStdString(c.detail)), qPrintable(text));
        }
    QCOMPARE(crowd, 40 * o.decomposition.trace.tasklets.size());
    checkedScreenshot(timeline, "timeline_crowded");
  }

  // Learning several demonstrations can be cancelled: the task stops at its next step and reports it.
  void learnCancel() {
    Fixture f;
    skill::SynthDemo demo;
    std::vector<storage::Id> ids;
    for (std::uint64_t s = 11; s < 15; ++s) ids.push_back(storeDemo(*f.store, s, &demo));
    gui::LearningPanel panel(f.context());
    panel.show();
    panel.selectTrajectories(ids);
    gui::BackgroundTask* job = panel.getPrimitives();
    QVERIFY(job);
    job->cancel();
    QTRY_VERIFY_WITH_TIMEOUT(!panel.learning(), 120000);
    QVERIFY(panel.results().size() < ids.size());
  }

  // A task built by dragging tasklets from the palette onto two tracks (a real drop event on each track's
  // list), reordered by a drop within a track, with ends, a sync partner and a relation: saved, then read back
  // by skill::loadTask with the same structure.
  void taskByDragAndDrop() {
    gui::TaskEditor editor;
    editor.resize(1100, 650);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    editor.setName("gui-task");
    QListWidget* right = editor.addTrack(1, "right", true, 1);
    QListWidget* left = editor.addTrack(2, "left", true, 0);
    QListWidget* palette = editor.palette();
    const auto drop = [&](QListWidget* target, const QString& type) {
      QListWidgetItem* source = palette->findItems(type, Qt::MatchExactly).at(0);
      const QModelIndex index = palette->model()->index(palette->row(source), 0);
      std::unique_ptr<QMimeData> mime(palette->model()->mimeData({index}));
      const QPoint at = target->viewport()->rect().bottomRight() - QPoint(4, 4);
      QDragEnterEvent enter(at, Qt::CopyAction, mime.get(), Qt::LeftButton, {});
      QApplication::sendEvent(target->viewport(), &enter);
      QDragMoveEvent move(at, Qt::CopyAction, mime.get(), Qt::LeftButton, {});
      QApplication::sendEvent(target->viewport(), &move);
      QDropEvent dropped(at, Qt::CopyAction, mime.get(), Qt::LeftButton, {});
      QApplication::sendEvent(target->viewport(), &dropped);
      QVERIFY(dropped.isAccepted());
      QCoreApplication::processEvents();
    };
    for (const char* t : {"linear", "2d", "linear"}) drop(right, t);
    for (const char* t : {"linear", "sync"}) drop(left, t);
    QCOMPARE(right->count(), 3);
    QCOMPARE(left->count(), 2);
    QCOMPARE(palette->count(), 5);  // the palette copies, it is not emptied
    QVERIFY(editor.tasklet("1.2") && editor.tasklet("2.2"));
    QCOMPARE(editor.tasklet("1.2")->data(gui::kTypeRole).toString(), QString("2d"));
    editor.setEnd(editor.tasklet("1.2"), "turning_point");
    editor.setEnd(editor.tasklet("1.3"), "recording_end");
    editor.setPartner(editor.tasklet("2.2"), editor.tasklet("1.2"));
    editor.setEnd(editor.tasklet("2.2"), "synced", editor.tasklet("1.2"));
    editor.setEnd(editor.tasklet("2.1"), "grip_close");
    editor.addRelation(editor.tasklet("2.1"), "<", editor.tasklet("1.2"));
    const auto file = temp("task.json");
    editor.save(file);
    const skill::Task task = skill::loadTask(file);
    QCOMPARE(task.name, std::string("gui-task"));
    QCOMPARE(task.tracks.size(), std::size_t{2});
    QCOMPARE(task.tracks[0].initial_grip, 1);
    QCOMPARE(task.tracks[0].tasklets.size(), std::size_t{3});
    QVERIFY(task.tracks[0].tasklets[1].type == skill::TaskletType::k2d);
    QVERIFY(task.tracks[0].tasklets[1].end == skill::EventType::kTurningPoint);
    const skill::TaskletDef& sync = task.tracks[1].tasklets[1];
    QVERIFY(sync.type == skill::TaskletType::kSync);
    QVERIFY(sync.partner && sync.partner->str() == "1.2");
    QVERIFY(sync.end == skill::EventType::kSynced && sync.end_ref->str() == "1.2");
    QCOMPARE(task.relations.size(), std::size_t{1});
    QCOMPARE(task.relations[0].str(), std::string("2.1 < 1.2"));
    screenshot(editor, "task_editor");
    // A refused task writes nothing: a relation within one track.
    const auto refused = temp("refused.json");
    editor.addRelation(editor.tasklet("1.1"), "<", editor.tasklet("1.3"));
    QVERIFY_EXCEPTION_THROWN(editor.save(refused), model::ConfigError);
    QVERIFY(!std::filesystem::exists(refused));
    std::filesystem::remove(file);
  }

  // The shipped knot-tying task through the editor and back: the same task.
  void taskRoundTrip() {
    gui::TaskEditor editor;
    const skill::Task original = skill::loadTaskNamed("knot-tying");
    editor.setTask(original);
    const auto file = temp("knot.json");
    editor.save(file);
    const skill::Task back = skill::loadTask(file);
    std::filesystem::remove(file);
    QCOMPARE(back.name, original.name);
    QCOMPARE(back.tracks.size(), original.tracks.size());
    for (std::size_t i = 0; i < back.tracks.size(); ++i) {
      const skill::TrackDef &a = back.tracks[i], &b = original.tracks[i];
      QCOMPARE(a.id, b.id);
      QCOMPARE(a.name, b.name);
      QCOMPARE(a.learned, b.learned);
      QCOMPARE(a.initial_grip, b.initial_grip);
      QCOMPARE(a.tasklets.size(), b.tasklets.size());
      for (std::size_t k = 0; k < a.tasklets.size(); ++k) {
        const skill::TaskletDef &x = a.tasklets[k], &y = b.tasklets[k];
        QVERIFY(x.id == y.id && x.type == y.type && x.end == y.end && x.end_ref == y.end_ref && x.partner == y.partner);
        QCOMPARE(x.min_duration_s, y.min_duration_s);
        QCOMPARE(x.min_loops, y.min_loops);
        QCOMPARE(x.loops_around, y.loops_around);
        QCOMPARE(x.stop_force_n, y.stop_force_n);
        QCOMPARE(x.doc, y.doc);
      }
    }
    QCOMPARE(back.relations.size(), original.relations.size());
    for (std::size_t i = 0; i < back.relations.size(); ++i)
      QCOMPARE(back.relations[i].str(), original.relations[i].str());
    QCOMPARE(back.thresholds.cluster_radius_mm, original.thresholds.cluster_radius_mm);
    QCOMPARE(back.thresholds.resample_points, original.thresholds.resample_points);
  }

  // A scripted session through the online panel: Start moves in and connects, the right tip follows the
  // stylus, force feedback switches while running, the measured forces are plotted and recorded, Stop
  // retracts, and the run is stored under the data-set name.
  void onlineRun() {
    Fixture f;
    gui::OnlinePanel panel(f.context());
    panel.resize(700, 700);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    const auto script = temp("console.csv");
    writeScript(script, 4.0);
    panel.setScript(script);
    panel.setForceProfile("sine:1.5,0.5");
    teleop::ProgramOptions o = panel.options();
    o.measure_forces = true;
    o.force_feedback = false;
    o.write_data = true;
    o.data_set = "gui-online";
    panel.setOptions(o);
    QTest::mouseClick(buttonNamed(panel, "start"), Qt::LeftButton);
    QVERIFY(panel.running());
    panel.advance(panel.program().move_in_s + 0.5);
    QVERIFY2(panel.phase() == teleop::SessionPhase::Operating, teleop::toString(panel.phase()));
    panel.advance(1.0);
    panel.setForceFeedback(true);  // while running
    QVERIFY(panel.findChild<QCheckBox*>("force_feedback")->isChecked());
    panel.setActivity(2);
    panel.advance(2.0);
    QTest::mouseClick(buttonNamed(panel, "stop"), Qt::LeftButton);
    panel.advance(panel.program().move_in_s + 1.0);
    QVERIFY(!panel.running());
    QVERIFY(f.show_calls > 0);
    // The run: the right tip moved, the recorded forces are the profile's at those times.
    const io::Recording& run = panel.run();
    QVERIFY(run.tracks.count(1));
    const auto& right = run.tracks.at(1);
    QVERIFY(right.size() > 200);
    double travel = 0.0;
    for (std::size_t i = 1; i < right.size(); ++i) travel += (right[i].position - right[i - 1].position).norm();
    QVERIFY(travel > 2.0);
    const sim::ForceProfile profile = sim::ForceProfile::parse("sine:1.5,0.5");
    for (const auto& s : right) {
      const std::array<double, 3> fp = profile.at(s.t, 1);
      QVERIFY((s.force - kinematics::Vector3(fp[0], fp[1], fp[2])).norm() < 1e-9);
    }
    QVERIFY(panel.storedRun().has_value());
    const io::Recording stored = f.store->loadTrajectory(*panel.storedRun());
    QCOMPARE(stored.rowCount(), run.rowCount());
    // The force progression plot: the instruments' measured forces and the masters' fed-back ones.
    const auto& series = panel.forcePlot()->series();
    QVERIFY(series.size() >= f.setup.tracks.size());
    QVERIFY(series[0].x.size() > 100);
    QVERIFY(*std::max_element(series[0].y.begin(), series[0].y.end()) > 0.5);
    screenshot(panel, "online");
    std::filesystem::remove(script);
  }

  // The study panel walks through the shipped force-feedback study (6 subjects x 2 tasks x 3 levels): the
  // schedule holds every subject, task and condition once; the current run is prepared on a real online panel
  // (the condition's feedback level and amplification reach its options), played there, stored and tagged with
  // the run, and the next run becomes current; a MEASURES.csv is shown as box plots whose numbers follow the
  // quartile definition (worked by hand below). Screenshot: panel_study.png.
  void studyRun() {
    Fixture f;
    gui::OnlinePanel online(f.context());
    gui::StudyPanel study(f.context(),
                          [&online](const teleop::Program& p, const std::string& data_set, gui::RunStored on_stored) {
                            online.prepareRun(p, data_set, std::move(on_stored));
                          });
    study.resize(640, 820);
    study.show();
    QVERIFY(QTest::qWaitForWindowExposed(&study));
    study.loadStudy(model::resolveModel("studies", "force-feedback"), 7);
    QCOMPARE(study.runs().size(), std::size_t{36});
    std::set<std::string> cells;
    for (const study::ScheduledRun& r : study.runs()) cells.insert(r.subject + "/" + r.task + "/" + r.condition);
    QCOMPARE(cells.size(), std::size_t{36});
    QCOMPARE(study.findChild<QTableWidget*>("schedule")->rowCount(), 36);
    const study::ScheduledRun first = study.runs()[0], second = study.runs()[1];
    const auto script = temp("study_console.csv");
    writeScript(script, 3.0);
    online.setScript(script);
    QTest::mouseClick(buttonNamed(study, "prepare_run"), Qt::LeftButton);
    QCOMPARE(online.findChild<QCheckBox*>("force_feedback")->isChecked(), first.condition != "none");
    if (first.condition != "none") QCOMPARE(online.feedbackAmplification(), first.condition == "x2" ? 2.0 : 1.0);
    // The operator annotates the run on the online panel's keys: suture (2) for 0.5 s, knot (3) for 0.7 s, none.
    online.show();
    QVERIFY(activate(online));
    QTest::mouseClick(buttonNamed(online, "start"), Qt::LeftButton);
    online.advance(online.program().move_in_s + 0.3);
    QVERIFY(online.phase() == teleop::SessionPhase::Operating);
    std::map<int, double> pressed_at;
    annotateByKeys(online, pressed_at);
    QVERIFY(!QTest::currentTestFailed());
    QTest::mouseClick(buttonNamed(online, "stop"), Qt::LeftButton);
    online.advance(online.program().move_in_s + 1.0);
    QVERIFY(!online.running());
    QVERIFY(online.storedRun().has_value());
    QVERIFY(study.sessionOf(0).has_value());
    nlohmann::json tags;
    for (const storage::SessionInfo& s : f.store->listSessions())
      if (s.id == *study.sessionOf(0)) tags = nlohmann::json::parse(s.tags_json);
    // The session holds the console run's samples, so the run's measures come from it as from a teleop --db run.
    std::map<int, std::vector<storage::SampleRow>> samples;
    for (const auto& [track, list] : online.run().tracks) {
      samples[track] = f.store->loadSamples(*study.sessionOf(0), track);
      QCOMPARE(samples[track].size(), list.size());
    }
    const auto measures = study::runMeasures(samples);
    QVERIFY(!measures.empty() && measures[0].first == "completion_time_s");
    double t0 = 1e300, t1 = -1e300;  // docs/study.md: last sample time minus first, over every track
    for (const auto& [track, list] : online.run().tracks)
      t0 = std::min(t0, list.front().t), t1 = std::max(t1, list.back().t);
    QVERIFY(t1 - t0 > 1.0);
    QVERIFY(std::abs(measures[0].second - (t1 - t0)) < 1e-9);
    checkActivityMeasures(measures, pressed_at);
    QCOMPARE(tags.value("subject", ""), first.subject);
    QCOMPARE(tags.value("condition", ""), first.condition);
    QCOMPARE(tags.value("run", 0), 1);
    QCOMPARE(tags.value("seed", 0), 7);
    QVERIFY(study.currentRun() == std::optional<std::size_t>(1));
    QVERIFY(study.findChild<QLabel*>("current_run")->text().contains(QString::fromStdString(second.subject)));
    // Box plots: condition x1 holds 10, 12, 14, 16, 30: q1 = 12, median 14, q3 = 16 (type 7 on 5 values lands on
    // ranks), IQR 4, so 30 > 16 + 6 is an outlier and the upper whisker ends at 16.
    const auto csv = temp("measures.csv");
    {
      std::ofstream out(csv);
      out << "subject,condition,measure,value\n";
      const double none[] = {20, 21, 19, 22, 24}, x1[] = {10, 12, 14, 16, 30}, x2[] = {8, 9, 7, 11, 10};
      for (int k = 0; k < 5; ++k)
        out << "s" << k + 1 << ",none,knot.completion_time_s," << none[k] << "\ns" << k + 1
            << ",x1,knot.completion_time_s," << x1[k] << "\ns" << k + 1 << ",x2,knot.completion_time_s," << x2[k]
            << "\n";
    }
    study.loadMeasures(csv);
    const auto& boxes = study.boxPlot()->boxes();
    QCOMPARE(boxes.size(), std::size_t{3});
    QCOMPARE(boxes[1].q1, 12.0);
    QCOMPARE(boxes[1].median, 14.0);
    QCOMPARE(boxes[1].q3, 16.0);
    QCOMPARE(boxes[1].whisker_hi, 16.0);
    QCOMPARE(boxes[1].outliers, std::vector<double>{30.0});
    QCOMPARE(boxes[0].median, 21.0);
    checkBoxChart(*study.boxPlot(), {{20, 21, 19, 22, 24}, {10, 12, 14, 16, 30}, {8, 9, 7, 11, 10}});
    checkStudyScreenshot(study);
    std::filesystem::remove(script);
    std::filesystem::remove(csv);
  }
  // The study panel's figures of a measures table (docs/study.md "The study panel"): the force progression of
  // the table's runs in the panel's store and the completion times per group of the study file are the study
  // layer's numbers (the same as `aramis-cli study report`'s); without groups in the study file the tab says so.
  // Screenshots: panel_study_boxes.png, panel_study_forces.png, panel_study_groups.png.
  void studyFigures() {
    Fixture f;
    storeFigureRuns(*f.store);
    gui::StudyPanel study(f.context(), {});
    study.resize(640, 820);
    study.show();
    QVERIFY(QTest::qWaitForWindowExposed(&study));
    const auto grouped =
        figuresStudy("grouped.json", R"(, "groups": {"novice": ["s1", "s3", "s5"], "expert": ["s2", "s4", "s6"]})");
    const auto ungrouped = figuresStudy("ungrouped.json", "");
    study.loadStudy(grouped, 1);
    const study::MeasureTable table = figuresTable();
    study.setMeasures(table);
    gui::StudyFigures& figures = *study.figures();
    QCOMPARE(figures.count(), 3);
    QCOMPARE(figures.completionTimes(), std::vector<std::size_t>{0});
    checkForceFigure(figures, *f.store, table);
    checkGroupFigure(*figures.groupChart(), table, study::loadStudy(grouped));
    checkFigureScreenshots(study);
    study.loadStudy(ungrouped, 1);
    QCOMPARE(figures.groupChart()->groupCount(), std::size_t{0});
    QVERIFY2(figures.groupChart()->chart()->title().contains("no groups"),
             qPrintable(figures.groupChart()->chart()->title()));
    study.loadStudy(grouped, 1);
    QCOMPARE(figures.groupChart()->groupCount(), std::size_t{2});
    std::filesystem::remove(grouped);
    std::filesystem::remove(ungrouped);
  }
  // The activity keys of the online panel: a digit chooses the activity of that code (before and during a
  // session), a digit the program has no activity for changes nothing, a text field keeps its digits; the run
  // keeps each change at the sample it applies to.
  void onlineActivityKeys() {
    Fixture f;
    gui::OnlinePanel panel(f.context());
    panel.resize(700, 700);
    panel.show();
    QVERIFY(activate(panel));
    auto* data_set = panel.findChild<QLineEdit*>("data_set");
    pressKey(data_set, Qt::Key_3);
    QCOMPARE(data_set->text(), QString("3"));
    QCOMPARE(panel.activity(), 0);
    pressKey(buttonNamed(panel, "start"), Qt::Key_2);
    QCOMPARE(panel.activity(), 2);
    QCOMPARE(panel.findChild<QComboBox*>("activity")->currentText(), QString("suture"));
    pressKey(buttonNamed(panel, "start"), Qt::Key_7);  // two-arms-manual has codes 0..4
    QCOMPARE(panel.activity(), 2);
    const auto script = temp("keys_console.csv");
    writeScript(script, 3.0);
    panel.setScript(script);
    QTest::mouseClick(buttonNamed(panel, "start"), Qt::LeftButton);
    panel.advance(panel.program().move_in_s + 0.3);
    QVERIFY(panel.phase() == teleop::SessionPhase::Operating);
    panel.advance(0.2);
    pressKey(buttonNamed(panel, "stop"), Qt::Key_4);
    const double at = panel.time();
    panel.advance(0.4);
    QTest::mouseClick(buttonNamed(panel, "stop"), Qt::LeftButton);
    panel.advance(panel.program().move_in_s + 1.0);
    QVERIFY(!panel.running());
    const storage::ActivityTimeline& a = panel.runActivity();
    QCOMPARE(a.size(), std::size_t{2});
    QCOMPARE(a[0].second, 2);
    QCOMPARE(a[0].first, panel.run().tracks.at(1).front().t);
    QCOMPARE(a[1].second, 4);
    QVERIFY(a[1].first >= at - 1e-9 && a[1].first < at + 0.011);
    std::filesystem::remove(script);
  }

  // The force-progression chart draws the curves it is given: per condition the mean line and the band between
  // low and high, point for point, the conditions (not the bands) in the legend; refused curves leave it as it
  // was. Screenshot: panel_force_progression.png.
  void forceProgressionChart() {
    gui::ForceProgressionChart chart;
    chart.resize(480, 320);
    chart.show();
    QVERIFY(QTest::qWaitForWindowExposed(&chart));
    const std::vector<study::ForceProgression> curves = threeProgressions();
    chart.setProgressions("grasp force", curves);
    QCOMPARE(chart.curveCount(), std::size_t{3});
    for (std::size_t c = 0; c < 3; ++c) {
      checkPoints(chart.meanLine(c), curves[c].u, curves[c].mean);
      checkPoints(chart.band(c)->upperSeries(), curves[c].u, curves[c].max);
      checkPoints(chart.band(c)->lowerSeries(), curves[c].u, curves[c].min);
      QCOMPARE(chart.meanLine(c)->name(), QString::fromStdString(curves[c].condition));
      QCOMPARE(chart.meanLine(c)->pen().color(), gui::chartColor(c));
    }
    QTRY_COMPARE(visibleLegend(*chart.chart()), (QStringList{"none", "x1", "x2"}));  // laid out on events
    QtCharts::QValueAxis* force = valueAxisTitled(*chart.chart(), "force [N]");
    QVERIFY(force && force->min() <= 0.2 && force->max() >= 4.1);  // low of none 0.2, high of x2 3.5 + 0.6
    QtCharts::QValueAxis* time = valueAxisTitled(*chart.chart(), "normalized time");
    QVERIFY(time && time->min() == 0.0 && time->max() == 1.0);
    screenshot(chart, "force_progression");
    checkBandsShown(QImage("panel_force_progression.png"));
    checkRefusedCurves(chart, curves);
    chart.clear();
    QCOMPARE(chart.curveCount(), std::size_t{0});
    QVERIFY(chart.chart()->series().isEmpty());
  }
};

QTEST_MAIN(PanelsTest)
#include "panels_test.moc"
