#pragma once
// The master pad (docs/gui-panels.md "Master pad"): operating the console without hardware. One pad area per
// hand-driven master (its hal::HandStylus, the stylus of a simulated PHANToM, hal/hand_stylus.hpp), on-screen
// pedal buttons and keys that press the pedals of a hal::MemoryFootPedals, and an optional 3D mouse through
// spacenavd (hal::SpaceNavigator) driving the active master.
//
// Axes (frame P of the PHANToM, the user in front of the console facing +x_P with z_P up, so the user's right is
// -y_P): a left drag moves the stylus in the pad's plane, dx pixels to the right by -y_P * dx * mm_per_pixel and
// dy pixels up by +z_P * dy * mm_per_pixel; the wheel (one notch), PageUp/PageDown and W/S move it in depth by
// +x_P (away from the user) or -x_P times mm_per_step; a right drag turns it (yaw about z_P by -dx * rad_per_pixel:
// the stylus turns right; pitch about -y_P by dy * rad_per_pixel: the tip goes up); Q/E roll it about -x_P / +x_P
// by roll_step_rad; Space (held) holds the stylus button. Tab (or a click into a pad area) chooses the active master.
// Pedals: Return startstop, C clutch, O offset, N snap, each held while the key is held; Ctrl+Space or the red
// button: the e-stop callback (and the estop pedal while held). Every key press of a held key (autorepeat) is
// ignored except for the depth keys, which repeat.
//
// Threads: the GUI thread only; the HandStylus it writes is read by the PHANToM threads, the pedal set by the
// teleoperation loop (both are thread-safe).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QElapsedTimer>
#include <QPoint>
#include <QWidget>

#include "aramis/hal/hand_stylus.hpp"
#include "aramis/hal/simulated_pedals.hpp"
#include "aramis/hal/space_navigator.hpp"

class QLabel;
class QPushButton;
class QTimer;

namespace aramis::gui {

struct PadMaster {
  std::string name;  // "phantom-right", "phantom-left"
  std::shared_ptr<hal::HandStylus> stylus;
};

struct MasterPadOptions {
  double mm_per_pixel = 0.1;           // left drag
  double mm_per_step = 1.0;            // one wheel notch (120 eighths of a degree), PageUp/PageDown, W/S
  double rad_per_pixel = 0.005;        // right drag
  double roll_step_rad = 0.05;         // Q, E (about 2.9 deg)
  int refresh_ms = 50;                 // positions and pedal states shown
  bool space_navigator = true;         // drive the active master by spacenavd where it runs
  hal::SpaceNavigatorConfig spacenav;  // socket and scales (docs/protocols/spacenav.md)
  int spacenav_poll_ms = 20;           // poll period; a reconnect is tried every spacenav_retry_ms
  int spacenav_retry_ms = 3000;
};

class MasterPadArea;

class MasterPad : public QWidget {
  Q_OBJECT

 public:
  // `masters`: the hand-driven masters (none is allowed: pedals only); every stylus non-null. `pedals`: the pedal
  // set the buttons and keys press (its names: hal::consolePedals(); a pedal it lacks gets no button). `device`: a
  // real pedal device whose presses the buttons show as well (display only). `on_estop`: called on the e-stop
  // button and Ctrl+Space.
  MasterPad(std::vector<PadMaster> masters, hal::MemoryFootPedals& pedals, std::function<void()> on_estop,
            const hal::FootPedals* device = nullptr, MasterPadOptions options = {}, QWidget* parent = nullptr);
  ~MasterPad() override;

  std::size_t masterCount() const { return masters_.size(); }
  std::size_t activeMaster() const { return active_; }
  void setActiveMaster(std::size_t index);  // ignored past the masters
  void centreActive();                      // the "centre" button: the active stylus to the rest pose
  const MasterPadOptions& options() const { return options_; }

  // What the pad shows: a pedal button's pressed state (memory or device) and a master's position line.
  bool shownPressed(const std::string& pedal) const;
  QString positionText(std::size_t master) const;
  // The 3D mouse: connected to spacenavd, or why not ("" when not asked for).
  bool spaceNavigatorConnected() const;
  QString spaceNavigatorStatus() const;
  void refresh();  // also on its timer

 Q_SIGNALS:
  void activeMasterChanged(int index);
  void pedalChanged(const QString& pedal, bool down);
  void emergencyStopRequested();

 protected:
  bool event(QEvent* e) override;  // Tab / Backtab switch masters instead of moving the focus
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;
  void focusOutEvent(QFocusEvent* e) override;  // releases what the keys hold

 private:
  QWidget* buildPadAreas();
  QWidget* buildPedals();
  void setPedal(const std::string& pedal, bool down);
  void emergencyStop(bool down);
  bool handleMotionKey(int key);
  bool handleHeldKey(int key, bool down);
  void pollSpaceNavigator();
  void dragged(std::size_t master, Qt::MouseButton button, QPoint delta);
  void wheeled(std::size_t master, int eighths);
  hal::HandStylus& active() const { return *masters_[active_].stylus; }

  std::vector<PadMaster> masters_;
  hal::MemoryFootPedals& pedals_;
  std::function<void()> on_estop_;
  const hal::FootPedals* device_;
  MasterPadOptions options_;
  std::size_t active_ = 0;
  bool button_held_ = false;     // Space
  bool estop_key_held_ = false;  // Ctrl+Space
  std::vector<MasterPadArea*> areas_;
  std::vector<QLabel*> positions_;
  std::map<std::string, QPushButton*> pedal_buttons_;
  QLabel* spacenav_label_ = nullptr;
  QTimer* refresh_timer_ = nullptr;
  QTimer* spacenav_timer_ = nullptr;
  std::unique_ptr<hal::SpaceNavigator> spacenav_;
  QElapsedTimer spacenav_clock_;
  QElapsedTimer spacenav_retry_;
};

}  // namespace aramis::gui
