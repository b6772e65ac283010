#include "panels/study_panel.hpp"

#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "aramis/model/config_error.hpp"
#include "aramis/storage/session_import.hpp"
#include "aramis/study/force_progression.hpp"
#include "panels/study_figures.hpp"

namespace aramis::gui {

namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

StudyPanel::StudyPanel(const PanelContext& context, PrepareConsole prepare, QWidget* parent)
    : QWidget(parent), context_(context), prepare_(std::move(prepare)) {
  buildUi();
  showCurrent();
}

void StudyPanel::buildUi() {
  auto* layout = new QVBoxLayout(this);
  buildForm(layout);
  buildRun(layout);
  buildFigures(layout);
}

void StudyPanel::buildForm(QVBoxLayout* layout) {
  auto* form = new QFormLayout;
  study_edit_ = new QLineEdit;
  study_edit_->setPlaceholderText(tr("study file (aramis.study/1)"));
  form->addRow(tr("Study"), fileRow(this, study_edit_, tr("Study"), tr("Studies (*.json)"),
                                    [this](const QString& f) { study_edit_->setText(f); }));
  seed_box_ = new QSpinBox;
  seed_box_->setRange(0, 1000000000);
  seed_box_->setValue(1);
  auto* draw = new QPushButton(tr("Draw the schedule"));
  draw->setObjectName("draw_schedule");
  connect(draw, &QPushButton::clicked, this, [this] {
    guarded(this, tr("Study"),
            [this] { loadStudy(study_edit_->text().toStdString(), static_cast<std::uint64_t>(seed_box_->value())); });
  });
  auto* seed_row = new QHBoxLayout;
  seed_row->addWidget(seed_box_);
  seed_row->addWidget(draw, 1);
  form->addRow(tr("Seed"), seed_row);
  layout->addLayout(form);
}

void StudyPanel::buildRun(QVBoxLayout* layout) {
  table_ = new QTableWidget(0, 6);
  table_->setObjectName("schedule");
  table_->setHorizontalHeaderLabels({tr("Run"), tr("Subject"), tr("Task"), tr("Condition"), tr("Rep."), tr("Session")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_, 1);
  current_label_ = new QLabel;
  current_label_->setObjectName("current_run");
  current_label_->setWordWrap(true);
  layout->addWidget(current_label_);
  auto* buttons = new QHBoxLayout;
  prepare_button_ = new QPushButton(tr("Prepare the console for this run"));
  prepare_button_->setObjectName("prepare_run");
  connect(prepare_button_, &QPushButton::clicked, this,
          [this] { guarded(this, tr("Run"), [this] { prepareCurrentRun(); }); });
  auto* skip = new QPushButton(tr("Skip"));
  connect(skip, &QPushButton::clicked, this, [this] { skipCurrentRun(); });
  buttons->addWidget(prepare_button_, 1);
  buttons->addWidget(skip);
  layout->addLayout(buttons);
}

void StudyPanel::buildFigures(QVBoxLayout* layout) {
  auto* load = new QPushButton(tr("Measures..."));
  connect(load, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Measures"), {}, tr("Measures (*.csv)"));
    if (!f.isEmpty()) guarded(this, tr("Measures"), [this, f] { loadMeasures(f.toStdString()); });
  });
  layout->addWidget(load, 0, Qt::AlignLeft);
  figures_ = new StudyFigures;
  layout->addWidget(figures_, 2);
}

void StudyPanel::loadStudy(const std::filesystem::path& file, std::uint64_t seed) {
  study::StudyDesign design = study::loadStudy(file);
  runs_ = study::schedule(design, seed);
  figures_->setGroups(design.groups);
  design_ = std::move(design);
  seed_ = seed;
  study_edit_->setText(q(file.string()));
  seed_box_->setValue(static_cast<int>(std::min<std::uint64_t>(seed, 1000000000)));
  sessions_.assign(runs_.size(), std::nullopt);
  skipped_.assign(runs_.size(), false);
  current_.reset();
  if (!runs_.empty()) current_ = 0;
  fillSchedule();
  showCurrent();
}

void StudyPanel::fillSchedule() {
  table_->setRowCount(static_cast<int>(runs_.size()));
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const study::ScheduledRun& r = runs_[i];
    const QStringList cells{QString::number(r.run),
                            q(r.subject),
                            q(r.task),
                            q(r.condition),
                            QString::number(r.repetition),
                            sessions_[i] ? QString::number(*sessions_[i]) : (skipped_[i] ? tr("skipped") : QString())};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (current_ && *current_ == i) item->setBackground(QColor(255, 236, 160));
      if (sessions_[i]) item->setForeground(QColor(0, 120, 0));
      table_->setItem(static_cast<int>(i), c, item);
    }
  }
  if (current_) table_->scrollToItem(table_->item(static_cast<int>(*current_), 0));
}

