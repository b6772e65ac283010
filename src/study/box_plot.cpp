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

std::string boxPlotCsv(const BoxPlotInput& in) {
  std::string text = "condition,n,min,q1,median,q3,max,whisker_lo,whisker_hi,outliers\n";
  for (std::size_t j = 0; j < in.conditions.size(); ++j) {
    std::vector<double> column;
    for (const auto& block : in.measure->values) column.push_back(block.at(j));
    const BoxStats b = boxStats(column);
    text += in.conditions[j] + "," + std::to_string(b.n);
    for (double v : {b.min, b.q1, b.median, b.q3, b.max, b.whisker_lo, b.whisker_hi}) text += "," + io::formatNumber(v);
    text += ",";
    for (std::size_t i = 0; i < b.outliers.size(); ++i) text += (i ? ";" : "") + io::formatNumber(b.outliers[i]);
    text += "\n";
  }
  return text;
}

namespace {

std::string fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string label(double v, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// Significant digits that tell ticks `step` apart up to a magnitude `top` (1000.00002 vs 1000.00004: 9).
int tickDigits(double top, double step) {
  if (!(top > 0.0) || !(step > 0.0)) return 6;
  const double d = std::floor(std::log10(top)) - std::floor(std::log10(step)) + 1.0;
  return static_cast<int>(std::clamp(d, 1.0, 17.0));
}

// Where things go: the plot area and the value axis's mapping.
struct Frame {
  double width = 0.0, height = 420.0, left = 84.0, right = 20.0, top = 64.0, bottom = 64.0;
  double lo = 0.0, hi = 1.0, slot = 0.0;
  double y(double v) const {  // halves: no overflow over a range near the largest double
    return top + (height - top - bottom) * (1.0 - (v / 2.0 - lo / 2.0) / (hi / 2.0 - lo / 2.0));
  }
  double x(std::size_t j) const { return left + (static_cast<double>(j) + 0.5) * slot; }
};

std::string line(double x1, double y1, double x2, double y2, const std::string& cls) {
  return "<line class=\"" + cls + "\" x1=\"" + fixed(x1) + "\" y1=\"" + fixed(y1) + "\" x2=\"" + fixed(x2) +
         "\" y2=\"" + fixed(y2) + "\"/>\n";
}

std::string text(double x, double y, const std::string& anchor, const std::string& body,
                 const std::string& extra = "") {
  return "<text x=\"" + fixed(x) + "\" y=\"" + fixed(y) + "\" text-anchor=\"" + anchor + "\"" + extra + ">" + body +
         "</text>\n";
}

std::string valueAxis(const Frame& f, const std::vector<double>& ticks, const std::string& name) {
  std::string s = "<g class=\"value-axis\">\n" + line(f.left, f.y(f.lo), f.left, f.y(f.hi), "axis");
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 0.0;
  const int digits = tickDigits(std::max(std::abs(ticks.front()), std::abs(ticks.back())), step);
  for (double t : ticks) {
    s += line(f.left - 5.0, f.y(t), f.left, f.y(t), "tick");
    s += line(f.left, f.y(t), f.width - f.right, f.y(t), "grid");
    s += text(f.left - 8.0, f.y(t) + 4.0, "end", label(t, digits));
  }
  const double mid = (f.y(f.lo) + f.y(f.hi)) / 2.0;
  s += text(18.0, mid, "middle", name, " transform=\"rotate(-90 18 " + fixed(mid) + ")\"");
  s += line(f.left, f.y(f.lo), f.width - f.right, f.y(f.lo), "axis");
  return s + "</g>\n";
}

// Deterministic jitter in [-1, 1): the golden-ratio sequence, so points of one box spread evenly.
double jitter(std::size_t i) {
  const double g = static_cast<double>(i) * 0.6180339887498949;
  return 2.0 * (g - std::floor(g)) - 1.0;
}

std::string box(const Frame& f, const BoxPlotInput& in, std::size_t j) {
  std::vector<double> column;
  for (const auto& block : in.measure->values) column.push_back(block.at(j));
  const BoxStats b = boxStats(column);
  const double cx = f.x(j), w = f.slot * 0.5;
  std::string s = "<g class=\"box\" data-condition=\"" + xmlEscape(in.conditions[j]) + "\">\n";
  s += line(cx, f.y(b.whisker_lo), cx, f.y(b.q1), "whisker") + line(cx, f.y(b.q3), cx, f.y(b.whisker_hi), "whisker");
  s += line(cx - w / 4, f.y(b.whisker_lo), cx + w / 4, f.y(b.whisker_lo), "cap");
  s += line(cx - w / 4, f.y(b.whisker_hi), cx + w / 4, f.y(b.whisker_hi), "cap");
  s += "<rect class=\"iqr\" x=\"" + fixed(cx - w / 2) + "\" y=\"" + fixed(f.y(b.q3)) + "\" width=\"" + fixed(w) +
       "\" height=\"" + fixed(f.y(b.q1) - f.y(b.q3)) + "\"/>\n";
  s += line(cx - w / 2, f.y(b.median), cx + w / 2, f.y(b.median), "median");
  for (std::size_t i = 0; i < column.size(); ++i) {  // each subject's dot; an outlier ringed where it lies
    const std::string x = fixed(cx + jitter(i) * w * 0.35), y = fixed(f.y(column[i]));
    std::string at = " cx=\"";
    at.append(x).append("\" cy=\"").append(y).append("\"");
    if (column[i] < b.whisker_lo || column[i] > b.whisker_hi)
      s.append("<circle class=\"outlier\"").append(at).append(" r=\"6\"/>\n");
    s.append("<circle class=\"subject\"").append(at).append(" r=\"3\"><title>");
    s.append(xmlEscape(in.measure->subjects[i])).append(": ").append(label(column[i])).append("</title></circle>\n");
  }
  s += text(cx, f.height - f.bottom + 20.0, "middle", xmlEscape(in.conditions[j]));
  s += text(cx, f.height - f.bottom + 36.0, "middle", "n = " + std::to_string(b.n), " class=\"n\"");
  return s + "</g>\n";
}

const char* kStyle =
    "<style>text{font:12px sans-serif}.title{font-size:14px;font-weight:bold}.n{fill:#666}"
    ".axis,.tick,.whisker,.cap{stroke:#000}.grid{stroke:#ddd}.iqr{fill:#cfe0f3;stroke:#000}"
    ".median{stroke:#c00;stroke-width:2}.subject{fill:#333;fill-opacity:0.6}"
    ".outlier{fill:none;stroke:#c00;stroke-width:1.5}</style>\n";

}  // namespace

std::string boxPlotSvg(const BoxPlotInput& in) {
  Frame f;
  const std::size_t k = in.conditions.size();
  f.width = std::max(320.0, 110.0 + 110.0 * static_cast<double>(k));
  f.slot = (f.width - f.left - f.right) / static_cast<double>(std::max<std::size_t>(k, 1));
  double lo = in.measure->values.at(0).at(0), hi = lo;
  for (const auto& block : in.measure->values)
    for (double v : block) lo = std::min(lo, v), hi = std::max(hi, v);
  const std::vector<double> ticks = axisTicks(lo, hi, 6);
  f.lo = ticks.front();
  f.hi = ticks.back();
  const std::string unit = measureUnit(in.measure->name);
  const std::string name = xmlEscape(in.measure->name) + (unit.empty() ? "" : " [" + xmlEscape(unit) + "]");
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fixed(f.width) + "\" height=\"" +
                  fixed(f.height) + "\" viewBox=\"0 0 " + fixed(f.width) + " " + fixed(f.height) + "\">\n" + kStyle;
  s += text(f.width / 2, 22.0, "middle", xmlEscape(in.measure->name), " class=\"title\"");
  s += text(f.width / 2, 42.0, "middle",
            "Friedman \u03c7\u00b2(" + std::to_string(k - 1) + ") = " + label(in.friedman_statistic) +
                ", p = " + label(in.friedman_p));
  s += valueAxis(f, ticks, name);
  for (std::size_t j = 0; j < k; ++j) s += box(f, in, j);
  return s + "</svg>\n";
}

}  // namespace aramis::study
