#include "panels/task_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <fstream>

#include "aramis/io/csv.hpp"
#include "aramis/model/config_error.hpp"
#include "panels/panel_context.hpp"

namespace aramis::gui {

namespace {

const QStringList kTypes = {"linear", "2d", "force", "sync", "release"};
const QStringList kEvents = {"cluster", "grip_open", "grip_close", "turning_point", "recording_end", "none", "synced"};
const QStringList kOps = {"<", "=", "!="};

QListWidget* makeTrackList() {
  auto* list = new QListWidget;
  list->setFlow(QListView::LeftToRight);
  list->setWrapping(false);
  list->setDragDropMode(QAbstractItemView::DragDrop);
  list->setDefaultDropAction(Qt::MoveAction);
  list->setDropIndicatorShown(true);
  list->setSpacing(3);
  list->setMinimumHeight(56);
  list->setMaximumHeight(64);
  return list;
}

QString opOf(skill::RelationKind k) {
  return k == skill::RelationKind::kBefore ? "<" : k == skill::RelationKind::kSame ? "=" : "!=";
}

nlohmann::json thresholdsJson(const skill::Thresholds& t) {
  return {{"cluster_radius_mm", t.cluster_radius_mm},
          {"cluster_min_s", t.cluster_min_s},
          {"turn_runs", t.turn_runs},
          {"turn_disturbances", t.turn_disturbances},
          {"turn_step_mm", t.turn_step_mm},
          {"turn_epsilon_rad", t.turn_epsilon_rad},
          {"tremor_sigma_s", t.tremor_sigma_s},
          {"resample_dt_s", t.resample_dt_s},
          {"grip_level", t.grip_level},
          {"plane_rms_mm", t.plane_rms_mm},
          {"linear_max_deviation", t.linear_max_deviation},
          {"sync_tolerance_s", t.sync_tolerance_s},
          {"before_tolerance_s", t.before_tolerance_s},
          {"initial_hold_s", t.initial_hold_s},
          {"resample_points", t.resample_points}};
}

}  // namespace

TaskEditor::TaskEditor(QWidget* parent) : QWidget(parent) { buildUi(); }

void TaskEditor::buildUi() {
  auto* layout = new QHBoxLayout(this);
  layout->addLayout(paletteColumn());
  auto* middle = new QVBoxLayout;
  middle->addLayout(headRow());
  auto* tracks = new QWidget;
  track_layout_ = new QVBoxLayout(tracks);
  track_layout_->addStretch();
  auto* scroll = new QScrollArea;
  scroll->setWidget(tracks);
  scroll->setWidgetResizable(true);
  middle->addWidget(scroll, 1);
  middle->addLayout(trackButtons());
  addRelations(middle);
  message_ = new QLabel;
  message_->setObjectName("task_message");
  message_->setWordWrap(true);
  middle->addWidget(message_);
  layout->addLayout(middle, 1);
  layout->addWidget(taskletForm());
}

// The tasklet types to drag onto a track.
QVBoxLayout* TaskEditor::paletteColumn() {
  auto* left = new QVBoxLayout;
  left->addWidget(new QLabel(tr("Tasklets (drag onto a track)")));
  palette_ = new QListWidget;
  palette_->setObjectName("palette");
  palette_->setDragDropMode(QAbstractItemView::DragOnly);
  palette_->setDefaultDropAction(Qt::CopyAction);
  palette_->setMaximumWidth(150);
  for (const QString& t : kTypes) {
    auto* item = new QListWidgetItem(t, palette_);
    item->setData(kTypeRole, t);
    item->setData(kEndRole, t == "release" ? "grip_open" : "cluster");
    item->setData(kUidRole, 0);
  }
  left->addWidget(palette_);
  return left;
}

// The task's name and description.
QHBoxLayout* TaskEditor::headRow() {
  auto* head = new QHBoxLayout;
  name_ = new QLineEdit("new-task");
  description_ = new QLineEdit;
  head->addWidget(new QLabel(tr("Task")));
  head->addWidget(name_);
  head->addWidget(new QLabel(tr("Description")));
  head->addWidget(description_, 1);
  return head;
}

// Add track, Save..., Load...
QHBoxLayout* TaskEditor::trackButtons() {
  auto* track_buttons = new QHBoxLayout;
  auto* add_track = new QPushButton(tr("Add track"));
  connect(add_track, &QPushButton::clicked, this, [this] {
    for (int id = 1; id <= 4; ++id)
      if (!trackList(id)) return void(addTrack(id, "", true, 0));
  });
  auto* save_button = new QPushButton(tr("Save..."));
  connect(save_button, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save task"), {}, tr("Tasks (*.json)"));
    if (!f.isEmpty()) guarded(this, tr("Save task"), [&] { save(f.toStdString()); });
  });
  auto* load_button = new QPushButton(tr("Load..."));
  connect(load_button, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Load task"), {}, tr("Tasks (*.json)"));
    if (!f.isEmpty()) guarded(this, tr("Load task"), [&] { load(f.toStdString()); });
  });
  track_buttons->addWidget(add_track);
  track_buttons->addWidget(save_button);
  track_buttons->addWidget(load_button);
  track_buttons->addStretch();
  return track_buttons;
}

