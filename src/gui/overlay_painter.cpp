#include "overlay_painter.hpp"

#include <QFont>
#include <QFontMetrics>
#include <QPainter>
#include <QString>
#include <algorithm>
#include <cmath>

#include "aramis/kinematics/frame.hpp"

namespace aramis::gui {

namespace {

int lineHeight(const QSize& eye) { return std::max(14, eye.height() / 26); }
int margin(const QSize& eye) { return std::max(6, eye.height() / 60); }

QFont overlayFont(const QSize& eye, bool bold = false) {
  QFont font;
  font.setPixelSize(std::max(10, lineHeight(eye) * 3 / 4));
  font.setBold(bold);
  return font;
}

QString masterText(const MasterOverlay& m) {
  const QString arm = m.track > 0 ? QString("arm %1").arg(m.track) : QString("no arm");
  return QString::fromUtf8("%1 \u2192 %2 | %3 | %4\u00b0 | %5 N")
      .arg(QString::fromStdString(m.device), arm, QString::fromStdString(m.snap_state))
      .arg(kinematics::rad2deg(m.alignment_error_rad), 0, 'f', 1)
      .arg(m.force_n, 0, 'f', 1);
}

// Text on a dark translucent plate, left or right aligned at x.
void plateText(QPainter& p, const QString& text, int x, int y, int height, bool right_aligned) {
  const QFontMetrics fm(p.font());
  const int w = fm.horizontalAdvance(text) + 8;
  const QRect plate(right_aligned ? x - w : x, y, w, height);
  p.fillRect(plate, QColor(0, 0, 0, 150));
  p.setPen(Qt::white);
  p.drawText(plate.adjusted(4, 0, -4, 0), Qt::AlignVCenter | Qt::AlignLeft, text);
}

void paintBanner(QPainter& p, const QRect& banner, const QSize& eye) {
  p.fillRect(banner, estopColor());
  p.setFont(overlayFont(QSize(eye.width(), eye.height() * 2), true));
  p.setPen(Qt::white);
  p.drawText(banner, Qt::AlignCenter, QStringLiteral("E-STOP"));
}

void paintMasters(QPainter& p, const ConsoleOverlay& overlay, const OverlayLayout& layout, const QSize& eye) {
  p.setFont(overlayFont(eye));
  for (std::size_t i = 0; i < overlay.masters.size(); ++i) {
    const QRect cue = layout.cues[i];
    p.fillRect(cue.adjusted(-1, -1, 1, 1), Qt::black);
    p.fillRect(cue, cueColor(alignmentCue(overlay.masters[i])));
    plateText(p, masterText(overlay.masters[i]), cue.right() + 5, cue.top(), cue.height(), false);
  }
}

// Top right, below the banner.
void paintForces(QPainter& p, const ConsoleOverlay& overlay, const OverlayLayout& layout, const QSize& eye) {
  p.setFont(overlayFont(eye));
  const int lh = lineHeight(eye), m = margin(eye);
  int y = layout.banner.isEmpty() ? m : layout.banner.bottom() + m;
  for (const auto& [track, force] : overlay.instrument_force_n) {
    plateText(p, QString("arm %1: %2 N").arg(track).arg(force, 0, 'f', 2), eye.width() - m, y, lh - 2, true);
    y += lh;
  }
}

}  // namespace

QColor cueColor(AlignmentCue cue) {
  switch (cue) {
    case AlignmentCue::Aligned: return QColor(20, 200, 40);
    case AlignmentCue::Near: return QColor(240, 170, 0);
    case AlignmentCue::Far: return QColor(220, 30, 30);
  }
  return QColor(220, 30, 30);
}

QColor estopColor() { return QColor(200, 0, 0); }

OverlayLayout layoutOverlay(const ConsoleOverlay& overlay, const QSize& eye) {
  OverlayLayout layout;
  const int lh = lineHeight(eye), m = margin(eye);
  if (overlay.estop) layout.banner = QRect(0, 0, eye.width(), std::max(2 * lh, eye.height() / 9));
  const int n = static_cast<int>(overlay.masters.size());
  for (int i = 0; i < n; ++i) layout.cues.emplace_back(m, eye.height() - m - (n - i) * lh, lh - 2, lh - 2);
  return layout;
}

void paintOverlay(QPainter& painter, const ConsoleOverlay& overlay, const QSize& eye) {
  const OverlayLayout layout = layoutOverlay(overlay, eye);
  painter.save();
  if (overlay.estop) paintBanner(painter, layout.banner, eye);
  if (!overlay.skill_run.empty()) {
    painter.setFont(overlayFont(eye));
    const int top = layout.banner.isEmpty() ? margin(eye) : layout.banner.bottom() + margin(eye);
    plateText(painter, "Skill run: " + QString::fromStdString(overlay.skill_run), margin(eye), top, lineHeight(eye) - 2,
              false);
  }
  paintMasters(painter, overlay, layout, eye);
  paintForces(painter, overlay, layout, eye);
  painter.restore();
}

QImage overlayImage(const ConsoleOverlay& overlay, const QSize& eye, const QString& notice) {
  QImage image(eye, QImage::Format_ARGB32_Premultiplied);
  image.fill(Qt::transparent);
  QPainter painter(&image);
  paintOverlay(painter, overlay, eye);
  if (!notice.isEmpty()) paintVideoNotice(painter, notice, eye);
  return image;
}

QColor videoNoticeColor() { return QColor(255, 190, 0); }

QRect videoNoticeRect(const QString& notice, const QSize& eye) {
  const int m = margin(eye);
  const QFontMetrics fm(overlayFont(eye, true));
  const QRect text =
      fm.boundingRect(QRect(0, 0, eye.width() - 4 * m, eye.height()), Qt::AlignHCenter | Qt::TextWordWrap, notice);
  const int w = std::min(eye.width() - 2 * m, text.width() + 2 * m), h = text.height() + m;
  return {(eye.width() - w) / 2, eye.height() * 2 / 3 - h / 2, w, h};
}

void paintVideoNotice(QPainter& painter, const QString& notice, const QSize& eye) {
  const QRect plate = videoNoticeRect(notice, eye);
  painter.save();
  painter.fillRect(plate, QColor(0, 0, 0, 190));
  painter.setFont(overlayFont(eye, true));
  painter.setPen(videoNoticeColor());
  painter.drawText(plate.adjusted(margin(eye), 0, -margin(eye), 0), Qt::AlignCenter | Qt::TextWordWrap, notice);
  painter.restore();
}

}  // namespace aramis::gui
