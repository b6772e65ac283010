#include "master_pad.hpp"

#include <QEvent>
#include <QFocusEvent>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>

namespace aramis::gui {

// One master's pad: chooses its master on a click or wheel, reports drags (left or right button) in pixels and
// wheel turns in eighths of a degree, and draws where the stylus is within its box.
class MasterPadArea final : public QWidget {
 public:
  struct Callbacks {
    std::function<void()> chosen;
    std::function<void(Qt::MouseButton, QPoint)> dragged;
    std::function<void(int)> wheeled;
  };
  MasterPadArea(const PadMaster& master, Callbacks callbacks, QWidget* parent)
      : QWidget(parent), master_(master), callbacks_(std::move(callbacks)) {
    setObjectName(QString::fromStdString("pad_" + master.name));
    setMinimumSize(240, 180);
    setFocusPolicy(Qt::NoFocus);
    setCursor(Qt::OpenHandCursor);
  }
  void setActive(bool active) {
    active_ = active;
    update();
  }

 protected:
  void mousePressEvent(QMouseEvent* e) override {
    callbacks_.chosen();
    if (e->button() == Qt::LeftButton || e->button() == Qt::RightButton) {
      held_ = e->button();
      last_ = e->pos();
    }
    e->accept();
  }
  void mouseMoveEvent(QMouseEvent* e) override {
    if (held_ == Qt::NoButton || !(e->buttons() & held_)) return;
    const QPoint delta = e->pos() - last_;
    last_ = e->pos();
    if (!delta.isNull()) callbacks_.dragged(held_, delta);
    e->accept();
  }
  void mouseReleaseEvent(QMouseEvent* e) override {
    if (e->button() == held_) held_ = Qt::NoButton;
    e->accept();
  }
  void wheelEvent(QWheelEvent* e) override {
    callbacks_.chosen();
    callbacks_.wheeled(e->angleDelta().y());
    e->accept();
  }
  void paintEvent(QPaintEvent*) override;

 private:
  PadMaster master_;
  Callbacks callbacks_;
  bool active_ = false;
  Qt::MouseButton held_ = Qt::NoButton;
  QPoint last_;
};

void MasterPadArea::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), active_ ? QColor(232, 240, 255) : QColor(240, 240, 240));
  p.setPen(QPen(active_ ? QColor(30, 90, 200) : QColor(150, 150, 150), active_ ? 3 : 1));
  p.drawRect(rect().adjusted(1, 1, -2, -2));
  const hal::StylusSample s = master_.stylus->sample();
  const kinematics::Vector3 box = master_.stylus->halfExtent();
  const kinematics::Vector3 at = s.pose.translation();
  // The pad's plane: -y_P to the right, z_P up; depth x_P as a bar on the right edge.
  const QRectF plane = QRectF(rect()).adjusted(12, 24, -28, -12);
  const double u = (-at.y() / box.y() + 1.0) / 2.0, v = (1.0 - at.z() / box.z()) / 2.0;
  const QPointF marker(plane.left() + u * plane.width(), plane.top() + v * plane.height());
  p.setPen(QPen(QColor(120, 120, 120), 1, Qt::DashLine));
  p.drawRect(plane);
  p.setPen(QPen(Qt::black, 2));
  p.setBrush(s.button ? QColor(220, 60, 60) : QColor(255, 255, 255));
  p.drawEllipse(marker, 7, 7);
  const QRectF bar(rect().right() - 20, plane.top(), 8, plane.height());
  p.setBrush(Qt::NoBrush);
  p.setPen(QColor(120, 120, 120));
  p.drawRect(bar);
  const double depth = (1.0 - at.x() / box.x()) / 2.0;
  p.fillRect(QRectF(bar.left(), bar.top() + depth * bar.height() - 2, bar.width(), 4), QColor(30, 90, 200));
  p.setPen(Qt::black);
  p.drawText(QPointF(10, 16), QString::fromStdString(master_.name) + (active_ ? tr("  (active)") : QString()));
}

