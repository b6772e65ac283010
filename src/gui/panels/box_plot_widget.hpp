#pragma once
// A box plot of one study measure by condition (thesis fig. 4.2, 4.3), drawn with QPainter from the study
// layer's box statistics (study::boxStats: Tukey boxes, quartiles of numpy's default): one box per condition in
// order, whiskers, outliers, each subject's value as a point, a value axis with the layer's ticks.
#include <QRectF>
#include <QString>
#include <QWidget>
#include <vector>

#include "aramis/study/box_plot.hpp"

namespace aramis::gui {

class BoxPlotWidget : public QWidget {
 public:
  explicit BoxPlotWidget(QWidget* parent = nullptr);

  // values[subject][condition] of one measure (study::Measure), the conditions' names in order.
  void setMeasure(const QString& title, const std::vector<QString>& conditions,
                  const std::vector<std::vector<double>>& values);
  void clear();
  const std::vector<study::BoxStats>& boxes() const { return boxes_; }

  QSize sizeHint() const override { return {420, 240}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  double yOf(double v, const QRectF& area) const;
  void drawAxis(QPainter& p, const QRectF& area) const;
  void drawBox(QPainter& p, std::size_t c, const QRectF& area) const;

  QString title_;
  std::vector<QString> conditions_;
  std::vector<std::vector<double>> points_;  // per condition
  std::vector<study::BoxStats> boxes_;
  double lo_ = 0.0, hi_ = 1.0;
};

}  // namespace aramis::gui