// The relations between tracks: the table and the row that adds or removes one.
void TaskEditor::addRelations(QVBoxLayout* middle) {
  relation_table_ = new QTableWidget(0, 3);
  relation_table_->setHorizontalHeaderLabels({tr("tasklet"), tr("relation"), tr("tasklet")});
  relation_table_->horizontalHeader()->setStretchLastSection(true);
  relation_table_->setMaximumHeight(130);
  middle->addWidget(new QLabel(tr("Relations between tracks")));
  middle->addWidget(relation_table_);
  auto* rel_row = new QHBoxLayout;
  rel_a_ = new QComboBox;
  rel_op_ = new QComboBox;
  rel_op_->addItems(kOps);
  rel_b_ = new QComboBox;
  auto* add_rel = new QPushButton(tr("Add relation"));
  connect(add_rel, &QPushButton::clicked, this, [this] {
    addRelation(byUid(rel_a_->currentData().toInt()), rel_op_->currentText().toStdString(),
                byUid(rel_b_->currentData().toInt()));
  });
  auto* del_rel = new QPushButton(tr("Remove relation"));
  connect(del_rel, &QPushButton::clicked, this, [this] {
    const int row = relation_table_->currentRow();
    if (row < 0) return;
    relations_.erase(relations_.begin() + row);
    renumber();
  });
  for (QWidget* w : std::initializer_list<QWidget*>{rel_a_, rel_op_, rel_b_, add_rel, del_rel}) rel_row->addWidget(w);
  middle->addLayout(rel_row);
}

// The selected tasklet's end event, sync partner and thresholds.
QGroupBox* TaskEditor::taskletForm() {
  auto* form_box = new QGroupBox(tr("Tasklet"));
  auto* form = new QFormLayout(form_box);
  selected_label_ = new QLabel(tr("(none selected)"));
  end_box_ = new QComboBox;
  end_box_->addItems(kEvents);
  end_ref_box_ = new QComboBox;
  partner_box_ = new QComboBox;
  min_duration_ = new QDoubleSpinBox;
  min_duration_->setRange(0.0, 100.0);
  min_duration_->setValue(0.1);
  min_loops_ = new QDoubleSpinBox;
  min_loops_->setRange(0.0, 20.0);
  loops_around_ = new QSpinBox;
  loops_around_->setRange(0, 4);
  stop_force_ = new QDoubleSpinBox;
  stop_force_->setRange(0.0, 50.0);
  doc_ = new QLineEdit;
  form->addRow(tr("Tasklet"), selected_label_);
  form->addRow(tr("End event"), end_box_);
  form->addRow(tr("Synced with"), end_ref_box_);
  form->addRow(tr("Partner (sync)"), partner_box_);
  form->addRow(tr("Min. duration [s]"), min_duration_);
  form->addRow(tr("Min. loops (2d)"), min_loops_);
  form->addRow(tr("Loops around track"), loops_around_);
  form->addRow(tr("Stop force [N]"), stop_force_);
  form->addRow(tr("Doc"), doc_);
  connectTaskletForm();
  return form_box;
}