namespace {

struct PedalKey {
  const char* pedal;
  int key;
  const char* label;
};
// Keys of the pedals held while the key is held (the e-stop is Ctrl+Space, handled apart).
constexpr PedalKey kPadPedalKeys[] = {{hal::kPedalStartStop, Qt::Key_Return, "startstop (Return)"},
                                      {hal::kPedalClutch, Qt::Key_C, "clutch (C, held)"},
                                      {hal::kPedalOffset, Qt::Key_O, "offset (O)"},
                                      {hal::kPedalSnap, Qt::Key_N, "snap (N)"},
                                      {hal::kPedalSkill, Qt::Key_K, "skill (K)"}};

const char* padPedalOfKey(int key) {
  if (key == Qt::Key_Enter) key = Qt::Key_Return;
  for (const PedalKey& k : kPadPedalKeys)
    if (k.key == key) return k.pedal;
  return nullptr;
}

QString padPedalLabel(const std::string& pedal) {
  if (pedal == hal::kPedalEmergencyStop) return QObject::tr("EMERGENCY STOP (Ctrl+Space)");
  for (const PedalKey& k : kPadPedalKeys)
    if (pedal == k.pedal) return QString::fromUtf8(k.label);
  return QString::fromStdString(pedal);
}

bool padHasName(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

}  // namespace

MasterPad::MasterPad(std::vector<PadMaster> masters, hal::MemoryFootPedals& pedals, std::function<void()> on_estop,
                     const hal::FootPedals* device, MasterPadOptions options, QWidget* parent)
    : QWidget(parent),
      masters_(std::move(masters)),
      pedals_(pedals),
      on_estop_(std::move(on_estop)),
      device_(device),
      options_(std::move(options)) {
  for (const PadMaster& m : masters_)
    if (!m.stylus) throw std::invalid_argument("MasterPad: master " + m.name + " has no HandStylus");
  setObjectName("master-pad");
  setFocusPolicy(Qt::StrongFocus);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildPadAreas(), 1);
  layout->addWidget(buildPedals());
  refresh_timer_ = new QTimer(this);
  connect(refresh_timer_, &QTimer::timeout, this, [this] { refresh(); });
  refresh_timer_->start(options_.refresh_ms);
  if (options_.space_navigator && !masters_.empty()) {
    spacenav_ = std::make_unique<hal::SpaceNavigator>(options_.spacenav);
    spacenav_->open();
    spacenav_clock_.start();
    spacenav_retry_.start();
    spacenav_timer_ = new QTimer(this);
    connect(spacenav_timer_, &QTimer::timeout, this, [this] { pollSpaceNavigator(); });
    spacenav_timer_->start(options_.spacenav_poll_ms);
  }
  setActiveMaster(0);
  refresh();
}

MasterPad::~MasterPad() = default;

QWidget* MasterPad::buildPadAreas() {
  auto* box = new QWidget(this);
  auto* row = new QHBoxLayout(box);
  for (std::size_t i = 0; i < masters_.size(); ++i) {
    auto* column = new QVBoxLayout;
    MasterPadArea::Callbacks c{[this, i] { setActiveMaster(i); },
                               [this, i](Qt::MouseButton b, QPoint d) { dragged(i, b, d); },
                               [this, i](int eighths) { wheeled(i, eighths); }};
    auto* area = new MasterPadArea(masters_[i], std::move(c), box);
    auto* position = new QLabel(box);
    position->setObjectName(QString("position_%1").arg(i));
    areas_.push_back(area);
    positions_.push_back(position);
    column->addWidget(area, 1);
    column->addWidget(position);
    row->addLayout(column, 1);
  }
  auto* side = new QVBoxLayout;
  auto* centre = new QPushButton(tr("centre"), box);
  centre->setObjectName("centre");
  centre->setFocusPolicy(Qt::NoFocus);
  centre->setToolTip(tr("Return the active stylus to the workspace centre (rest pose)"));
  connect(centre, &QPushButton::clicked, this, [this] { centreActive(); });
  spacenav_label_ = new QLabel(box);
  spacenav_label_->setObjectName("spacenav");
  spacenav_label_->setWordWrap(true);
  side->addWidget(centre);
  side->addWidget(spacenav_label_);
  side->addStretch(1);
  row->addLayout(side);
  return box;
}

