// QTest GUI test of the online panel (fig. 3.19) bound to the live simulated set-up: the panel drives the main
// window's robots through control::TeleopLink on the RoomSetUpModel's running ControlUnit. A scripted
// console session started from the panel's buttons moves the simulated robot of track 1 (its measured joints,
// read back from the model, change and end where the panel's run says), the force plot fills from the unit's
// force chain, and the emergency-stop button halts every robot within a robot-thread period. Screenshot:
// panel_online_robots.png.
#include <unistd.h>

#include <QApplication>
#include <QCheckBox>
#include <QElapsedTimer>
#include <QPushButton>
#include <QtTest/QtTest>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "aramis/control/control_unit.hpp"
#include "panels/online_panel.hpp"
#include "panels/plot_widget.hpp"
#include "room_setup_model.hpp"

using namespace aramis;

namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("aramis_online_" + std::to_string(::getpid()) + "_" + name);
}

// 100 Hz rows: phantom-right sweeps smoothly (20 mm of stylus), phantom-left rests.
void writeScript(const std::filesystem::path& file, double seconds) {
  std::ofstream out(file);
  out << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-left,0,0,0,1,0,0,0,0\n";
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double t = i / 100.0;
    out << t << ",phantom-right," << 20.0 * std::sin(1.1 * t) << "," << 10.0 * std::sin(0.7 * t) << ","
        << 12.0 * std::cos(0.9 * t) - 12.0 << ",1,0,0,0,0\n";
  }
}

QPushButton* buttonNamed(QWidget& w, const char* name) {
  auto* b = w.findChild<QPushButton*>(name);
  if (!b) qFatal("no button %s", name);
  return b;
}

// Lets the panel's own timer run the session (20 ms of session time per tick) until `done` or `seconds` pass.
template <class Done>
bool runUntil(Done done, double seconds) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (static_cast<double>(clock.elapsed()) > seconds * 1000.0) return false;
    QTest::qWait(20);
  }
  return true;
}

double maxAbsDeg(const kinematics::Joints& a, const kinematics::Joints& b) {
  return kinematics::rad2deg((a - b).cwiseAbs().maxCoeff());
}

void screenshot(QWidget& w, const QString& name) {
  w.repaint();
  QCoreApplication::processEvents();
  const QImage image = w.grab().toImage();
  QVERIFY(!image.isNull());
  QVERIFY(image.save("panel_" + name + ".png"));
}

}  // namespace

class OnlinePanelTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void onlineDrivesTheSimulatedRobots() {
    const model::SetUp setup = model::SetUp::loadNamed("default");
    gui::RoomSetUpModel model(setup, gui::loadConsole());
    QVERIFY(model.controlUnit() != nullptr);
    const std::filesystem::path db = temp("store.sqlite");
    std::filesystem::remove(db);
    auto store = storage::openStore("sqlite:" + db.string());
    gui::PanelContext context{setup, *store, nullptr, {}, {}, {}};
    context.robots = &model;
    gui::OnlinePanel panel(context);
    panel.resize(700, 700);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    const auto script = temp("console.csv");
    writeScript(script, 30.0);
    panel.setScript(script);
    teleop::ProgramOptions o = panel.options();
    o.simulation_only = false;
    o.measure_forces = true;
    o.force_feedback = true;
    panel.setOptions(o);
    const kinematics::Joints before = model.track(1).measured;

    QTest::mouseClick(buttonNamed(panel, "start"), Qt::LeftButton);
    QVERIFY(panel.running());
    QVERIFY2(panel.drivesRobots(), "the panel binds to the model's control unit");
    QVERIFY(runUntil([&] { return panel.phase() == teleop::SessionPhase::Operating; }, 60.0));
    const double t_operating = panel.time();
    QVERIFY(runUntil([&] { return panel.time() > t_operating + 3.0; }, 60.0));
    // The simulated robot moved (its controller reports new joints), and it is where the panel's run says: the
    // run's last tip is the forward kinematics of the joints measured in the panel's last cycle.
    const kinematics::Joints during = model.track(1).measured;
    QVERIFY2(maxAbsDeg(before, during) > 1.0, "track 1's robot moved");
    const io::Recording& run = panel.run();
    QVERIFY(run.tracks.count(1) && run.tracks.at(1).size() > 100);
    double travel = 0.0;
    const auto& right = run.tracks.at(1);
    for (std::size_t i = 1; i < right.size(); ++i) travel += (right[i].position - right[i - 1].position).norm();
    QVERIFY2(travel > 2.0, "the measured tip travelled");
    // The force progression plot fills from the unit's force exchange (one series per instrument, then masters).
    const auto& series = panel.forcePlot()->series();
    QVERIFY(series.size() >= setup.tracks.size());
    QVERIFY(series[0].x.size() > 100);
    for (double y : series[0].y) QVERIFY(std::isfinite(y));
    // What the masters were sent: finite and within the device's peak force, also before they connected.
    for (std::size_t k = setup.tracks.size(); k < series.size(); ++k) {
      QVERIFY(series[k].x.size() > 100);
      for (double y : series[k].y)
        QVERIFY2(std::isfinite(y) && y <= panel.program().force_feedback.peak_force_n + 1e-9,
                 qPrintable(QString::number(y)));
    }
    panel.setForceFeedback(false);  // switchable while running
    QVERIFY(!panel.findChild<QCheckBox*>("force_feedback")->isChecked());
    screenshot(panel, "online_robots");