void TaskEditor::connectTaskletForm() {
  connect(end_box_, &QComboBox::currentTextChanged, this, [this] { applyForm(); });
  connect(end_ref_box_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { applyForm(); });
  connect(partner_box_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { applyForm(); });
  for (QDoubleSpinBox* s : {min_duration_, min_loops_, stop_force_})
    connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { applyForm(); });
  connect(loops_around_, qOverload<int>(&QSpinBox::valueChanged), this, [this] { applyForm(); });
  connect(doc_, &QLineEdit::editingFinished, this, [this] { applyForm(); });
}

QListWidget* TaskEditor::addTrack(int id, const std::string& name, bool learned, int initial_grip) {
  if (id < 1 || id > 4)
    throw model::ConfigError("track " + std::to_string(id) + ": must be 1..4 (docs/formats/trajectory.md)");
  if (trackList(id)) throw model::ConfigError("track " + std::to_string(id) + " is already in the task");
  TrackUi t;
  t.id = id;
  t.box = new QGroupBox(tr("Track %1").arg(id));
  auto* l = new QVBoxLayout(t.box);
  auto* head = new QHBoxLayout;
  t.name = new QLineEdit(QString::fromStdString(name));
  t.name->setPlaceholderText(tr("name"));
  t.learned = new QCheckBox(tr("learned"));
  t.learned->setChecked(learned);
  t.grip = new QComboBox;
  t.grip->addItems({tr("initially open"), tr("initially closed")});
  t.grip->setCurrentIndex(initial_grip);
  auto* remove = new QPushButton(tr("Remove"));
  connect(remove, &QPushButton::clicked, this, [this, id] { removeTrack(id); });
  for (QWidget* w : std::initializer_list<QWidget*>{t.name, t.learned, t.grip, remove}) head->addWidget(w);
  l->addLayout(head);
  t.list = makeTrackList();
  t.list->setObjectName(QString("track_%1").arg(id));
  l->addWidget(t.list);
  QAbstractItemModel* model = t.list->model();
  const auto later = [this] {
    if (!renumbering_) QTimer::singleShot(0, this, [this] { renumber(); });
  };
  connect(model, &QAbstractItemModel::rowsInserted, this, later);
  connect(model, &QAbstractItemModel::rowsRemoved, this, later);
  connect(model, &QAbstractItemModel::rowsMoved, this, later);
  connect(t.list, &QListWidget::currentItemChanged, this, [this](QListWidgetItem* item) {
    if (item) select(item);
  });
  // Tracks stay sorted by id.
  const auto pos =
      std::lower_bound(tracks_.begin(), tracks_.end(), id, [](const TrackUi& a, int b) { return a.id < b; });
  track_layout_->insertWidget(static_cast<int>(pos - tracks_.begin()), t.box);
  tracks_.insert(pos, t);
  renumber();
  return t.list;
}

void TaskEditor::removeTrack(int id) {
  const auto it = std::find_if(tracks_.begin(), tracks_.end(), [id](const TrackUi& t) { return t.id == id; });
  if (it == tracks_.end()) return;
  if (selected_ && trackOf(selected_) == &*it) selected_ = nullptr;
  QGroupBox* box = it->box;
  tracks_.erase(it);
  box->deleteLater();
  box->hide();
  renumber();
}

QListWidget* TaskEditor::trackList(int id) const {
  for (const TrackUi& t : tracks_)
    if (t.id == id) return t.list;
  return nullptr;
}

std::vector<int> TaskEditor::trackIds() const {
  std::vector<int> ids;
  for (const TrackUi& t : tracks_) ids.push_back(t.id);
  return ids;
}

