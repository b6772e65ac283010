// The drawing pieces of the report's SVG figures (src/study/svg_plot.hpp).
#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "aramis/study/box_plot.hpp"

namespace aramis::study::svg {

std::string fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string label(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

namespace {

// Significant digits that tell ticks `step` apart up to a magnitude `top` (1000.00002 vs 1000.00004: 9), and at
// least those of top's whole part, so that %g writes 60 as "60", not "6e+01".
int tickDigits(double top, double step) {
  if (!(top > 0.0) || !(step > 0.0)) return 6;
  const double whole = std::floor(std::log10(top)) + 1.0;
  const double d = std::max(whole, whole - std::floor(std::log10(step)));
  return static_cast<int>(std::clamp(d, 1.0, 17.0));
}

const char* kStyle =
    "<style>text{font:12px sans-serif}.title{font-size:14px;font-weight:bold}.n{fill:#666}"
    ".axis,.tick,.whisker,.cap{stroke:#000}.grid{stroke:#ddd}.iqr{fill:#cfe0f3;stroke:#000}"
    ".median{stroke:#c00;stroke-width:2}.subject{fill:#333;fill-opacity:0.6}"
    ".outlier{fill:none;stroke:#c00;stroke-width:1.5}";

}  // namespace

std::string line(double x1, double y1, double x2, double y2, const std::string& cls) {
  return "<line class=\"" + cls + "\" x1=\"" + fixed(x1) + "\" y1=\"" + fixed(y1) + "\" x2=\"" + fixed(x2) +
         "\" y2=\"" + fixed(y2) + "\"/>\n";
}

std::string text(double x, double y, const std::string& anchor, const std::string& body, const std::string& extra) {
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

std::string open(const Frame& f, const std::string& style) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fixed(f.width) + "\" height=\"" + fixed(f.height) +
         "\" viewBox=\"0 0 " + fixed(f.width) + " " + fixed(f.height) + "\">\n" + kStyle + style + "</style>\n";
}

double jitter(std::size_t i) {
  const double g = static_cast<double>(i) * 0.6180339887498949;
  return 2.0 * (g - std::floor(g)) - 1.0;
}

namespace {

std::string dots(const Frame& f, double cx, double w, const std::vector<double>& values,
                 const std::vector<std::string>& subjects, const BoxStats& b) {
  std::string s;
  for (std::size_t i = 0; i < values.size(); ++i) {  // each subject's dot; an outlier ringed where it lies
    const std::string x = fixed(cx + jitter(i) * w * 0.35), y = fixed(f.y(values[i]));
    std::string at = " cx=\"";
    at.append(x).append("\" cy=\"").append(y).append("\"");
    if (values[i] < b.whisker_lo || values[i] > b.whisker_hi)
      s.append("<circle class=\"outlier\"").append(at).append(" r=\"6\"/>\n");
    s.append("<circle class=\"subject\"").append(at).append(" r=\"3\"><title>");
    s.append(xmlEscape(subjects.at(i))).append(": ").append(label(values[i])).append("</title></circle>\n");
  }
  return s;
}

}  // namespace

std::string boxGlyph(const Frame& f, double cx, double w, const std::vector<double>& values,
                     const std::vector<std::string>& subjects, const std::string& fill) {
  const BoxStats b = boxStats(values);
  std::string s = line(cx, f.y(b.whisker_lo), cx, f.y(b.q1), "whisker");
  s += line(cx, f.y(b.q3), cx, f.y(b.whisker_hi), "whisker");
  s += line(cx - w / 4, f.y(b.whisker_lo), cx + w / 4, f.y(b.whisker_lo), "cap");
  s += line(cx - w / 4, f.y(b.whisker_hi), cx + w / 4, f.y(b.whisker_hi), "cap");
  s += "<rect class=\"iqr\" x=\"" + fixed(cx - w / 2) + "\" y=\"" + fixed(f.y(b.q3)) + "\" width=\"" + fixed(w) +
       "\" height=\"" + fixed(f.y(b.q1) - f.y(b.q3)) + "\"" + (fill.empty() ? "" : " style=\"fill:" + fill + "\"") +
       "/>\n";
  s += line(cx - w / 2, f.y(b.median), cx + w / 2, f.y(b.median), "median");
  return s + dots(f, cx, w, values, subjects, b);
}

std::string legend(const Frame& f, const std::vector<std::string>& names, const std::vector<std::string>& colours) {
  std::string s = "<g class=\"legend\">\n";
  const double x = f.width - f.right + 16.0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double y = f.top + 4.0 + 16.0 * static_cast<double>(i);
    s.append("<rect class=\"swatch\" x=\"").append(fixed(x)).append("\" y=\"").append(fixed(y));
    s.append("\" width=\"12\" height=\"12\" style=\"fill:").append(colours.at(i)).append("\"/>\n");
    s += text(x + 18.0, y + 10.0, "start", xmlEscape(names[i]));
  }
  return s + "</g>\n";
}

std::string lineLegend(const Frame& f, const std::vector<std::string>& names, const std::vector<std::string>& colours,
                       const std::vector<std::string>& dashes) {
  std::string s = "<g class=\"legend\">\n";
  const double x = f.width - f.right + 16.0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double y = f.top + 10.0 + 16.0 * static_cast<double>(i);
    s.append("<line class=\"sample\" x1=\"").append(fixed(x)).append("\" y1=\"").append(fixed(y));
    s.append("\" x2=\"").append(fixed(x + 22.0)).append("\" y2=\"").append(fixed(y));
    s.append("\" style=\"stroke-width:2;stroke:").append(colours.at(i));
    if (!dashes.at(i).empty()) s.append(";stroke-dasharray:").append(dashes[i]);
    s.append("\"/>\n");
    s += text(x + 28.0, y + 4.0, "start", xmlEscape(names[i]));
  }
  return s + "</g>\n";
}

std::string paletteColour(std::size_t i) {
  static const char* const colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                        "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return colours[i % (sizeof colours / sizeof colours[0])];
}

std::pair<double, double> valueRange(const std::vector<std::vector<double>>& columns) {
  bool any = false;
  double lo = 0.0, hi = 0.0;
  for (const auto& column : columns)
    for (double v : column) {
      lo = any ? std::min(lo, v) : v;
      hi = any ? std::max(hi, v) : v;
      any = true;
    }
  return {lo, hi};
}

}  // namespace aramis::study::svg
