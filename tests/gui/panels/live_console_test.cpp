// The surgeon's console, live, operated by hand (docs/teleop.md "The live console", docs/gui-panels.md "Master
// pad"): real mouse and key events on the online panel's master pad drive the simulated PHANToMs of the default
// set-up (hal::HandStylus) through the console loop onto the real simulated robots (aramis-simrobot) through a
// whole cycle of thesis 3.4.1/3.4.2 with the four-arm program: start, connect (startstop pedal), move, clutch
// (no motion while declutched), offset reset, snap the left master to the fourth arm (the camera) and move it,
// e-stop. The instruments follow (their measured joints through forward kinematics) and the recorded samples
// show it. Screenshot: panel_live_console.png.
// The knot on the skill pedal (docs/teleop.md "The knot on a foot switch"): with a knot learnt into the store and
// the instruments where its demonstration began, K on the pad instantiates it at the held tips, the panel shows the
// preview's paths and its line, K again runs it on the robots (their measured tips move along it), the panel says
// how it ended and the masters align in snap mode. Screenshot: panel_live_skill.png.
#define QTEST_QPA_MOUSE_HANDLING
#include <unistd.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QLabel>
#include <QPushButton>
#include <QtTest/QtTest>
#include <filesystem>

#include "apply_support.hpp"
#include "aramis/control/control_unit.hpp"
#include "aramis/control/skill_trigger.hpp"
#include "console_overlay.hpp"
#include "master_pad.hpp"
#include "panels/online_panel.hpp"
#include "panels/overlay.hpp"
#include "room_setup_model.hpp"

using namespace aramis;

namespace {

template <class Done>
bool waitUntil(Done done, double seconds) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (static_cast<double>(clock.elapsed()) > seconds * 1000.0) return false;
    QTest::qWait(10);
  }
  return true;
}

// Track `id`'s tip where its robot's measured joints put it.
kinematics::Vector3 measuredTip(const gui::SetUpModel& model, int id) {
  const kinematics::ArmJoints q{model.track(id).measured, {}};
  return model.setup().track(id).kinematics().tipPose(q).translation();
}

void drag(QWidget* w, QPoint from, QPoint to) {
  QTest::mousePress(w, Qt::LeftButton, Qt::NoModifier, from);
  for (int k = 1; k <= 10; ++k) QTest::mouseMove(w, from + (to - from) * k / 10);
  QTest::mouseRelease(w, Qt::LeftButton, Qt::NoModifier, to);
}

void tap(QWidget* w, Qt::Key key) {
  QTest::keyPress(w, key);
  QTest::qWait(30);  // the 1 kHz loop sees the pedal down
  QTest::keyRelease(w, key);
  QTest::qWait(30);
}

double travelled(const std::vector<io::TrajectorySample>& rows) {
  double d = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) d += (rows[i].position - rows[i - 1].position).norm();
  return d;
}

}  // namespace

class LiveConsoleTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void liveCycleByMouseAndKeys() {
    const model::SetUp setup = model::SetUp::loadNamed("default");
    gui::RoomSetUpModel model(setup, gui::loadConsole());
    QVERIFY(model.controlUnit() != nullptr);
    const std::filesystem::path db =
        std::filesystem::temp_directory_path() / ("aramis_live_" + std::to_string(::getpid()) + ".sqlite");
    std::filesystem::remove(db);
    auto store = storage::openStore("sqlite:" + db.string());
    gui::PanelContext context{setup, *store, nullptr, {}, {}, {}};
    context.robots = &model;
    gui::ConsoleOverlay overlay;  // what the endoscope's view would draw
    context.show_overlay = [&overlay](const gui::ConsoleOverlay& o) { overlay = o; };
    gui::OnlinePanel panel(context);
    panel.setProgram("four-arms-snap");
    panel.resize(900, 900);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QCOMPARE(panel.masterSource(), gui::MasterSource::Live);

    QTest::mouseClick(panel.findChild<QPushButton*>("start"), Qt::LeftButton);
    QVERIFY(panel.running());
    gui::MasterPad* pad = panel.masterPad();
    QVERIFY(pad != nullptr);
    QCOMPARE(pad->masterCount(), std::size_t{2});
    QVERIFY(waitUntil([&] { return panel.phase() == teleop::SessionPhase::Ready; }, 20.0));
    tap(pad, Qt::Key_Return);  // the startstop pedal: the masters connect
    QVERIFY(waitUntil([&] { return panel.phase() == teleop::SessionPhase::Operating; }, 5.0));