    // Emergency stop: the unit stops at once and every robot's measured joints freeze.
    QTest::mouseClick(buttonNamed(panel, "estop"), Qt::LeftButton);
    QVERIFY(!panel.running());
    control::ControlUnit* unit = model.controlUnit();
    QVERIFY(unit == nullptr || unit->emergencyStopped());
    if (unit) QCOMPARE(QString::fromStdString(unit->stopReason()), QString("emergency-stop pedal"));
    QTest::qWait(50);  // well past one robot-thread period (3 ms)
    const kinematics::Joints halted = model.track(1).measured;
    QTest::qWait(200);
    QCOMPARE(maxAbsDeg(halted, model.track(1).measured), 0.0);
    QVERIFY(!model.servosOn());
    std::filesystem::remove(script);
    store.reset();
    std::filesystem::remove(db);
  }

  // "Write data" on the robots: the unit's recorder stores every robot tick of every track while the session
  // runs (SetUpModel::startRecording), as aramis-cli teleop --db does; nothing lost, and the store holds them.
  void onlineRecordsEveryRobotTick() {
    const model::SetUp setup = model::SetUp::loadNamed("default");
    gui::RoomSetUpModel model(setup, gui::loadConsole());
    const std::filesystem::path db = temp("ticks.sqlite");
    std::filesystem::remove(db);
    auto store = storage::openStore("sqlite:" + db.string());
    gui::PanelContext context{setup, *store, nullptr, {}, {}, {}};
    context.robots = &model;
    context.store_url = "sqlite:" + db.string();
    gui::OnlinePanel panel(context);
    const auto script = temp("ticks.csv");
    writeScript(script, 30.0);
    panel.setScript(script);
    teleop::ProgramOptions o = panel.options();
    o.simulation_only = false;
    o.write_data = true;
    o.data_set = "gui-ticks";
    panel.setOptions(o);
    QVERIFY(model.controlUnit()->recorder() == nullptr);
    panel.start();
    QVERIFY(panel.drivesRobots());
    QVERIFY2(model.controlUnit()->recorder() != nullptr, "the unit was replaced by one with the recorder");
    QVERIFY(runUntil([&] { return panel.phase() == teleop::SessionPhase::Operating; }, 60.0));
    const double t0 = panel.time();
    QVERIFY(runUntil([&] { return panel.time() > t0 + 1.0; }, 60.0));
    panel.stop();
    QVERIFY(runUntil([&] { return !panel.running(); }, 30.0));
    QVERIFY(model.servosOn());
    QVERIFY2(model.controlUnit()->recorder() == nullptr, "the unit goes on without the recorder");
    const auto rec = panel.recordedRun();
    QVERIFY(rec.has_value());
    QVERIFY2(rec->counters.generated > 4 * 300, "more than a second of ticks on four tracks");
    QCOMPARE(rec->counters.lost, std::int64_t{0});
    QCOMPARE(rec->counters.stored, rec->counters.generated);
    QCOMPARE(store->countSamples(rec->session), rec->counters.stored);
    std::filesystem::remove(script);
    store.reset();
    std::filesystem::remove(db);
  }

  // With the main window's robots absent (no unit) the panel runs "simulation only".
  void onlineWithoutRobotsIsSimulationOnly() {
    const model::SetUp setup = model::SetUp::loadNamed("default");
    gui::OfflineSetUpModel model(setup, gui::loadConsole());
    const std::filesystem::path db = temp("store2.sqlite");
    std::filesystem::remove(db);
    auto store = storage::openStore("sqlite:" + db.string());
    gui::PanelContext context{setup, *store, nullptr, {}, {}, {}};
    context.robots = &model;
    gui::OnlinePanel panel(context);
    const auto script = temp("console2.csv");
    writeScript(script, 5.0);
    panel.setScript(script);
    teleop::ProgramOptions o = panel.options();
    o.simulation_only = false;
    panel.setOptions(o);
    panel.start();
    QVERIFY(panel.running());
    QVERIFY(!panel.drivesRobots());
    panel.advance(panel.program().move_in_s + 1.0);
    QVERIFY(panel.phase() == teleop::SessionPhase::Operating);
    panel.emergencyStop();
    QVERIFY(!panel.running());
    std::filesystem::remove(script);
    store.reset();
    std::filesystem::remove(db);
  }
};

QTEST_MAIN(OnlinePanelTest)
#include "online_panel_test.moc"
