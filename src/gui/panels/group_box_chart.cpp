#include "panels/group_box_chart.hpp"

#include <QtCharts/QBoxPlotSeries>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>

namespace aramis::gui {

GroupBoxChart::GroupBoxChart(QWidget* parent) : ChartWidget(parent) {
  chart()->legend()->setAlignment(Qt::AlignBottom);
  clear(tr("no groups"));
}

void GroupBoxChart::setGroups(const study::GroupPlotInput& in) {
  cells_ = study::groupCells(in);
  boxes_.clear(), series_.clear();
  std::vector<std::vector<double>> values;
  for (const study::GroupCell& c : cells_) {
    boxes_.push_back(c.values.empty() ? study::BoxStats{} : study::boxStats(c.values));
    values.push_back(c.values);
  }
  const QString measure = QString::fromStdString(in.measure->name);
  reset(chartTitle(measure, tr("by group and condition")));
  chart()->legend()->setVisible(true);
  QStringList conditions;
  for (const std::string& c : in.conditions) conditions << QString::fromStdString(c);
  addCategoryAxis(conditions);
  const auto [lo, hi] = chartValueRange(values);
  const double pad = 0.05 * (hi > lo ? hi - lo : 1.0);
  addValueAxis(measureAxisTitle(measure), lo - pad, hi + pad, Qt::AlignLeft);
  for (std::size_t g = 0; g < in.groups.size(); ++g) addGroup(in.groups[g], g, in.conditions);
}

void GroupBoxChart::clear(const QString& why) {
  cells_.clear(), boxes_.clear(), series_.clear();
  reset(chartTitle(why));
  chart()->legend()->setVisible(false);
}

void GroupBoxChart::addGroup(const study::StudyGroup& group, std::size_t g,
                             const std::vector<std::string>& conditions) {
  const QColor colour = chartColor(g);
  auto* series = new QtCharts::QBoxPlotSeries;
  series->setName(QString::fromStdString(group.name));
  series->setBrush(colour.lighter(160));  // the legend's marker
  series->setPen(QPen(colour.darker(160), 1.5));
  for (std::size_t j = 0; j < conditions.size(); ++j) {
    const study::BoxStats& b = boxes_[g * conditions.size() + j];
    QtCharts::QBoxSet* set = boxSet(b, QString::fromStdString(conditions[j]), colour);
    if (b.n == 0) set->setBrush(Qt::NoBrush), set->setPen(Qt::NoPen);
    series->append(set);
  }
  addSeries(series);
  series_.push_back(series);
}

}  // namespace aramis::gui
