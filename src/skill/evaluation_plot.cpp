// The evaluation's figure (evaluation.hpp evaluationSvg): hand-written SVG 1.1.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "aramis/skill/evaluation.hpp"

namespace aramis::skill {

namespace {

constexpr double kRowH = 22.0, kTop = 50.0, kBarX = 170.0, kBarW = 220.0, kDurX = 560.0, kDurW = 260.0;

std::string num(double a) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f", a);
  return b;
}

std::string num2(double a) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3f", a);
  return b;
}

std::string text(double x, double y, const std::string& s, const char* anchor = "start") {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" text-anchor=\"" + anchor + "\">" + s + "</text>\n";
}

std::string rect(double x, double y, double w, double h, const char* fill) {
  return "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" + num(h) + "\" fill=\"" +
         fill + "\"/>\n";
}

struct Bar {
  std::string label;
  int passed = 0, applied = 0;
};

std::vector<Bar> bars(const Evaluation& e) {
  std::vector<Bar> out{{"all criteria (success)", e.successes(), static_cast<int>(e.outcomes.size())}};
  std::map<std::string, std::size_t> row;
  for (const PlacementOutcome& o : e.outcomes)
    for (const CriterionResult& c : o.criteria) {
      if (!row.count(c.name)) {
        row[c.name] = out.size();
        out.push_back({std::to_string(c.id) + " " + c.name, 0, 0});
      }
      Bar& b = out[row[c.name]];
      b.applied += c.applies ? 1 : 0;
      b.passed += c.applies && c.passed ? 1 : 0;
    }
  return out;
}

std::string barPanel(const std::vector<Bar>& bs) {
  std::string out = text(kBarX, kTop - 14, "share of placements that pass", "start");
  for (std::size_t i = 0; i < bs.size(); ++i) {
    const double y = kTop + static_cast<double>(i) * kRowH;
    const double share = bs[i].applied ? static_cast<double>(bs[i].passed) / bs[i].applied : 0.0;
    out += "<g class=\"criterion\">" + text(kBarX - 6, y + 14, bs[i].label, "end");
    out += rect(kBarX, y + 3, kBarW, kRowH - 6, "#eeeeee") + rect(kBarX, y + 3, kBarW * share, kRowH - 6, "#4477aa");
    out +=
        text(kBarX + kBarW + 6, y + 14, std::to_string(bs[i].passed) + "/" + std::to_string(bs[i].applied)) + "</g>\n";
  }
  return out;
}

struct Range {
  double learned = 0.0;
  std::vector<double> inst;
};

std::string durationPanel(const Evaluation& e) {
  std::map<std::string, Range> by_id;
  double hi = 1e-9;
  for (const PlacementOutcome& o : e.outcomes)
    for (const TaskletDuration& d : o.tasklets) {
      by_id[d.id].learned = d.learned_s;
      by_id[d.id].inst.push_back(d.instantiated_s);
      hi = std::max({hi, std::isnan(d.learned_s) ? 0.0 : d.learned_s, d.instantiated_s});
    }
  std::string out = text(kDurX, kTop - 14, "duration per tasklet, 0 .. " + num2(hi) + " s (diamond: learned)");
  std::size_t i = 0;
  for (auto& [id, r] : by_id) {
    std::sort(r.inst.begin(), r.inst.end());
    const double y = kTop + static_cast<double>(i++) * kRowH + kRowH / 2;
    const auto xOf = [&](double v) { return kDurX + kDurW * v / hi; };
    out += "<g class=\"duration\">" + text(kDurX - 6, y + 4, id, "end");
    out += "<line x1=\"" + num(xOf(r.inst.front())) + "\" x2=\"" + num(xOf(r.inst.back())) + "\" y1=\"" + num(y) +
           "\" y2=\"" + num(y) + "\" stroke=\"#4477aa\" stroke-width=\"6\"/>\n";
    out += rect(xOf(r.inst[r.inst.size() / 2]) - 1.5, y - 7, 3, 14, "#222222");
    if (!std::isnan(r.learned))
      out += "<path d=\"M" + num(xOf(r.learned)) + "," + num(y - 6) + " l6,6 l-6,6 l-6,-6 z\" fill=\"#cc6677\"/>";
    out += "</g>\n";
  }
  return out;
}

// Per sync tasklet, the held-out RMS of the affine map and of the network (thesis fig. 6.2, 6.3), as two bars.
std::string syncPanel(const Evaluation& e, double top) {
  double hi = 1e-9;
  for (const SyncError& s : e.sync) hi = std::max({hi, s.affine_rms_mm, s.network_rms_mm});
  std::string out = text(kBarX, top, "sync mapping, held-out RMS (mm): affine (blue) against network (red)");
  for (std::size_t i = 0; i < e.sync.size(); ++i) {
    const SyncError& s = e.sync[i];
    const double y = top + 8 + static_cast<double>(i) * kRowH * 2;
    out += "<g class=\"sync\">" + text(kBarX - 6, y + 18, s.id, "end");
    out += rect(kBarX, y + 3, kBarW * s.affine_rms_mm / hi, kRowH - 6, "#4477aa") +
           text(kBarX + kBarW * s.affine_rms_mm / hi + 6, y + 14, num2(s.affine_rms_mm));
    out += rect(kBarX, y + kRowH + 3, kBarW * s.network_rms_mm / hi, kRowH - 6, "#cc6677") +
           text(kBarX + kBarW * s.network_rms_mm / hi + 6, y + kRowH + 14, num2(s.network_rms_mm)) + "</g>\n";
  }
  return out;
}

}  // namespace

std::string evaluationSvg(const Evaluation& e) {
  const std::vector<Bar> bs = bars(e);
  std::set<std::string> tasklets;
  for (const PlacementOutcome& o : e.outcomes)
    for (const TaskletDuration& d : o.tasklets) tasklets.insert(d.id);
  const double rows = static_cast<double>(std::max(bs.size(), tasklets.size()));
  const double sync_top = kTop + kRowH * rows + 24;
  const double h = sync_top + 16 + 2 * kRowH * static_cast<double>(e.sync.size()) + 12;
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"" + num(h) +
                    "\" font-family=\"sans-serif\" font-size=\"11\">\n" + rect(0, 0, 900, h, "#ffffff");
  out += text(10, 16,
              "Skill evaluation: " + std::to_string(e.successes()) + " of " + std::to_string(e.outcomes.size()) +
                  " placements succeed, " + std::to_string(e.refusals()) + " refused");
  return out + barPanel(bs) + durationPanel(e) + syncPanel(e, sync_top) + "</svg>\n";
}

}  // namespace aramis::skill
