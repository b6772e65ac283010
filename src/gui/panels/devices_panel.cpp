#include "devices_panel.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/launcher.hpp"
#include "setup_model.hpp"

namespace aramis::gui {

namespace {

constexpr int kRefreshMs = 200;
constexpr int kButtonsColumn = DevicesPanel::kColumns;

QString text(const std::string& s) { return QString::fromStdString(s); }

QColor stateColor(control::DeviceState s) {
  switch (s) {
    case control::DeviceState::Fault: return {0xd0, 0x30, 0x30};
    case control::DeviceState::RealTime: return {0x20, 0x90, 0x40};
    case control::DeviceState::ServosOn:
    case control::DeviceState::Connected: return {0x30, 0x60, 0xb0};
    default: return {0x70, 0x70, 0x70};
  }
}

}  // namespace

DevicesPanel::DevicesPanel(const PanelContext& context, QWidget* parent) : QWidget(parent), context_(context) {
  confirm_ = [this](const QString& question) {
    return QMessageBox::question(this, tr("ARAMIS"), question) == QMessageBox::Yes;
  };
  buildUi();
  connect(&timer_, &QTimer::timeout, this, [this] { refresh(); });
  timer_.start(kRefreshMs);
  refresh();
}

void DevicesPanel::buildUi() {
  auto* layout = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  bar->addWidget(addButton(tr("Connect all"), "connect-all", &DevicesPanel::connectAll));
  bar->addWidget(addButton(tr("Disconnect all"), "disconnect-all", &DevicesPanel::disconnectAll));
  bar->addWidget(addButton(tr("Servos on..."), "servos-on", &DevicesPanel::servosOn));
  bar->addWidget(addButton(tr("Servos off"), "servos-off", &DevicesPanel::servosOff));
  QPushButton* estop = addButton(tr("EMERGENCY STOP"), "estop", &DevicesPanel::emergencyStop);
  estop->setStyleSheet("QPushButton { background: #c02020; color: white; font-weight: bold; }");
  bar->addWidget(estop);
  layout->addLayout(bar);
  table_ = new QTableWidget(0, kColumns + 1, this);
  table_->setHorizontalHeaderLabels(
      {tr("Device"), tr("Kind"), tr("Set-up key"), tr("Talks to"), tr("State"), tr("Last fault"), QString()});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_);
  message_ = new QLabel(this);
  message_->setObjectName("devices-message");
  message_->setWordWrap(true);
  layout->addWidget(message_);
}

QPushButton* DevicesPanel::addButton(const QString& label, const char* name, void (DevicesPanel::*action)()) {
  auto* b = new QPushButton(label, this);
  b->setObjectName(name);
  connect(b, &QPushButton::clicked, this, [this, action] { (this->*action)(); });
  return b;
}

QPushButton* DevicesPanel::button(const char* name) const { return findChild<QPushButton*>(name); }
QString DevicesPanel::message() const { return message_->text(); }
void DevicesPanel::say(const QString& t) {
  message_->setText(t);
  context_.say(t.toStdString());
}

bool DevicesPanel::running() const { return context_.robots != nullptr && context_.robots->controlUnit() != nullptr; }

void DevicesPanel::rowButtons(int row) {
  auto* cell = new QWidget(table_);
  auto* h = new QHBoxLayout(cell);
  h->setContentsMargins(0, 0, 0, 0);
  const auto add = [&](const QString& label, const QString& name, void (DevicesPanel::*action)(int)) {
    auto* b = new QPushButton(label, cell);
    b->setObjectName(name + "-" + QString::number(row));
    connect(b, &QPushButton::clicked, this, [this, action, row] { (this->*action)(row); });
    h->addWidget(b);
  };
  add(tr("Connect"), "connect", &DevicesPanel::connectDevice);
  add(tr("Disconnect"), "disconnect", &DevicesPanel::disconnectDevice);
  add(tr("Simulate"), "simulate", &DevicesPanel::simulateDevice);
  table_->setCellWidget(row, kButtonsColumn, cell);
}

