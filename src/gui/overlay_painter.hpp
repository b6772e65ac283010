#pragma once
// Draws a ConsoleOverlay over one eye's image with QPainter (EndoscopeView draws the result over each eye):
// the E-STOP banner across the top, the skill run below it on the left, per instrument the measured force below
// it on the right, and per master a line at the bottom left (alignment cue swatch, device -> arm, snap state,
// alignment error in degrees, force fed back).
#include <QColor>
#include <QImage>
#include <QRect>
#include <QSize>
#include <QString>
#include <vector>

#include "console_overlay.hpp"

class QPainter;

namespace aramis::gui {

struct OverlayLayout {
  QRect banner;             // the E-STOP banner; empty when there is no emergency stop
  std::vector<QRect> cues;  // the alignment cue swatch of each master, in the overlay's order
};

OverlayLayout layoutOverlay(const ConsoleOverlay& overlay, const QSize& eye);
QColor cueColor(AlignmentCue cue);
QColor estopColor();
void paintOverlay(QPainter& painter, const ConsoleOverlay& overlay, const QSize& eye);
// The overlay on a transparent image of the eye's size (premultiplied ARGB), with the video notice where one is
// given (`notice` empty: none).
QImage overlayImage(const ConsoleOverlay& overlay, const QSize& eye, const QString& notice = {});

// The endoscope video's notice while the view falls back to the simulation (EndoscopeVideo::notice): amber text
// on a dark plate across the eye, centred, two thirds down (clear of the banner, forces and master lines).
QRect videoNoticeRect(const QString& notice, const QSize& eye);
QColor videoNoticeColor();
void paintVideoNotice(QPainter& painter, const QString& notice, const QSize& eye);

}  // namespace aramis::gui
