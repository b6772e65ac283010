#pragma once
// The drawing pieces the report's SVG figures share (box plots by condition, by group and condition, force
// progressions; docs/study.md "Report"): coordinates, lines, text, a value axis, a box glyph, a legend. Private
// to src/study.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace aramis::study::svg {

// "12.35": coordinates with two decimals.
std::string fixed(double v);
// "%.*g" of v: tick labels, values in titles.
std::string label(double v, int digits = 6);

// Where things go: the plot area, the value axis's mapping (lo .. hi upwards) and `slot` wide columns.
struct Frame {
  double width = 0.0, height = 420.0, left = 84.0, right = 20.0, top = 64.0, bottom = 64.0;
  double lo = 0.0, hi = 1.0, slot = 0.0;
  double y(double v) const {  // halves: no overflow over a range near the largest double
    return top + (height - top - bottom) * (1.0 - (v / 2.0 - lo / 2.0) / (hi / 2.0 - lo / 2.0));
  }
  double x(std::size_t j) const { return left + (static_cast<double>(j) + 0.5) * slot; }
  // u in [0, 1] across the plot area.
  double xAt(double u) const { return left + u * (width - left - right); }
};

std::string line(double x1, double y1, double x2, double y2, const std::string& cls);
std::string text(double x, double y, const std::string& anchor, const std::string& body, const std::string& extra = "");

// The value axis at the left with `ticks` (gridlines across), labelled `name` (escaped already).
std::string valueAxis(const Frame& f, const std::vector<double>& ticks, const std::string& name);

// `<svg ...>` of the frame's size with the report's style sheet plus `style` (CSS rules).
std::string open(const Frame& f, const std::string& style = "");

// Deterministic jitter in [-1, 1): the golden-ratio sequence, so points of one box spread evenly.
double jitter(std::size_t i);

// One box at x = cx, w wide, of `values` (subject i's value is values[i], its tooltip "subjects[i]: value"):
// whiskers, caps, the q1..q3 rectangle (filled with `fill` when given), the median, a dot per subject, outliers
// ringed. The elements only: the caller wraps them in its <g>.
std::string boxGlyph(const Frame& f, double cx, double w, const std::vector<double>& values,
                     const std::vector<std::string>& subjects, const std::string& fill = "");

// A legend in the right margin (f.right wide, from f.top down): a swatch of colours[i] and names[i] (escaped here) per
// entry.
std::string legend(const Frame& f, const std::vector<std::string>& names, const std::vector<std::string>& colours);

// The same with a line sample per entry, stroked in colours[i] and dashed by dashes[i] (an SVG dash array, ""
// solid): curves' legends.
std::string lineLegend(const Frame& f, const std::vector<std::string>& names, const std::vector<std::string>& colours,
                       const std::vector<std::string>& dashes);

// The i-th colour of the figures' palette (cycling).
std::string paletteColour(std::size_t i);

// The lowest and the highest of every value of `columns`; {0, 0} when there are none.
std::pair<double, double> valueRange(const std::vector<std::vector<double>>& columns);

}  // namespace aramis::study::svg