void StudyPanel::showCurrent() {
  prepare_button_->setEnabled(current_.has_value());
  if (!design_) {
    current_label_->setText(tr("No study loaded."));
    return;
  }
  if (!current_) {
    current_label_->setText(tr("Every run of %1 (seed %2) is done.").arg(q(design_->name)).arg(seed_));
    return;
  }
  const study::ScheduledRun& r = runs_[*current_];
  current_label_->setText(tr("Run %1 of %2: subject %3, task %4, condition %5 (repetition %6)")
                              .arg(r.run)
                              .arg(runs_.size())
                              .arg(q(r.subject), q(r.task), q(r.condition))
                              .arg(r.repetition));
}

void StudyPanel::prepareCurrentRun(const std::string& program) {
  if (!design_ || !current_) throw model::ConfigError("no current run: load a study first");
  const std::size_t i = *current_;
  const study::StudyRun run = study::studyRun(*design_, seed_, runs_[i]);
  const teleop::Program p = teleop::Program::loadNamedWithPatch(
      program, run.program_patch, "the keys of condition '" + run.run.condition + "' (study " + run.study + ")");
  if (!prepare_) throw model::ConfigError("no master console to run on");
  prepare_(p, run.sessionName(),
           [this, i, run, program = p.name](storage::Id trajectory, const storage::ActivityTimeline& activity) {
             storage::SessionInfo info;
             info.name = run.sessionName();
             info.setup = context_.setup.name;
             info.program = program;
             info.operator_name = "ARAMIS study panel";
             info.tags_json = run.tags.dump();
             const io::Recording recording = context_.store.loadTrajectory(trajectory);
             markStored(i, storage::storeRecordingAsSession(context_.store, info, recording, activity));
           });
  context_.say("run " + std::to_string(run.run.run) + " prepared on the console: start it there");
}

void StudyPanel::markStored(std::size_t run, storage::Id session) {
  sessions_[run] = session;
  if (current_ && *current_ == run) advance();
  fillSchedule();
  showCurrent();
}

void StudyPanel::skipCurrentRun() {
  if (!current_) return;
  skipped_[*current_] = true;
  advance();
  fillSchedule();
  showCurrent();
}

// The next run after the current one that is neither stored nor skipped.
void StudyPanel::advance() {
  for (std::size_t k = *current_ + 1; k < runs_.size(); ++k)
    if (!sessions_[k] && !skipped_[k]) {
      current_ = k;
      return;
    }
  current_.reset();
}

void StudyPanel::loadMeasures(const std::filesystem::path& file) { setMeasures(study::readMeasuresCsv(file)); }

void StudyPanel::setMeasures(study::MeasureTable table) {
  std::vector<study::ForceProgression> forces = study::forceProgressions(context_.store, table);
  figures_->setTable(std::move(table), std::move(forces));
}

BoxPlotWidget* StudyPanel::boxPlot() const { return figures_->boxPlot(); }

}  // namespace aramis::gui