QListWidgetItem* TaskEditor::addTasklet(int track, const std::string& type, int row) {
  QListWidget* list = trackList(track);
  if (!list) throw model::ConfigError("no track " + std::to_string(track) + " in the task");
  if (!kTypes.contains(QString::fromStdString(type))) throw model::ConfigError("unknown tasklet type '" + type + "'");
  auto* item = new QListWidgetItem;
  item->setData(kTypeRole, QString::fromStdString(type));
  item->setData(kEndRole, type == "release" ? "grip_open" : "cluster");
  item->setData(kUidRole, next_uid_++);
  renumbering_ = true;
  list->insertItem(row < 0 ? list->count() : row, item);
  renumbering_ = false;
  renumber();
  return item;
}

void TaskEditor::setEnd(QListWidgetItem* item, const std::string& event, QListWidgetItem* synced_with) {
  item->setData(kEndRole, QString::fromStdString(event));
  item->setData(kEndRefRole, synced_with ? synced_with->data(kUidRole) : QVariant());
  renumber();
}

void TaskEditor::setPartner(QListWidgetItem* item, QListWidgetItem* partner) {
  item->setData(kPartnerRole, partner ? partner->data(kUidRole) : QVariant());
  renumber();
}

const TaskEditor::TrackUi* TaskEditor::trackOf(const QListWidgetItem* item) const {
  for (const TrackUi& t : tracks_)
    if (item && item->listWidget() == t.list) return &t;
  return nullptr;
}

std::string TaskEditor::idOf(const QListWidgetItem* item) const {
  const TrackUi* t = trackOf(item);
  if (!t) return "?";
  return std::to_string(t->id) + "." + std::to_string(t->list->row(item) + 1);
}

QListWidgetItem* TaskEditor::tasklet(const std::string& id) const {
  for (const TrackUi& t : tracks_)
    for (int i = 0; i < t.list->count(); ++i)
      if (idOf(t.list->item(i)) == id) return t.list->item(i);
  return nullptr;
}

QListWidgetItem* TaskEditor::byUid(int uid) const {
  for (const TrackUi& t : tracks_)
    for (int i = 0; i < t.list->count(); ++i)
      if (t.list->item(i)->data(kUidRole).toInt() == uid) return t.list->item(i);
  return nullptr;
}

void TaskEditor::addRelation(QListWidgetItem* a, const std::string& op, QListWidgetItem* b) {
  if (!a || !b) return;
  if (!kOps.contains(QString::fromStdString(op))) throw model::ConfigError("unknown relation '" + op + "'");
  relations_.push_back({a->data(kUidRole), QString::fromStdString(op), b->data(kUidRole)});
  renumber();
}

int TaskEditor::relationCount() const { return static_cast<int>(relations_.size()); }

void TaskEditor::renumber() {
  renumbering_ = true;
  for (const TrackUi& t : tracks_)
    for (int i = 0; i < t.list->count(); ++i) {
      QListWidgetItem* item = t.list->item(i);
      if (item->data(kUidRole).toInt() == 0) item->setData(kUidRole, next_uid_++);  // dropped from the palette
      QString end = item->data(kEndRole).toString();
      if (end == "synced") {
        const QListWidgetItem* ref = byUid(item->data(kEndRefRole).toInt());
        end = "= end of " + QString::fromStdString(ref ? idOf(ref) : "?");
      }
      item->setText(QString::fromStdString(idOf(item)) + " " + item->data(kTypeRole).toString() + "\n| " + end);
      item->setToolTip(item->data(kDocRole).toString());
    }
  // Relations whose tasklets were removed go with them.
  relations_.erase(std::remove_if(relations_.begin(), relations_.end(),
                                  [this](const auto& r) { return !byUid(r[0].toInt()) || !byUid(r[2].toInt()); }),
                   relations_.end());
  relation_table_->setRowCount(static_cast<int>(relations_.size()));
  for (std::size_t i = 0; i < relations_.size(); ++i) {
    const int row = static_cast<int>(i);
    relation_table_->setItem(row, 0,
                             new QTableWidgetItem(QString::fromStdString(idOf(byUid(relations_[i][0].toInt())))));
    relation_table_->setItem(row, 1, new QTableWidgetItem(relations_[i][1].toString()));
    relation_table_->setItem(row, 2,
                             new QTableWidgetItem(QString::fromStdString(idOf(byUid(relations_[i][2].toInt())))));
  }
  fillTaskletCombos();
  renumbering_ = false;
}

