#include "panels/study_figures.hpp"

#include <QComboBox>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <algorithm>
#include <iterator>

#include "aramis/study/group_plot.hpp"
#include "panels/box_plot_widget.hpp"
#include "panels/force_progression_chart.hpp"
#include "panels/group_box_chart.hpp"

namespace aramis::gui {

namespace {

QString figureText(const std::string& s) { return QString::fromStdString(s); }

QString taskLabel(const std::string& task) { return task.empty() ? QObject::tr("(no task)") : figureText(task); }

// A combo box named `name` that hands the index the user picks to `show`.
template <class Show>
QComboBox* choiceBox(QWidget* owner, const char* name, Show show) {
  auto* box = new QComboBox;
  box->setObjectName(name);
  QObject::connect(box, qOverload<int>(&QComboBox::currentIndexChanged), owner, [show](int i) {
    if (i >= 0) show(static_cast<std::size_t>(i));
  });
  return box;
}

}  // namespace

StudyFigures::StudyFigures(QWidget* parent) : QTabWidget(parent) {
  setObjectName("study_figures");
  measure_box_ = choiceBox(this, "measure", [this](std::size_t i) { showMeasure(i); });
  task_box_ = choiceBox(this, "force_task", [this](std::size_t i) { showTask(i); });
  times_box_ = choiceBox(this, "group_measure", [this](std::size_t i) { showTimesPerGroup(i); });
  box_plot_ = new BoxPlotWidget;
  force_chart_ = new ForceProgressionChart;
  group_chart_ = new GroupBoxChart;
  addTab(chartTab(measure_box_, box_plot_), tr("Box plot"));
  addTab(chartTab(task_box_, force_chart_), tr("Force progression"));
  addTab(chartTab(times_box_, group_chart_), tr("Times per group"));
  refreshGroups();
}

QWidget* StudyFigures::chartTab(QComboBox* choice, QWidget* chart) {
  auto* page = new QWidget;
  auto* layout = new QVBoxLayout(page);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(choice);
  layout->addWidget(chart, 1);
  return page;
}

void StudyFigures::setTable(study::MeasureTable table, std::vector<study::ForceProgression> forces) {
  table_ = std::move(table);
  forces_ = std::move(forces);
  tasks_.clear(), times_.clear();
  for (const study::ForceProgression& p : forces_)
    if (std::find(tasks_.begin(), tasks_.end(), p.task) == tasks_.end()) tasks_.push_back(p.task);
  for (std::size_t i = 0; i < table_.measures.size(); ++i)
    if (study::isCompletionTime(table_.measures[i].name)) times_.push_back(i);
  fillChoices();
  showMeasure(0);
  showTask(0);
  refreshGroups();
}

void StudyFigures::fillChoices() {
  const QSignalBlocker a(measure_box_), b(task_box_), c(times_box_);
  measure_box_->clear(), task_box_->clear(), times_box_->clear();
  for (const study::Measure& m : table_.measures) measure_box_->addItem(figureText(m.name));
  for (const std::string& t : tasks_) task_box_->addItem(taskLabel(t));
  for (std::size_t i : times_) times_box_->addItem(figureText(table_.measures[i].name));
}

void StudyFigures::setGroups(std::optional<std::vector<study::StudyGroup>> groups) {
  groups_ = std::move(groups);
  refreshGroups();
}

void StudyFigures::refreshGroups() {
  showTimesPerGroup(static_cast<std::size_t>(std::max(times_box_->currentIndex(), 0)));
}

void StudyFigures::showMeasure(std::size_t index) {
  if (index >= table_.measures.size()) return box_plot_->clear();
  const study::Measure& m = table_.measures[index];
  std::vector<QString> conditions;
  for (const std::string& c : table_.conditions) conditions.push_back(figureText(c));
  box_plot_->setMeasure(figureText(m.name), conditions, m.values);
}

void StudyFigures::showTask(std::size_t index) {
  if (index >= tasks_.size()) return force_chart_->clear();
  std::vector<study::ForceProgression> of_task;
  std::copy_if(forces_.begin(), forces_.end(), std::back_inserter(of_task),
               [&](const study::ForceProgression& p) { return p.task == tasks_[index]; });
  force_chart_->setProgressions(tr("%1: force over time").arg(taskLabel(tasks_[index])), of_task);
}

void StudyFigures::showTimesPerGroup(std::size_t index) {
  if (!groups_) return group_chart_->clear(tr("no study loaded (its groups give the boxes)"));
  if (groups_->empty()) return group_chart_->clear(tr("the study file has no groups"));
  if (index >= times_.size()) return group_chart_->clear(tr("no completion time among the measures"));
  group_chart_->setGroups({&table_.measures[times_[index]], table_.conditions, *groups_});
}

}  // namespace aramis::gui