    // Move: 100 px to the right on the right pad = -y_P by 10 mm; the tip goes -y_0 by the motion scale (0.5).
    QWidget* right = pad->findChild<QWidget*>("pad_phantom-right");
    QWidget* left = pad->findChild<QWidget*>("pad_phantom-left");
    QVERIFY(right && left);
    QTest::qWait(300);
    const kinematics::Vector3 tip1 = measuredTip(model, 1);
    drag(right, QPoint(60, 100), QPoint(160, 100));
    QVERIFY2(waitUntil([&] { return measuredTip(model, 1).y() < tip1.y() - 4.0; }, 5.0),
             "the right instrument follows the drag");
    QVERIFY(std::abs(measuredTip(model, 1).x() - tip1.x()) < 1.0);

    // Clutch: declutched, a drag moves nothing.
    tap(pad, Qt::Key_C);
    QVERIFY(waitUntil([&] { return panel.liveOutput()->snap[0] == teleop::SnapState::Declutched; }, 2.0));
    QTest::qWait(300);
    const kinematics::Vector3 held = measuredTip(model, 1);
    drag(right, QPoint(160, 100), QPoint(60, 60));
    QTest::qWait(500);
    QVERIFY2((measuredTip(model, 1) - held).norm() < 0.2, "no instrument motion while declutched");
    // Clutch again: each master selects its next manipulator (one clutch pedal for both hands, thesis 3.4.2): the
    // right one the assistant (3), the left one the fourth arm, the camera (4); each returns, aligns, clutches in.
    tap(pad, Qt::Key_C);
    QVERIFY(waitUntil([&] { return panel.liveOutput()->master_track[0] == 3; }, 2.0));
    QCOMPARE(panel.liveOutput()->master_track[1], 4);
    QTest::qWait(60);  // a poll of the panel
    QCOMPARE(overlay.masters.size(), std::size_t{2});
    QCOMPARE(overlay.masters[1].device, std::string("phantom-left"));
    QCOMPARE(overlay.masters[1].track, 4);
    QVERIFY2(waitUntil(
                 [&] {
                   const auto out = panel.liveOutput();
                   return out->snap[0] == teleop::SnapState::Engaged && out->snap[1] == teleop::SnapState::Engaged;
                 },
                 8.0),
             "both switches complete with the styli at rest");

    // The left master moves the camera.
    QTest::keyClick(pad, Qt::Key_Tab);
    QCOMPARE(pad->activeMaster(), std::size_t{1});
    QTest::qWait(200);
    const kinematics::Vector3 tip4 = measuredTip(model, 4);
    drag(left, QPoint(60, 100), QPoint(60, 20));  // 80 px up: +z_P by 8 mm, the camera tip -x_0 by 4 mm
    QVERIFY2(waitUntil([&] { return (measuredTip(model, 4) - tip4).norm() > 1.5; }, 5.0), "the camera follows");

    // Offset reset: the unit's force thread zeroes the sensor offsets.
    control::ControlUnit* unit = model.controlUnit();
    const std::uint64_t resets = unit->forceOffsetResets();
    tap(pad, Qt::Key_O);
    QVERIFY2(waitUntil([&] { return unit->forceOffsetResets() > resets; }, 2.0), "the offset pedal reset the sensor");

    // The snap pedal: both masters back to their first manipulators at once (no declutch first).
    tap(pad, Qt::Key_N);
    QVERIFY(waitUntil([&] { return panel.liveOutput()->master_track[0] == 1; }, 2.0));
    QCOMPARE(panel.liveOutput()->master_track[1], 2);
    QVERIFY(waitUntil([&] { return panel.liveOutput()->snap[0] == teleop::SnapState::Engaged; }, 8.0));
    const kinematics::Vector3 back = measuredTip(model, 1);
    QTest::keyClick(pad, Qt::Key_Tab);
    QCOMPARE(pad->activeMaster(), std::size_t{0});
    drag(right, QPoint(60, 100), QPoint(60, 160));  // 60 px down: -z_P by 6 mm, the tip +x_0 by 3 mm
    QVERIFY2(waitUntil([&] { return measuredTip(model, 1).x() > back.x() + 2.0; }, 5.0),
             "track 1 follows the right master again");
    pad->grab().save("panel_live_console.png");

    // E-stop from the pad's red button: the session stops, every robot freezes.
    QTest::mouseClick(pad->findChild<QPushButton*>("pedal_estop"), Qt::LeftButton);
    QVERIFY(waitUntil([&] { return !panel.running(); }, 2.0));
    QVERIFY(model.controlUnit() == nullptr || model.controlUnit()->emergencyStopped());
    QVERIFY2(overlay.estop, "the overlay shows the stop");
    QTest::qWait(50);
    const kinematics::Joints halted = model.track(1).measured;
    QTest::qWait(200);
    QCOMPARE(kinematics::rad2deg((halted - model.track(1).measured).cwiseAbs().maxCoeff()), 0.0);

