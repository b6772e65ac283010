// Box plots by condition as SVG and CSV (docs/study.md "Report"), written by hand.
#include "aramis/study/box_plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "aramis/io/csv.hpp"
#include "svg_plot.hpp"

namespace aramis::study {

double quantileSorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantileSorted: no values");
  const double h = static_cast<double>(sorted.size() - 1) * std::clamp(p, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double t = h - static_cast<double>(lo), a = sorted[lo], b = sorted[lo + 1];
  // The difference form (numpy's); the weighted form where b - a overflows (values near +-max).
  return std::isfinite(b - a) ? a + t * (b - a) : (1.0 - t) * a + t * b;
}

BoxStats boxStats(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  BoxStats b;
  b.n = values.size();
  b.min = values.at(0);
  b.max = values.back();
  b.q1 = quantileSorted(values, 0.25);
  b.median = quantileSorted(values, 0.5);
  b.q3 = quantileSorted(values, 0.75);
  const double lo = b.q1 - 1.5 * (b.q3 - b.q1), hi = b.q3 + 1.5 * (b.q3 - b.q1);
  b.whisker_lo = b.max;
  b.whisker_hi = b.min;
  for (double v : values) {
    if (v < lo || v > hi) {
      b.outliers.push_back(v);
      continue;
    }
    b.whisker_lo = std::min(b.whisker_lo, v);
    b.whisker_hi = std::max(b.whisker_hi, v);
  }
  return b;
}

namespace {

// Strips one trailing "_t3" / "_c12" (a track or activity index).
std::string withoutIndex(const std::string& name) {
  const std::size_t u = name.rfind('_');
  if (u == std::string::npos || u + 2 >= name.size() || (name[u + 1] != 't' && name[u + 1] != 'c')) return name;
  for (std::size_t i = u + 2; i < name.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return name;
  return name.substr(0, u);
}

}  // namespace

std::string measureUnit(const std::string& measure) {
  static const std::map<std::string, std::string> units = {{"s", "s"},     {"ms", "ms"}, {"mm", "mm"}, {"cm", "cm"},
                                                           {"m", "m"},     {"n", "N"},   {"hz", "Hz"}, {"deg", "°"},
                                                           {"rad", "rad"}, {"pct", "%"}};
  const std::string name = withoutIndex(measure);
  const std::size_t u = name.rfind('_');
  if (u == std::string::npos) return "";
  std::string token = name.substr(u + 1);
  for (char& c : token) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto it = units.find(token);
  return it == units.end() ? "" : it->second;
}

std::string xmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> axisTicks(double lo, double hi, int count) {
  constexpr double kMax = std::numeric_limits<double>::max();
  if (!(hi > lo)) {
    const double pad = std::max(std::abs(lo) * 0.1, 1.0);
    lo = std::max(lo - pad, -kMax);
    hi = std::min(hi + pad, kMax);
  }
  const double raw = (hi / 2.0 - lo / 2.0) / std::max(count, 1) * 2.0;  // halves: no overflow at +-max
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r <= 1.0 ? 1.0 : r <= 2.0 ? 2.0 : r <= 5.0 ? 5.0 : 10.0) * mag;
  if (!std::isfinite(step) || !(step > 0.0)) return {lo, hi};
  std::vector<double> ticks;
  for (double i = std::floor(lo / step); i <= std::ceil(hi / step) && ticks.size() < 1000; i += 1.0)
    ticks.push_back(std::clamp(i * step, -kMax, kMax));
  return ticks;
}

std::string boxStatsCells(const BoxStats& b) {
  std::string text = std::to_string(b.n);
  for (double v : {b.min, b.q1, b.median, b.q3, b.max, b.whisker_lo, b.whisker_hi}) text += "," + io::formatNumber(v);
  text += ",";
  for (std::size_t i = 0; i < b.outliers.size(); ++i) text += (i ? ";" : "") + io::formatNumber(b.outliers[i]);
  return text;
}

std::string boxPlotCsv(const BoxPlotInput& in) {
  std::string text = "condition,n,min,q1,median,q3,max,whisker_lo,whisker_hi,outliers\n";
  for (std::size_t j = 0; j < in.conditions.size(); ++j) {
    std::vector<double> column;
    for (const auto& block : in.measure->values) column.push_back(block.at(j));
    text.append(in.conditions[j]).append(",").append(boxStatsCells(boxStats(column))).append("\n");
  }
  return text;
}

namespace {

std::vector<double> column(const BoxPlotInput& in, std::size_t j) {
  std::vector<double> values;
  for (const auto& block : in.measure->values) values.push_back(block.at(j));
  return values;
}

std::string box(const svg::Frame& f, const BoxPlotInput& in, std::size_t j) {
  const std::vector<double> values = column(in, j);
  const double cx = f.x(j);
  std::string s = "<g class=\"box\" data-condition=\"" + xmlEscape(in.conditions[j]) + "\">\n";
  s += svg::boxGlyph(f, cx, f.slot * 0.5, values, in.measure->subjects);
  s += svg::text(cx, f.height - f.bottom + 20.0, "middle", xmlEscape(in.conditions[j]));
  s += svg::text(cx, f.height - f.bottom + 36.0, "middle", "n = " + std::to_string(values.size()), " class=\"n\"");
  return s + "</g>\n";
}

}  // namespace

std::string boxPlotSvg(const BoxPlotInput& in) {
  svg::Frame f;
  const std::size_t k = in.conditions.size();
  f.width = std::max(320.0, 110.0 + 110.0 * static_cast<double>(k));
  f.slot = (f.width - f.left - f.right) / static_cast<double>(std::max<std::size_t>(k, 1));
  const auto [lo, hi] = svg::valueRange(in.measure->values);
  const std::vector<double> ticks = axisTicks(lo, hi, 6);
  f.lo = ticks.front();
  f.hi = ticks.back();
  std::string s = svg::open(f);
  s += svg::text(f.width / 2, 22.0, "middle", xmlEscape(in.measure->name), " class=\"title\"");
  s += svg::text(f.width / 2, 42.0, "middle",
                 "Friedman \u03c7\u00b2(" + std::to_string(k - 1) + ") = " + svg::label(in.friedman_statistic) +
                     ", p = " + svg::label(in.friedman_p));
  s += svg::valueAxis(f, ticks, axisName(in.measure->name));
  for (std::size_t j = 0; j < k; ++j) s += box(f, in, j);
  return s + "</svg>\n";
}

std::string axisName(const std::string& measure) {
  const std::string unit = measureUnit(measure);
  return xmlEscape(measure) + (unit.empty() ? "" : " [" + xmlEscape(unit) + "]");
}

}  // namespace aramis::study