QWidget* MasterPad::buildPedals() {
  auto* box = new QWidget(this);
  auto* row = new QHBoxLayout(box);
  for (const std::string& name : pedals_.names()) {
    auto* b = new QPushButton(padPedalLabel(name), box);
    b->setObjectName(QString::fromStdString("pedal_" + name));
    b->setFocusPolicy(Qt::NoFocus);
    b->setProperty("pedalDown", false);
    if (name == hal::kPedalEmergencyStop) {
      b->setStyleSheet("QPushButton { background: #c00; color: white; font-weight: bold; padding: 6px; }");
      connect(b, &QPushButton::pressed, this, [this] { emergencyStop(true); });
      connect(b, &QPushButton::released, this, [this] { emergencyStop(false); });
    } else {
      connect(b, &QPushButton::pressed, this, [this, name] { setPedal(name, true); });
      connect(b, &QPushButton::released, this, [this, name] { setPedal(name, false); });
    }
    pedal_buttons_[name] = b;
    row->addWidget(b);
  }
  return box;
}

void MasterPad::setActiveMaster(std::size_t index) {
  if (index >= masters_.size()) return;
  if (index != active_ && button_held_) {
    active().setButton(false);  // the old master lets its button go
    button_held_ = false;
  }
  const bool changed = index != active_;
  active_ = index;
  for (std::size_t i = 0; i < areas_.size(); ++i) areas_[i]->setActive(i == active_);
  refresh();
  if (changed) Q_EMIT activeMasterChanged(static_cast<int>(active_));
}

void MasterPad::centreActive() {
  if (masters_.empty()) return;
  active().centre();
  refresh();
}

void MasterPad::dragged(std::size_t master, Qt::MouseButton button, QPoint delta) {
  hal::HandStylus& s = *masters_.at(master).stylus;
  const double dx = delta.x(), up = -delta.y();  // screen y grows downwards
  if (button == Qt::LeftButton) s.moveBy(kinematics::Vector3(0.0, -dx, up) * options_.mm_per_pixel);
  if (button == Qt::RightButton) s.rotateBy(kinematics::Vector3(0.0, -up, -dx) * options_.rad_per_pixel);
  refresh();
}

void MasterPad::wheeled(std::size_t master, int eighths) {
  masters_.at(master).stylus->moveBy(kinematics::Vector3(eighths / 120.0 * options_.mm_per_step, 0.0, 0.0));
  refresh();
}

void MasterPad::setPedal(const std::string& pedal, bool down) {
  if (!padHasName(pedals_.names(), pedal) || pedals_.pressed(pedal) == down) return;
  pedals_.set(pedal, down);
  refresh();
  Q_EMIT pedalChanged(QString::fromStdString(pedal), down);
}

void MasterPad::emergencyStop(bool down) {
  setPedal(hal::kPedalEmergencyStop, down);
  if (!down) return;
  if (on_estop_) on_estop_();
  Q_EMIT emergencyStopRequested();
}

bool MasterPad::event(QEvent* e) {
  if (e->type() == QEvent::KeyPress) {
    const auto* k = static_cast<QKeyEvent*>(e);
    if ((k->key() == Qt::Key_Tab || k->key() == Qt::Key_Backtab) && !masters_.empty()) {
      const std::size_t n = masters_.size();
      setActiveMaster(k->key() == Qt::Key_Tab ? (active_ + 1) % n : (active_ + n - 1) % n);
      return true;
    }
  }
  return QWidget::event(e);
}

bool MasterPad::handleMotionKey(int key) {
  if (masters_.empty()) return false;
  const double step = options_.mm_per_step, roll = options_.roll_step_rad;
  switch (key) {
    case Qt::Key_PageUp:
    case Qt::Key_W: active().moveBy({step, 0.0, 0.0}); break;
    case Qt::Key_PageDown:
    case Qt::Key_S: active().moveBy({-step, 0.0, 0.0}); break;
    case Qt::Key_Q: active().rotateBy({-roll, 0.0, 0.0}); break;
    case Qt::Key_E: active().rotateBy({roll, 0.0, 0.0}); break;
    default: return false;
  }
  refresh();
  return true;
}