void TaskEditor::fillTaskletCombos() {
  filling_ = true;
  for (QComboBox* box : {rel_a_, rel_b_, end_ref_box_, partner_box_}) {
    const QVariant keep = box->currentData();
    box->clear();
    if (box == end_ref_box_ || box == partner_box_) box->addItem(tr("-"), 0);
    for (const TrackUi& t : tracks_)
      for (int i = 0; i < t.list->count(); ++i)
        box->addItem(QString::fromStdString(idOf(t.list->item(i))), t.list->item(i)->data(kUidRole));
    const int k = box->findData(keep);
    if (k >= 0) box->setCurrentIndex(k);
  }
  filling_ = false;
  if (selected_) select(selected_);
}

void TaskEditor::select(QListWidgetItem* item) {
  selected_ = item;
  filling_ = true;
  selected_label_->setText(QString::fromStdString(idOf(item)) + " " + item->data(kTypeRole).toString());
  end_box_->setCurrentText(item->data(kEndRole).toString());
  end_ref_box_->setCurrentIndex(std::max(0, end_ref_box_->findData(item->data(kEndRefRole).toInt())));
  partner_box_->setCurrentIndex(std::max(0, partner_box_->findData(item->data(kPartnerRole).toInt())));
  min_duration_->setValue(item->data(kMinDurationRole).isValid() ? item->data(kMinDurationRole).toDouble() : 0.1);
  min_loops_->setValue(item->data(kMinLoopsRole).toDouble());
  loops_around_->setValue(item->data(kLoopsAroundRole).toInt());
  stop_force_->setValue(item->data(kStopForceRole).toDouble());
  doc_->setText(item->data(kDocRole).toString());
  filling_ = false;
}

void TaskEditor::applyForm() {
  if (filling_ || !selected_ || !trackOf(selected_)) return;
  QListWidgetItem* item = selected_;
  item->setData(kEndRole, end_box_->currentText());
  item->setData(kEndRefRole, end_box_->currentText() == "synced" ? end_ref_box_->currentData() : QVariant());
  item->setData(kPartnerRole, partner_box_->currentData().toInt() ? partner_box_->currentData() : QVariant());
  item->setData(kMinDurationRole, min_duration_->value());
  item->setData(kMinLoopsRole, min_loops_->value());
  item->setData(kLoopsAroundRole, loops_around_->value());
  item->setData(kStopForceRole, stop_force_->value());
  item->setData(kDocRole, doc_->text());
  renumber();
}

void TaskEditor::setName(const std::string& name) { name_->setText(QString::fromStdString(name)); }

nlohmann::ordered_json TaskEditor::toJson() const {
  nlohmann::ordered_json doc;
  doc["schema"] = "aramis.task/1";
  doc["name"] = name_->text().toStdString();
  if (!description_->text().isEmpty()) doc["description"] = description_->text().toStdString();
  if (!thresholds_.empty()) doc["thresholds"] = thresholds_;
  const auto idOfUid = [this](const QVariant& uid) { return idOf(byUid(uid.toInt())); };
  nlohmann::ordered_json tracks = nlohmann::ordered_json::array();
  for (const TrackUi& t : tracks_) {
    nlohmann::ordered_json track;
    track["track"] = t.id;
    if (!t.name->text().isEmpty()) track["name"] = t.name->text().toStdString();
    if (!t.learned->isChecked()) track["learned"] = false;
    track["initial"] = {{"grip", t.grip->currentIndex()}};
    nlohmann::ordered_json tasklets = nlohmann::ordered_json::array();
    for (int i = 0; i < t.list->count(); ++i) {
      const QListWidgetItem* item = t.list->item(i);
      nlohmann::ordered_json k;
      k["id"] = idOf(item);
      k["type"] = item->data(kTypeRole).toString().toStdString();
      if (item->data(kPartnerRole).isValid()) k["partner"] = idOfUid(item->data(kPartnerRole));
      if (item->data(kEndRole).toString() == "synced")
        k["end"] = {{"synced", idOfUid(item->data(kEndRefRole))}};
      else
        k["end"] = item->data(kEndRole).toString().toStdString();
      if (item->data(kMinDurationRole).isValid()) k["min_duration_s"] = item->data(kMinDurationRole).toDouble();
      if (item->data(kMinLoopsRole).toDouble() > 0.0) {
        k["min_loops"] = item->data(kMinLoopsRole).toDouble();
        k["loops_around"] = item->data(kLoopsAroundRole).toInt();
      }
      if (item->data(kStopForceRole).toDouble() > 0.0) k["stop_force_n"] = item->data(kStopForceRole).toDouble();
      if (!item->data(kDocRole).toString().isEmpty()) k["doc"] = item->data(kDocRole).toString().toStdString();
      tasklets.push_back(k);
    }
    track["tasklets"] = tasklets;
    tracks.push_back(track);
  }
  doc["tracks"] = tracks;
  nlohmann::ordered_json rels = nlohmann::ordered_json::array();
  for (const auto& r : relations_) rels.push_back({idOfUid(r[0]), r[1].toString().toStdString(), idOfUid(r[2])});
  if (!rels.empty()) doc["relations"] = rels;
  return doc;
}

