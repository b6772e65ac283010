#pragma once
// The report's figure of force progressions (thesis fig. 2.8; docs/study.md "Report"): one task's progressions
// (force_progression.hpp) as SVG, a mean curve and a min .. max band per condition and track over normalised
// time, and as the CSV of exactly the numbers plotted. Headless, no dependency beyond the standard library.
#include <string>
#include <vector>

#include "aramis/study/force_progression.hpp"

namespace aramis::study {

// `condition,track,runs,u,mean_n,min_n,max_n`: every point of every progression given, in order (shortest
// round-trip numbers).
std::string forcePlotCsv(const std::vector<ForceProgression>& progressions);
// The plot of one task's progressions: one <g class="curve" data-condition="..." data-track="K" data-runs="N">
// each, holding the band (<polygon class="band">, min .. max) and the mean (<polyline class="mean">); colour by
// condition, dash by track; a legend; |f| [N] upwards from 0, normalised time 0 .. 1 across.
std::string forcePlotSvg(const std::string& task, const std::vector<ForceProgression>& progressions);

}  // namespace aramis::study
