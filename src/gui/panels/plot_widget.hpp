#pragma once
// A small line plot drawn with QPainter (speed profiles of key-frame plans, force progression of a session,
// fig. 2.8): named series of (x, y) points, optional horizontal limit lines, axes with their extents.
#include <QColor>
#include <QString>
#include <QWidget>
#include <array>
#include <vector>

namespace aramis::gui {

struct PlotSeries {
  QString name;
  QColor color;
  std::vector<double> x, y;
};

struct PlotLimit {
  QString name;
  double y = 0.0;
};

class PlotWidget : public QWidget {
 public:
  PlotWidget(QString x_label, QString y_label, QWidget* parent = nullptr);

  void setSeries(std::vector<PlotSeries> series);
  void setLimits(std::vector<PlotLimit> limits);
  void appendPoint(std::size_t series, double x, double y);  // grows series as needed
  void clear();
  const std::vector<PlotSeries>& series() const { return series_; }
  const std::vector<PlotLimit>& limits() const { return limits_; }
  // Extents of all series and limits: {x0, x1, y0, y1}; a unit box when empty.
  std::array<double, 4> extents() const;

  QSize sizeHint() const override { return {420, 200}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString x_label_, y_label_;
  std::vector<PlotSeries> series_;
  std::vector<PlotLimit> limits_;
};

// One colour per track (docs/formats/trajectory.md: 1 right, 2 left, 3 assistant, 4 camera), shared by plots and
// overlay lines.
QColor trackColor(int track);

}  // namespace aramis::gui
