#pragma once
// The devices view (docs/gui-panels.md "Devices", docs/bringup.md): every device the set-up file's links name
// (robots, masters, the force chain, the pedals) with what it talks to, its set-up key, its state
// (disconnected, connecting, connected, servos on, real time, fault) and its last fault; Connect, Disconnect and
// Simulate per device and Connect all / Disconnect all while the servos are off; Servos on (after a
// confirmation: the arms start from their measured postures) and Servos off; and the emergency stop, always
// enabled. It drives the model's control::Launcher and reads it on a timer.
#include <functional>

#include <QString>
#include <QTimer>
#include <QWidget>

#include "panel_context.hpp"

class QLabel;
class QPushButton;
class QTableWidget;

namespace aramis::gui {

class DevicesPanel : public QWidget {
 public:
  enum Column { kDevice = 0, kKind, kKey, kWhere, kState, kFault, kColumns };
  // Asks the user; true to go on. Default: a modal question box. Tests set their own.
  using Confirm = std::function<bool(const QString& question)>;

  explicit DevicesPanel(const PanelContext& context, QWidget* parent = nullptr);

  void setConfirm(Confirm confirm) { confirm_ = std::move(confirm); }
  void refresh();  // the table and the buttons from the launcher's state (also every 200 ms)

  // The actions behind the buttons (tests call them or click the buttons).
  void connectDevice(int row);
  void disconnectDevice(int row);
  void simulateDevice(int row);
  void connectAll();
  void disconnectAll();
  void servosOn();
  void servosOff();
  void emergencyStop();

  QTableWidget* table() const { return table_; }
  QPushButton* button(const char* name) const;  // "connect-all", "servos-on", "estop", ...
  QString message() const;

 private:
  void buildUi();
  QPushButton* addButton(const QString& text, const char* name, void (DevicesPanel::*action)());
  void rowButtons(int row);
  bool running() const;
  void say(const QString& text);

  PanelContext context_;
  Confirm confirm_;
  QTableWidget* table_ = nullptr;
  QLabel* message_ = nullptr;
  QTimer timer_;
};

}  // namespace aramis::gui