    // The recorded samples show what happened: track 1 moved while the right master drove it, track 4 after the snap.
    const io::Recording& run = panel.run();
    QVERIFY(run.tracks.count(1) && run.tracks.count(4));
    QVERIFY2(travelled(run.tracks.at(1)) > 4.0, qPrintable(QString::number(travelled(run.tracks.at(1)))));
    QVERIFY2(travelled(run.tracks.at(4)) > 1.5, qPrintable(QString::number(travelled(run.tracks.at(4)))));
    store.reset();
    std::filesystem::remove(db);
  }

  void knotOnTheSkillPedal() {
    namespace at = skill::apply_test;
    const std::filesystem::path dir = at::tempDir("gui_live_skill");
    const at::LearnedSkill learned = at::learnKnot(dir, 1);
    const model::SetUp setup = at::setupWithHomesAt(at::demoScene(learned.first_demo));
    gui::RoomSetUpModel model(setup, gui::loadConsole());
    QVERIFY(model.controlUnit() != nullptr);
    auto store = storage::openStore(learned.db_url);
    gui::PanelContext context{setup, *store, nullptr, {}, {}, {}};
    context.robots = &model;
    std::vector<std::string> run_states;
    context.show_run_state = [&run_states](const std::string& s) { run_states.push_back(s); };
    gui::OnlinePanel panel(context);
    panel.setProgram("two-arms-manual");
    QVERIFY(!panel.program().skill.task.empty());
    panel.resize(900, 900);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QTest::mouseClick(panel.findChild<QPushButton*>("start"), Qt::LeftButton);
    QVERIFY(panel.running());
    QVERIFY(panel.skillTrigger() != nullptr);
    gui::MasterPad* pad = panel.masterPad();
    QVERIFY(waitUntil([&] { return panel.phase() == teleop::SessionPhase::Ready; }, 20.0));
    tap(pad, Qt::Key_Return);
    QVERIFY(waitUntil([&] { return panel.phase() == teleop::SessionPhase::Operating; }, 5.0));
    QTest::qWait(200);

    tap(pad, Qt::Key_K);  // the skill pedal: instantiate at the held tips
    QVERIFY2(waitUntil([&] { return panel.liveOutput()->skill.state == teleop::SkillState::Preview; }, 60.0),
             qPrintable(panel.skillStatus()));
    QVERIFY(waitUntil([&] { return panel.skillOverlay().vertexCount() > 100; }, 2.0));
    QVERIFY2(panel.skillStatus().contains("preview"), qPrintable(panel.skillStatus()));
    QVERIFY(panel.findChild<QLabel*>("skill_status")->text().contains("preview"));
    QVERIFY(!run_states.empty() && QString::fromStdString(run_states.back()).contains("preview"));
    panel.grab().save("panel_live_skill.png");
    const kinematics::Vector3 start = measuredTip(model, 1);
    const double duration = panel.liveOutput()->skill.duration_s;
    QVERIFY(duration > 1.0);

    tap(pad, Qt::Key_K);  // confirm: the robots run it
    QVERIFY(waitUntil([&] { return panel.liveOutput()->skill.state == teleop::SkillState::Running; }, 2.0));
    double farthest = 0.0;
    QVERIFY2(waitUntil(
                 [&] {
                   farthest = std::max(farthest, (measuredTip(model, 1) - start).norm());
                   return panel.liveOutput()->skill.state == teleop::SkillState::None;
                 },
                 duration + 30.0),
             qPrintable(panel.skillStatus()));
    QVERIFY2(panel.liveOutput()->skill.last_end == teleop::SkillEnd::Completed,
             teleop::toString(panel.liveOutput()->skill.last_end));
    QVERIFY2(farthest > 10.0, qPrintable(QString::number(farthest)));  // the knot moves the right tip about
    QVERIFY(waitUntil([&] { return panel.skillStatus().contains("completed"); }, 2.0));
    QVERIFY(waitUntil([&] { return panel.skillOverlay().vertexCount() == 0; }, 2.0));
    const teleop::SnapState right = panel.liveOutput()->snap[0];
    QVERIFY(right == teleop::SnapState::Aligning || right == teleop::SnapState::Engaged);
    QVERIFY(!model.controlUnit()->emergencyStopped());

    QTest::mouseClick(pad->findChild<QPushButton*>("pedal_estop"), Qt::LeftButton);
    QVERIFY(waitUntil([&] { return !panel.running(); }, 2.0));
    store.reset();
    std::filesystem::remove_all(dir);
  }
};

QTEST_MAIN(LiveConsoleTest)
#include "live_console_test.moc"
