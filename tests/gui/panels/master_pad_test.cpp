// QTest GUI test of the master pad (src/gui/master_pad.hpp, docs/gui-panels.md "Master pad") with real mouse and
// key events through the window system (QTEST_QPA_MOUSE_HANDLING: presses, drags and releases reach the pad as
// they would from a mouse): drags, wheel and keys move the active master's HandStylus by the documented amounts
// in the documented axes of frame P and nothing else; Space holds the stylus button; Tab switches the master;
// every pedal key and button presses and releases its pedal; the e-stop calls back. Screenshot:
// panel_master_pad.png.
#define QTEST_QPA_MOUSE_HANDLING
#include <QApplication>
#include <QPushButton>
#include <QSignalSpy>
#include <QWheelEvent>
#include <QtTest/QtTest>
#include <memory>

#include "master_pad.hpp"

using namespace aramis;

namespace {

struct PadFixture {
  std::shared_ptr<hal::HandStylus> right = std::make_shared<hal::HandStylus>();
  std::shared_ptr<hal::HandStylus> left = std::make_shared<hal::HandStylus>();
  hal::MemoryFootPedals pedals{hal::consolePedals()};
  hal::MemoryFootPedals device{hal::consolePedals()};  // stands in for a real pedal device (display only)
  int estops = 0;
  std::unique_ptr<gui::MasterPad> pad;

  PadFixture() {
    gui::MasterPadOptions o;
    o.space_navigator = false;
    pad = std::make_unique<gui::MasterPad>(
        std::vector<gui::PadMaster>{{"phantom-right", right}, {"phantom-left", left}}, pedals, [this] { ++estops; },
        &device, o);
    pad->resize(900, 420);
    pad->show();
    if (!QTest::qWaitForWindowExposed(pad.get())) qFatal("the pad was not exposed");
    pad->activateWindow();
    pad->setFocus();
  }
  QWidget* area(const char* name) const {
    auto* w = pad->findChild<QWidget*>(QString("pad_") + name);
    if (!w) qFatal("no pad area %s", name);
    return w;
  }
  QPushButton* button(const QString& name) const {
    auto* b = pad->findChild<QPushButton*>(name);
    if (!b) qFatal("no button %s", qPrintable(name));
    return b;
  }
  std::vector<std::string> pressed() const {
    std::vector<std::string> out;
    for (const std::string& n : pedals.names())
      if (pedals.pressed(n)) out.push_back(n);
    return out;
  }
};

kinematics::Vector3 at(const hal::HandStylus& s) { return s.sample().pose.translation(); }
bool near(const kinematics::Vector3& a, const kinematics::Vector3& b) { return (a - b).norm() < 1e-9; }
bool upright(const hal::HandStylus& s) {
  return s.sample().pose.linear().isApprox(kinematics::Matrix3::Identity(), 1e-12);
}

void drag(QWidget* w, Qt::MouseButton b, QPoint from, const std::vector<QPoint>& path) {
  QTest::mousePress(w, b, Qt::NoModifier, from);
  for (const QPoint& p : path) QTest::mouseMove(w, p);
  QTest::mouseRelease(w, b, Qt::NoModifier, path.back());
}

void wheel(QWidget* w, int eighths) {
  const QPoint pos = w->rect().center();
  QWheelEvent e(pos, w->mapToGlobal(pos), QPoint(), QPoint(0, eighths), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase,
                false);
  QApplication::sendEvent(w, &e);
}

}  // namespace

class MasterPadTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void padDragMovesTheStylusInThePadPlane() {
    PadFixture f;
    QCOMPARE(f.pad->options().mm_per_pixel, 0.1);
    QWidget* a = f.area("phantom-right");
    QTest::mousePress(a, Qt::LeftButton, Qt::NoModifier, QPoint(100, 100));
    QTest::mouseMove(a, QPoint(150, 100));
    QVERIFY2(near(at(*f.right), {0.0, -5.0, 0.0}), "50 px to the right: -y_P by 5 mm, nothing else");
    QTest::mouseMove(a, QPoint(150, 80));
    QTest::mouseRelease(a, Qt::LeftButton, Qt::NoModifier, QPoint(150, 80));
    QVERIFY2(near(at(*f.right), {0.0, -5.0, 2.0}), "20 px up: +z_P by 2 mm");
    QVERIFY(upright(*f.right));
    QVERIFY(near(at(*f.left), kinematics::Vector3::Zero()));
    QTest::mouseMove(a, QPoint(10, 10));
    QVERIFY2(near(at(*f.right), {0.0, -5.0, 2.0}), "a move without a button does nothing");
    QVERIFY(f.pad->positionText(0).contains("y -5.0"));
    QVERIFY(f.pad->positionText(0).contains("z 2.0"));
    f.pad->grab().save("panel_master_pad.png");
  }

  void padWheelAndKeysMoveInDepth() {
    PadFixture f;
    wheel(f.area("phantom-right"), 120);
    QVERIFY2(near(at(*f.right), {1.0, 0.0, 0.0}), "one notch away: +x_P by 1 mm");
    wheel(f.area("phantom-right"), -360);
    QVERIFY(near(at(*f.right), {-2.0, 0.0, 0.0}));
    QTest::keyClick(f.pad.get(), Qt::Key_PageUp);
    QTest::keyClick(f.pad.get(), Qt::Key_W);
    QTest::keyClick(f.pad.get(), Qt::Key_W);
    QVERIFY(near(at(*f.right), {1.0, 0.0, 0.0}));
    QTest::keyClick(f.pad.get(), Qt::Key_PageDown);
    QTest::keyClick(f.pad.get(), Qt::Key_S);
    QVERIFY(near(at(*f.right), {-1.0, 0.0, 0.0}));
    QVERIFY(upright(*f.right));
    QVERIFY(near(at(*f.left), kinematics::Vector3::Zero()));
    QVERIFY(f.pressed().empty());
  }

  void padSpaceHoldsTheStylusButton() {
    PadFixture f;
    QTest::keyPress(f.pad.get(), Qt::Key_Space);
    QVERIFY(f.right->sample().button);
    QTest::qWait(120);
    QVERIFY2(f.right->sample().button, "held while held");
    QVERIFY(f.pad->positionText(0).contains("button down"));
    QTest::keyRelease(f.pad.get(), Qt::Key_Space);
    QVERIFY(!f.right->sample().button);
    QVERIFY(!f.left->sample().button);
    QVERIFY(f.pressed().empty());
    QVERIFY(near(at(*f.right), kinematics::Vector3::Zero()));
  }

  void padTabSwitchesTheActiveMaster() {
    PadFixture f;
    QSignalSpy changed(f.pad.get(), &gui::MasterPad::activeMasterChanged);
    QCOMPARE(f.pad->activeMaster(), std::size_t{0});
    QTest::keyClick(f.pad.get(), Qt::Key_Tab);
    QCOMPARE(f.pad->activeMaster(), std::size_t{1});
    QCOMPARE(changed.count(), 1);
    QTest::keyClick(f.pad.get(), Qt::Key_PageUp);
    QTest::keyClick(f.pad.get(), Qt::Key_E);
    QVERIFY2(near(at(*f.left), {1.0, 0.0, 0.0}), "the keys now move phantom-left");
    const Eigen::AngleAxisd roll(f.left->sample().pose.linear());
    QVERIFY(std::abs(roll.angle() - 0.05) < 1e-12 && roll.axis().isApprox(kinematics::Vector3::UnitX(), 1e-9));
    QVERIFY(near(at(*f.right), kinematics::Vector3::Zero()) && upright(*f.right));
    QTest::keyClick(f.pad.get(), Qt::Key_Tab);
    QCOMPARE(f.pad->activeMaster(), std::size_t{0});
    // A click into a pad chooses it; a right drag turns it: 40 px right = yaw -0.2 rad about z_P.
    drag(f.area("phantom-left"), Qt::RightButton, QPoint(60, 90), {QPoint(80, 90), QPoint(100, 90)});
    QCOMPARE(f.pad->activeMaster(), std::size_t{1});
    const Eigen::AngleAxisd turn(Eigen::AngleAxisd(-0.2, kinematics::Vector3::UnitZ()) *
                                 Eigen::AngleAxisd(0.05, kinematics::Vector3::UnitX()));
    QVERIFY(f.left->sample().pose.linear().isApprox(turn.toRotationMatrix(), 1e-12));
    QVERIFY2(near(at(*f.left), {1.0, 0.0, 0.0}), "turning does not move it");
    QTest::keyClick(f.pad.get(), Qt::Key_Q);  // about -x_P, applied in frame P (on the left)
    const kinematics::Matrix3 rolled =
        Eigen::AngleAxisd(-0.05, kinematics::Vector3::UnitX()).toRotationMatrix() * turn.toRotationMatrix();
    QVERIFY(f.left->sample().pose.linear().isApprox(rolled, 1e-12));
    QVERIFY(near(at(*f.right), kinematics::Vector3::Zero()) && upright(*f.right));
  }

  void padPedalKeysPressAndReleaseTheirPedals() {
    PadFixture f;
    const std::vector<std::pair<Qt::Key, std::string>> keys = {
        {Qt::Key_Return, "startstop"}, {Qt::Key_C, "clutch"}, {Qt::Key_O, "offset"}, {Qt::Key_N, "snap"}};
    for (const auto& [key, pedal] : keys) {
      QTest::keyPress(f.pad.get(), key);
      QVERIFY2(f.pressed() == std::vector<std::string>{pedal}, pedal.c_str());
      f.pad->refresh();
      QVERIFY(f.pad->shownPressed(pedal));
      if (pedal == "clutch") {
        QTest::qWait(150);
        QVERIFY2(f.pedals.pressed("clutch"), "the clutch stays down while C is held");
      }
      QTest::keyRelease(f.pad.get(), key);
      QVERIFY2(f.pressed().empty(), pedal.c_str());
      f.pad->refresh();
      QVERIFY(!f.pad->shownPressed(pedal));
    }
    QVERIFY(near(at(*f.right), kinematics::Vector3::Zero()) && !f.right->sample().button);
    QCOMPARE(f.estops, 0);
  }

  void padPedalButtonsPressAndShowTheirPedals() {
    PadFixture f;
    for (const std::string pedal : {"startstop", "clutch", "offset", "snap"}) {
      QPushButton* b = f.button(QString::fromStdString("pedal_" + pedal));
      QTest::mousePress(b, Qt::LeftButton);
      QVERIFY2(f.pressed() == std::vector<std::string>{pedal}, pedal.c_str());
      QTest::qWait(100);
      QVERIFY2(f.pad->shownPressed(pedal), "held while the button is held, shown by the refresh timer");
      QTest::mouseRelease(b, Qt::LeftButton);
      QVERIFY(f.pressed().empty());
    }
    f.device.set("clutch", true);
    f.pad->refresh();
    QVERIFY2(f.pad->shownPressed("clutch"), "a press of the real pedal device is shown");
    QVERIFY(!f.pedals.pressed("clutch"));
    f.device.set("clutch", false);
    f.pad->refresh();
    QVERIFY(!f.pad->shownPressed("clutch"));
    QCOMPARE(f.estops, 0);
  }

  void padEmergencyStopButtonAndCtrlSpaceCallBack() {
    PadFixture f;
    QSignalSpy spy(f.pad.get(), &gui::MasterPad::emergencyStopRequested);
    QPushButton* b = f.button("pedal_estop");
    QTest::mousePress(b, Qt::LeftButton);
    QCOMPARE(f.estops, 1);
    QVERIFY(f.pedals.pressed("estop"));
    QTest::mouseRelease(b, Qt::LeftButton);
    QVERIFY(!f.pedals.pressed("estop"));
    QTest::keyPress(f.pad.get(), Qt::Key_Space, Qt::ControlModifier);
    QCOMPARE(f.estops, 2);
    QVERIFY2(!f.right->sample().button, "Ctrl+Space is no stylus button");
    QTest::keyRelease(f.pad.get(), Qt::Key_Space, Qt::ControlModifier);
    QVERIFY(!f.pedals.pressed("estop"));
    QCOMPARE(spy.count(), 2);
  }

  void padCentreReturnsTheActiveStylus() {
    PadFixture f;
    drag(f.area("phantom-right"), Qt::LeftButton, QPoint(50, 50), {QPoint(90, 20)});
    drag(f.area("phantom-right"), Qt::RightButton, QPoint(50, 50), {QPoint(90, 20)});
    QVERIFY(!near(at(*f.right), kinematics::Vector3::Zero()) && !upright(*f.right));
    QTest::mouseClick(f.button("centre"), Qt::LeftButton);
    QVERIFY(near(at(*f.right), kinematics::Vector3::Zero()) && upright(*f.right));
    for (int i = 0; i < 100; ++i) QTest::keyClick(f.pad.get(), Qt::Key_W);
    QVERIFY2(near(at(*f.right), {40.0, 0.0, 0.0}), "the stylus stops at its box");
  }
};

QTEST_MAIN(MasterPadTest)
#include "master_pad_test.moc"