skill::Task TaskEditor::toTask() const {
  return skill::parseTask(nlohmann::json::parse(toJson().dump()), name_->text().toStdString() + ".json");
}

void TaskEditor::save(const std::filesystem::path& file) const {
  const nlohmann::ordered_json doc = toJson();
  try {
    skill::parseTask(nlohmann::json::parse(doc.dump()), file.filename().string());  // refuse before writing
  } catch (const std::exception& e) {
    message_->setText(QString::fromStdString(e.what()));
    throw;
  }
  io::AtomicFile out(file);
  const std::string text = doc.dump(2) + "\n";
  if (std::fwrite(text.data(), 1, text.size(), out.handle()) != text.size())
    throw std::runtime_error(file.string() + ": write failed");
  out.commit();
  message_->setText(tr("saved %1").arg(QString::fromStdString(file.string())));
}

void TaskEditor::load(const std::filesystem::path& file) {
  setTask(skill::loadTask(file));  // ConfigError: nothing changes
  message_->setText(tr("loaded %1").arg(QString::fromStdString(file.string())));
}

void TaskEditor::setTask(const skill::Task& task) {
  while (!tracks_.empty()) removeTrack(tracks_.front().id);
  relations_.clear();
  selected_ = nullptr;
  name_->setText(QString::fromStdString(task.name));
  description_->setText(QString::fromStdString(task.description));
  thresholds_ = thresholdsJson(task.thresholds);
  std::map<std::string, QListWidgetItem*> items;
  for (const skill::TrackDef& t : task.tracks) {
    addTrack(t.id, t.name, t.learned, t.initial_grip);
    for (const skill::TaskletDef& k : t.tasklets) {
      QListWidgetItem* item = addTasklet(t.id, skill::toString(k.type));
      item->setData(kEndRole, QString::fromLatin1(skill::toString(k.end)));
      item->setData(kMinDurationRole, k.min_duration_s);
      item->setData(kMinLoopsRole, k.min_loops);
      item->setData(kLoopsAroundRole, k.loops_around);
      item->setData(kStopForceRole, k.stop_force_n);
      item->setData(kDocRole, QString::fromStdString(k.doc));
      items[k.id.str()] = item;
    }
  }
  for (const skill::TrackDef& t : task.tracks)
    for (const skill::TaskletDef& k : t.tasklets) {
      if (k.end_ref) items.at(k.id.str())->setData(kEndRefRole, items.at(k.end_ref->str())->data(kUidRole));
      if (k.partner) items.at(k.id.str())->setData(kPartnerRole, items.at(k.partner->str())->data(kUidRole));
    }
  for (const skill::Relation& r : task.relations)
    relations_.push_back({items.at(r.a.str())->data(kUidRole), opOf(r.kind), items.at(r.b.str())->data(kUidRole)});
  renumber();
}

}  // namespace aramis::gui
