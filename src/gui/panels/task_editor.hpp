#pragma once
// The task editor of thesis 1.3 (fig. 1.5): a task pattern (eq. 5.4) as tracks of tasklets arranged by drag and
// drop. Tasklet types are dragged from the palette onto a track (and within and between tracks); the end event
// of a tasklet is its delimiter on the track; relations (<, =, !=) join tasklets of different tracks. The editor
// writes task files (schema aramis.task/1, docs/formats/task.md) that skill::loadTask reads: saving checks the
// task with skill::parseTask first and writes nothing when it is refused.
#include <QListWidget>
#include <QWidget>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "aramis/skill/task.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QHBoxLayout;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableWidget;
class QVBoxLayout;

namespace aramis::gui {

// Item data roles of a tasklet item.
enum TaskletRole : int {
  kTypeRole = Qt::UserRole,
  kEndRole,      // event name of docs/formats/task.md, or "synced"
  kEndRefRole,   // synced: uid of the tasklet whose end is copied
  kPartnerRole,  // sync: uid of the 2d tasklet followed
  kMinDurationRole,
  kMinLoopsRole,
  kLoopsAroundRole,
  kStopForceRole,
  kDocRole,
  kUidRole,  // stable identity while the numbering changes with the order
};

class TaskEditor : public QWidget {
 public:
  explicit TaskEditor(QWidget* parent = nullptr);

  // ---- tracks ----
  QListWidget* addTrack(int id, const std::string& name, bool learned, int initial_grip);
  void removeTrack(int id);
  QListWidget* trackList(int id) const;  // null if absent
  QListWidget* palette() const { return palette_; }
  std::vector<int> trackIds() const;

  // ---- tasklets (what a drop does, and the property form) ----
  // Appends a tasklet of `type` ("linear", "2d", ...) to the track; returns its item.
  QListWidgetItem* addTasklet(int track, const std::string& type, int row = -1);
  void setEnd(QListWidgetItem* item, const std::string& event, QListWidgetItem* synced_with = nullptr);
  void setPartner(QListWidgetItem* item, QListWidgetItem* partner);
  QListWidgetItem* tasklet(const std::string& id) const;  // by its current id "1.2"; null if none
  std::string idOf(const QListWidgetItem* item) const;

  // ---- relations ----
  void addRelation(QListWidgetItem* a, const std::string& op, QListWidgetItem* b);
  int relationCount() const;

  // ---- files ----
  void setName(const std::string& name);
  nlohmann::ordered_json toJson() const;
  skill::Task toTask() const;  // toJson through skill::parseTask (ConfigError when refused)
  void save(const std::filesystem::path& file) const;
  void load(const std::filesystem::path& file);
  void setTask(const skill::Task& task);

 private:
  struct TrackUi {
    int id = 0;
    QGroupBox* box = nullptr;
    QLineEdit* name = nullptr;
    QCheckBox* learned = nullptr;
    QComboBox* grip = nullptr;
    QListWidget* list = nullptr;
  };
  void buildUi();
  QVBoxLayout* paletteColumn();
  QHBoxLayout* headRow();
  QHBoxLayout* trackButtons();
  void addRelations(QVBoxLayout* middle);
  QGroupBox* taskletForm();
  void connectTaskletForm();
  void renumber();  // ids and texts after every drop or move
  void select(QListWidgetItem* item);
  void applyForm();
  void fillTaskletCombos();
  QListWidgetItem* byUid(int uid) const;
  const TrackUi* trackOf(const QListWidgetItem* item) const;

  std::vector<TrackUi> tracks_;
  std::vector<std::array<QVariant, 3>> relations_;  // uid a, op, uid b
  nlohmann::json thresholds_ = nlohmann::json::object();
  int next_uid_ = 1;
  bool renumbering_ = false, filling_ = false;
  QListWidgetItem* selected_ = nullptr;

  QListWidget* palette_ = nullptr;
  QVBoxLayout* track_layout_ = nullptr;
  QLineEdit* name_ = nullptr;
  QLineEdit* description_ = nullptr;
  QLabel* selected_label_ = nullptr;
  QComboBox* end_box_ = nullptr;
  QComboBox* end_ref_box_ = nullptr;
  QComboBox* partner_box_ = nullptr;
  QDoubleSpinBox* min_duration_ = nullptr;
  QDoubleSpinBox* min_loops_ = nullptr;
  QSpinBox* loops_around_ = nullptr;
  QDoubleSpinBox* stop_force_ = nullptr;
  QLineEdit* doc_ = nullptr;
  QTableWidget* relation_table_ = nullptr;
  QComboBox* rel_a_ = nullptr;
  QComboBox* rel_op_ = nullptr;
  QComboBox* rel_b_ = nullptr;
  QLabel* message_ = nullptr;
};

}  // namespace aramis::gui