bool MasterPad::handleHeldKey(int key, bool down) {
  if (key == Qt::Key_Space && !masters_.empty()) {
    button_held_ = down;
    active().setButton(down);
    refresh();
    return true;
  }
  if (const char* pedal = padPedalOfKey(key)) {
    setPedal(pedal, down);
    return true;
  }
  return false;
}

void MasterPad::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Space && (e->modifiers() & Qt::ControlModifier)) {
    if (!e->isAutoRepeat()) {
      estop_key_held_ = true;
      emergencyStop(true);
    }
    return e->accept();
  }
  if (handleMotionKey(e->key())) return e->accept();
  if (e->isAutoRepeat() && (e->key() == Qt::Key_Space || padPedalOfKey(e->key()))) return e->accept();
  if (handleHeldKey(e->key(), true)) return e->accept();
  QWidget::keyPressEvent(e);
}

void MasterPad::keyReleaseEvent(QKeyEvent* e) {
  if (e->isAutoRepeat()) return e->accept();
  if (e->key() == Qt::Key_Space && estop_key_held_) {
    estop_key_held_ = false;
    emergencyStop(false);
    return e->accept();
  }
  if (handleHeldKey(e->key(), false)) return e->accept();
  QWidget::keyReleaseEvent(e);
}

void MasterPad::focusOutEvent(QFocusEvent* e) {
  if (button_held_) handleHeldKey(Qt::Key_Space, false);
  for (const PedalKey& k : kPadPedalKeys) setPedal(k.pedal, false);
  if (estop_key_held_) setPedal(hal::kPedalEmergencyStop, false);
  estop_key_held_ = false;
  QWidget::focusOutEvent(e);
}

void MasterPad::pollSpaceNavigator() {
  const double elapsed = static_cast<double>(spacenav_clock_.restart()) / 1000.0;
  if (!spacenav_->connected()) {
    if (spacenav_retry_.elapsed() < options_.spacenav_retry_ms) return;
    spacenav_retry_.restart();
    if (!spacenav_->open()) return;
  }
  if (spacenav_->poll(active(), elapsed) > 0 || spacenav_->deflection() != std::array<int, 6>{}) refresh();
}

bool MasterPad::spaceNavigatorConnected() const { return spacenav_ && spacenav_->connected(); }

QString MasterPad::spaceNavigatorStatus() const {
  if (!spacenav_) return {};
  return spacenav_->connected() ? tr("3D mouse: connected (drives the active master)")
                                : tr("3D mouse: ") + QString::fromStdString(spacenav_->fault());
}

bool MasterPad::shownPressed(const std::string& pedal) const {
  const auto it = pedal_buttons_.find(pedal);
  return it != pedal_buttons_.end() && it->second->property("pedalDown").toBool();
}

QString MasterPad::positionText(std::size_t master) const {
  return master < positions_.size() ? positions_[master]->text() : QString();
}

void MasterPad::refresh() {
  for (std::size_t i = 0; i < masters_.size(); ++i) {
    const hal::StylusSample s = masters_[i].stylus->sample();
    const kinematics::Vector3 p = s.pose.translation();
    positions_[i]->setText(QString("%1%2: x %3  y %4  z %5 mm, button %6")
                               .arg(QString::fromStdString(masters_[i].name), i == active_ ? tr(" (active)") : "")
                               .arg(p.x(), 0, 'f', 1)
                               .arg(p.y(), 0, 'f', 1)
                               .arg(p.z(), 0, 'f', 1)
                               .arg(s.button ? tr("down") : tr("up")));
    areas_[i]->update();
  }
  const std::vector<std::string> device_names = device_ ? device_->names() : std::vector<std::string>{};
  for (auto& [name, button] : pedal_buttons_) {
    const bool down = pedals_.pressed(name) || (padHasName(device_names, name) && device_->pressed(name));
    if (button->property("pedalDown").toBool() == down) continue;
    button->setProperty("pedalDown", down);
    if (name != hal::kPedalEmergencyStop)
      button->setStyleSheet(down ? "QPushButton { background: #3a3; color: white; font-weight: bold; }" : "");
  }
  if (spacenav_label_) spacenav_label_->setText(spaceNavigatorStatus());
}

}  // namespace aramis::gui
