#include "panels/panel_context.hpp"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QString>

namespace aramis::gui {

kinematics::Pose PanelContext::tipOf(int track) const {
  if (current_tip) {
    if (const std::optional<kinematics::Pose> p = current_tip(track)) return *p;
  }
  const model::Track& t = setup.track(track);
  return kinematics::Pose::fromTransform(t.kinematics().tipPose(kinematics::ArmJoints{t.home, {}}));
}

model::SetUp PanelContext::setupWithSceneObjects() const {
  const collision::SceneObjects* objects = sceneObjects();
  return objects == nullptr ? setup : collision::withSceneObjects(setup, objects->objects());
}

bool guarded(QWidget* parent, const QString& what, const std::function<void()>& action) {
  try {
    action();
    return true;
  } catch (const std::exception& e) {
    QMessageBox::warning(parent, what, QString::fromStdString(e.what()));
    return false;
  }
}

QHBoxLayout* taskRow(QWidget* panel, QLineEdit* edit, const std::function<void(const QString&)>& use) {
  auto* row = new QHBoxLayout;
  auto* button = new QPushButton(QObject::tr("Use task"));
  QObject::connect(button, &QPushButton::clicked, panel,
                   [panel, edit, use] { guarded(panel, QObject::tr("Task"), [&] { use(edit->text()); }); });
  row->addWidget(new QLabel(QObject::tr("Task")));
  row->addWidget(edit, 1);
  row->addWidget(button);
  return row;
}

QHBoxLayout* fileRow(QWidget* panel, QLineEdit* edit, const QString& title, const QString& filter,
                     const std::function<void(const QString&)>& chosen) {
  auto* row = new QHBoxLayout;
  auto* browse = new QPushButton(QObject::tr("..."));
  QObject::connect(browse, &QPushButton::clicked, panel, [panel, title, filter, chosen] {
    const QString f = QFileDialog::getOpenFileName(panel, title, {}, filter);
    if (!f.isEmpty()) chosen(f);
  });
  row->addWidget(edit, 1);
  row->addWidget(browse);
  return row;
}

}  // namespace aramis::gui