void DevicesPanel::refresh() {
  control::Launcher* launcher = context_.robots ? context_.robots->launcher() : nullptr;
  const std::vector<control::DeviceStatus> devices =
      launcher ? launcher->devices() : std::vector<control::DeviceStatus>{};
  if (table_->rowCount() != static_cast<int>(devices.size())) {
    table_->setRowCount(static_cast<int>(devices.size()));
    for (int r = 0; r < table_->rowCount(); ++r) rowButtons(r);
  }
  const bool on = running();
  for (int r = 0; r < table_->rowCount(); ++r) {
    const control::DeviceStatus& d = devices[static_cast<std::size_t>(r)];
    const QStringList cells{text(d.name),  text(control::toString(d.kind)),  text(d.key),
                            text(d.where), text(control::toString(d.state)), text(d.fault)};
    for (int c = 0; c < kColumns; ++c) {
      auto* item = table_->item(r, c);
      if (item == nullptr) table_->setItem(r, c, item = new QTableWidgetItem);
      item->setText(cells[c]);
    }
    table_->item(r, kState)->setForeground(stateColor(d.state));
    for (QPushButton* b : table_->cellWidget(r, kButtonsColumn)->findChildren<QPushButton*>())
      b->setEnabled(!on && !(b->objectName().startsWith("simulate") && d.simulated));
  }
  for (const char* name : {"connect-all", "disconnect-all", "servos-on"}) button(name)->setEnabled(launcher && !on);
  button("servos-off")->setEnabled(on);
  button("estop")->setEnabled(true);
}

void DevicesPanel::connectDevice(int row) {
  control::Launcher* l = context_.robots ? context_.robots->launcher() : nullptr;
  if (!l || running()) return;
  say(l->connect(static_cast<std::size_t>(row)) ? tr("%1 connected").arg(text(l->device(row).name))
                                                : text(l->device(static_cast<std::size_t>(row)).fault));
  refresh();
}

void DevicesPanel::disconnectDevice(int row) {
  control::Launcher* l = context_.robots ? context_.robots->launcher() : nullptr;
  if (!l || running()) return;
  l->disconnect(static_cast<std::size_t>(row));
  refresh();
}

void DevicesPanel::simulateDevice(int row) {
  control::Launcher* l = context_.robots ? context_.robots->launcher() : nullptr;
  if (!l || running()) return;
  const control::DeviceStatus d = l->device(static_cast<std::size_t>(row));
  if (!confirm_(tr("Run %1 by its simulator instead of %2?").arg(text(d.name), text(d.where)))) return;
  l->simulate(static_cast<std::size_t>(row));
  say(tr("%1 is simulated now").arg(text(d.name)));
  refresh();
}

void DevicesPanel::connectAll() {
  control::Launcher* l = context_.robots ? context_.robots->launcher() : nullptr;
  if (!l || running()) return;
  try {
    l->connectAll();
    say(tr("every device connected"));
  } catch (const std::exception& e) {
    say(text(e.what()));
  }
  refresh();
}

void DevicesPanel::disconnectAll() {
  control::Launcher* l = context_.robots ? context_.robots->launcher() : nullptr;
  if (!l || running()) return;
  l->disconnectAll();
  refresh();
}

void DevicesPanel::servosOn() {
  if (!context_.robots || running()) return;
  if (!confirm_(tr("Switch the servos of every connected robot on? The arms hold their measured postures until "
                   "a motion is played.")))
    return;
  context_.robots->setServos(true);
  say(text(context_.robots->status()));
  refresh();
}

void DevicesPanel::servosOff() {
  if (!context_.robots) return;
  context_.robots->setServos(false);
  say(text(context_.robots->status()));
  refresh();
}

void DevicesPanel::emergencyStop() {
  if (context_.robots)
    if (control::ControlUnit* unit = context_.robots->controlUnit())
      unit->emergencyStop("emergency stop (devices view)");
  say(tr("EMERGENCY STOP"));
  refresh();
}

}  // namespace aramis::gui
