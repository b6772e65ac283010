// Force progressions as SVG and CSV (include/aramis/study/force_plot.hpp), drawn with svg_plot's pieces.
#include "aramis/study/force_plot.hpp"

#include <algorithm>

#include "aramis/io/csv.hpp"
#include "aramis/study/box_plot.hpp"
#include "svg_plot.hpp"

namespace aramis::study {

std::string forcePlotCsv(const std::vector<ForceProgression>& progressions) {
  std::string text = "condition,track,runs,u,mean_n,min_n,max_n\n";
  for (const ForceProgression& p : progressions) {
    std::string head = p.condition;
    head.append(",").append(std::to_string(p.track)).append(",").append(std::to_string(p.runs)).append(",");
    for (std::size_t i = 0; i < p.u.size(); ++i) {
      text.append(head).append(io::formatNumber(p.u[i])).append(",").append(io::formatNumber(p.mean[i]));
      text.append(",").append(io::formatNumber(p.min[i])).append(",").append(io::formatNumber(p.max[i])).append("\n");
    }
  }
  return text;
}

namespace {

// Index of `name` in `list`, appended when new.
std::size_t slotOf(std::vector<std::string>& list, const std::string& name) {
  const auto it = std::find(list.begin(), list.end(), name);
  if (it != list.end()) return static_cast<std::size_t>(it - list.begin());
  list.push_back(name);
  return list.size() - 1;
}

std::string points(const svg::Frame& f, const std::vector<double>& u, const std::vector<double>& v, bool reversed) {
  std::string s;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const std::size_t i = reversed ? u.size() - 1 - k : k;
    s.append(svg::fixed(f.xAt(u[i]))).append(",").append(svg::fixed(f.y(v[i]))).append(" ");
  }
  return s;
}

// The dash array of the k-th track of a figure: solid, dashed, dotted, dash-dotted.
std::string dashOf(std::size_t k) {
  static const char* const dashes[] = {"", "8 4", "2 3", "8 3 2 3"};
  return dashes[k % 4];
}

std::string curve(const svg::Frame& f, const ForceProgression& p, const std::string& colour, const std::string& dash) {
  std::string s = "<g class=\"curve\" data-condition=\"" + xmlEscape(p.condition) + "\" data-track=\"";
  s.append(std::to_string(p.track)).append("\" data-runs=\"").append(std::to_string(p.runs)).append("\">\n");
  s.append("<polygon class=\"band\" style=\"fill:").append(colour).append("\" points=\"");
  s.append(points(f, p.u, p.min, false)).append(points(f, p.u, p.max, true)).append("\"/>\n");
  s.append("<polyline class=\"mean\" style=\"stroke:").append(colour);
  if (!dash.empty()) s.append(";stroke-dasharray:").append(dash);
  s.append("\" points=\"").append(points(f, p.u, p.mean, false)).append("\"/>\n");
  return s + "</g>\n";
}

std::string timeAxis(const svg::Frame& f) {
  std::string s = "<g class=\"time-axis\">\n";
  for (int i = 0; i <= 5; ++i) {
    const double u = 0.2 * i, x = f.xAt(u);
    s += svg::line(x, f.y(f.lo), x, f.y(f.lo) + 5.0, "tick");
    s += svg::text(x, f.y(f.lo) + 18.0, "middle", svg::label(u, 2));
  }
  s += svg::text(f.xAt(0.5), f.height - 18.0, "middle", "time, normalised (0: each run's first sample, 1: its last)");
  return s + "</g>\n";
}

double highest(const std::vector<ForceProgression>& progressions) {
  double hi = 0.0;
  for (const ForceProgression& p : progressions)
    for (double v : p.max) hi = std::max(hi, v);
  return hi;
}

}  // namespace

std::string forcePlotSvg(const std::string& task, const std::vector<ForceProgression>& progressions) {
  svg::Frame f;
  f.width = 760.0;
  f.right = 170.0;
  const std::vector<double> ticks = axisTicks(0.0, highest(progressions), 6);
  f.lo = ticks.front();
  f.hi = ticks.back();
  std::string s = svg::open(f, ".band{fill-opacity:0.18;stroke:none}.mean{fill:none;stroke-width:2}");
  s += svg::text(f.width / 2, 22.0, "middle", "Force over time" + (task.empty() ? "" : ": " + xmlEscape(task)),
                 " class=\"title\"");
  s += svg::text(f.width / 2, 42.0, "middle", "mean |f| over each condition's runs, band from min to max");
  s += svg::valueAxis(f, ticks, "|f| [N]") + timeAxis(f);
  std::vector<std::string> conditions, tracks, names, colours, dashes;
  for (const ForceProgression& p : progressions) {
    colours.push_back(svg::paletteColour(slotOf(conditions, p.condition)));
    dashes.push_back(dashOf(slotOf(tracks, std::to_string(p.track))));
    s += curve(f, p, colours.back(), dashes.back());
    names.push_back(p.condition);
    names.back().append(", track ").append(std::to_string(p.track));
  }
  return s + svg::lineLegend(f, names, colours, dashes) + "</svg>\n";
}

}  // namespace aramis::study
