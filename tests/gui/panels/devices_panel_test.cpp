// QTest GUI test of the devices view (docs/gui-panels.md "Devices") on the real operating room of one machine:
// four aramis-simrobot processes started by hand as controllers on the network and the force computer's
// aramis-simamp -> aramis-forced, named by a set-up file with every simulator switch off
// (tests/support/room_support.hpp). The GUI's model does not connect such a set-up by itself; the view's buttons
// connect every device, switch the servos on after the confirmation, the robots follow commands on their
// hand-started controllers exactly as on the built-in simulated set-up, the e-stop halts them, and a missing
// controller shows its set-up key on its row until the user chooses to simulate it. Screenshot:
// panel_devices.png.
#include <unistd.h>

#include <QApplication>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QtTest/QtTest>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/launcher.hpp"
#include "panels/devices_panel.hpp"
#include "room_setup_model.hpp"
#include "room_support.hpp"

using namespace aramis;

namespace {

QPushButton* buttonNamed(QWidget& w, const QString& name) {
  auto* b = w.findChild<QPushButton*>(name);
  if (!b) qFatal("no button %s", qPrintable(name));
  return b;
}

template <class Done>
bool waitUntil(Done done, int ms = 10000) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (clock.elapsed() > ms) return false;
    QTest::qWait(20);
  }
  return true;
}

std::unique_ptr<storage::Store> tempStore(const char* name) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("aramis_devices_" + std::to_string(::getpid()) + "_" + name + ".sqlite");
  std::filesystem::remove(file);
  return storage::openStore("sqlite:" + file.string());
}

QString cell(const gui::DevicesPanel& p, int row, int column) { return p.table()->item(row, column)->text(); }

// Commands joint 6 of every track 2 deg off home and returns the measured postures once they got there.
std::map<int, kinematics::Joints> moveWrists(gui::SetUpModel& model) {
  std::map<int, kinematics::Joints> target, measured;
  for (const model::Track& t : model.setup().tracks) {
    target[t.id] = t.home;
    target[t.id][5] += 2.0 * kinematics::kPi / 180.0;
    model.command(t.id, target[t.id]);
  }
  for (const model::Track& t : model.setup().tracks) {
    waitUntil([&] { return std::abs(model.track(t.id).measured[5] - target[t.id][5]) < 1e-5; });
    measured[t.id] = model.track(t.id).measured;
  }
  return measured;
}

}  // namespace

class DevicesPanelTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void devicesConnectTheHandStartedRoom() {
    test::HandStartedRoom room;
    const model::SetUp setup = room.setup();
    QVERIFY(!gui::RoomSetUpModel::allSimulated(setup));
    gui::RoomSetUpModel model(setup, gui::loadConsole(), false);
    QVERIFY2(model.controlUnit() == nullptr, "a set-up with real devices does not connect by itself");
    auto store = tempStore("a");
    gui::PanelContext context{setup, *store, nullptr, {}, {}, {}};
    context.robots = &model;
    gui::DevicesPanel panel(context);
    QStringList asked;
    panel.setConfirm([&](const QString& q) {
      asked << q;
      return true;
    });
    panel.resize(1100, 420);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    // 4 robots, the 2 masters, the forces and the pedals, every one disconnected and named by its key.
    QCOMPARE(panel.table()->rowCount(), 8);
    for (int r = 0; r < 4; ++r) {
      QCOMPARE(cell(panel, r, gui::DevicesPanel::kKey), QString("links.robots[track %1]").arg(r + 1));
      QCOMPARE(cell(panel, r, gui::DevicesPanel::kState), QString("disconnected"));
      QVERIFY(cell(panel, r, gui::DevicesPanel::kWhere).contains(QString::number(room.controller(r).tcp())));
    }
    QVERIFY(!buttonNamed(panel, "servos-off")->isEnabled());
    QTest::mouseClick(buttonNamed(panel, "connect-all"), Qt::LeftButton);
    for (int r = 0; r < panel.table()->rowCount(); ++r)
      QCOMPARE(cell(panel, r, gui::DevicesPanel::kState), QString("connected"));
    QVERIFY2(model.controlUnit() == nullptr, "connected, servos still off");
    QTest::mouseClick(buttonNamed(panel, "servos-on"), Qt::LeftButton);
    QCOMPARE(asked.size(), 1);
    QVERIFY(asked.front().contains("servos"));
    QVERIFY(model.servosOn());
    QVERIFY(waitUntil([&] {
      panel.refresh();
      return cell(panel, 0, gui::DevicesPanel::kState) == "real time";
    }));
    QVERIFY2(!buttonNamed(panel, "connect-0")->isEnabled(), "no reconnecting while the servos are on");
    const std::map<int, kinematics::Joints> room_end = moveWrists(model);
    // The same commands on the built-in simulated set-up end in the same postures.
    {
      gui::RoomSetUpModel simulated(model::SetUp::loadNamed("default"), gui::loadConsole());
      const std::map<int, kinematics::Joints> sim_end = moveWrists(simulated);
      for (const auto& [track, q] : room_end)
        QVERIFY2(kinematics::rad2deg((q - sim_end.at(track)).cwiseAbs().maxCoeff()) < 0.01, "same end posture");
    }
    panel.refresh();
    QVERIFY(panel.grab().toImage().save("panel_devices.png"));
    QTest::mouseClick(buttonNamed(panel, "estop"), Qt::LeftButton);
    QVERIFY(model.controlUnit()->emergencyStopped());
    QVERIFY(waitUntil([&] {
      panel.refresh();
      return cell(panel, 0, gui::DevicesPanel::kState) == "fault";
    }));
    QTest::mouseClick(buttonNamed(panel, "servos-off"), Qt::LeftButton);
    QVERIFY(model.controlUnit() == nullptr);
    QVERIFY(buttonNamed(panel, "connect-all")->isEnabled());
  }

  void devicesMissingControllerThenSimulate() {
    const std::uint16_t dead = test::deadPort(SOCK_STREAM);
    test::HandStartedRoom room([dead](nlohmann::json& j) { j["links"]["robots"][2]["tcp_port"] = dead; });
    gui::RoomSetUpModel model(room.setup(), gui::loadConsole(), false);
    auto store = tempStore("b");
    gui::PanelContext context{model.setup(), *store, nullptr, {}, {}, {}};
    context.robots = &model;
    gui::DevicesPanel panel(context);
    panel.setConfirm([](const QString&) { return true; });
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QTest::mouseClick(buttonNamed(panel, "connect-all"), Qt::LeftButton);
    QVERIFY2(panel.message().contains("links.robots[track 3].controller"), qPrintable(panel.message()));
    QCOMPARE(cell(panel, 2, gui::DevicesPanel::kState), QString("fault"));
    QVERIFY(cell(panel, 2, gui::DevicesPanel::kFault).contains("track 3"));
    QTest::mouseClick(buttonNamed(panel, "servos-on"), Qt::LeftButton);
    QVERIFY2(!model.servosOn(), "the servos stay off while a robot is missing");
    QVERIFY(model.status().find("links.robots[track 3]") != std::string::npos);
    QTest::mouseClick(buttonNamed(panel, "simulate-2"), Qt::LeftButton);
    QTest::mouseClick(buttonNamed(panel, "connect-all"), Qt::LeftButton);
    QCOMPARE(cell(panel, 2, gui::DevicesPanel::kState), QString("connected"));
    QVERIFY(cell(panel, 2, gui::DevicesPanel::kWhere).startsWith("simulated"));
    QVERIFY(!buttonNamed(panel, "simulate-2")->isEnabled());
    QTest::mouseClick(buttonNamed(panel, "servos-on"), Qt::LeftButton);
    QVERIFY(model.servosOn());
  }
};

QTEST_MAIN(DevicesPanelTest)
#include "devices_panel_test.moc"
