#pragma once
// Box plots of a study's measures by condition (thesis fig. 4.2, 4.3; docs/study.md "Report"): the box
// statistics of one condition's values, and the plot of one measure as hand-written SVG and as the CSV of the
// numbers plotted. Headless, no dependency beyond the standard library.
#include <cstddef>
#include <string>
#include <vector>

#include "aramis/study/measures.hpp"

namespace aramis::study {

// The p-quantile (0 <= p <= 1) of sorted, non-empty values by linear interpolation between closest ranks
// (Hyndman & Fan type 7, numpy's default): h = (n - 1) p, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]).
double quantileSorted(const std::vector<double>& sorted, double p);

struct BoxStats {
  std::size_t n = 0;
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0;
  double whisker_lo = 0.0, whisker_hi = 0.0;  // the most extreme values within 1.5 IQR of the box
  std::vector<double> outliers;               // values beyond the whiskers, ascending
};
// Tukey's box of non-empty values: quartiles by quantileSorted, whiskers to the smallest value >= q1 - 1.5 IQR
// and the largest <= q3 + 1.5 IQR, everything else an outlier.
BoxStats boxStats(std::vector<double> values);

// The unit a measure's name ends in ("knot.completion_time_s" -> "s", "peak_force_n_t1" -> "N": a trailing
// _tK or _cC index is skipped); "" when none is known.
std::string measureUnit(const std::string& measure);

// One measure's values by condition (conditions[j] is column j of m.values).
struct BoxPlotInput {
  const Measure* measure = nullptr;
  std::vector<std::string> conditions;
  double friedman_statistic = 0.0, friedman_p = 1.0;
};

// `n,min,q1,median,q3,max,whisker_lo,whisker_hi,outliers` of one box (shortest round-trip numbers, outliers
// ';'-separated): the cells the box CSVs share.
std::string boxStatsCells(const BoxStats& b);

// The value axis's label: the measure's name and its unit in brackets, escaped ("time_s [s]").
std::string axisName(const std::string& measure);

// `condition,n,min,q1,median,q3,max,whisker_lo,whisker_hi,outliers`, outliers ';'-separated; conditions in
// order.
std::string boxPlotCsv(const BoxPlotInput& in);
// The box plot as a standalone SVG document (no XML declaration, so it also inlines into HTML): one
// <g class="box" data-condition="..."> per condition in order, each subject's value as a jittered point,
// outliers marked, a value axis with ticks labelled with the measure and its unit, the Friedman p in the title.
std::string boxPlotSvg(const BoxPlotInput& in);

// Escapes & < > " ' for XML and HTML text and attribute values.
std::string xmlEscape(const std::string& text);

// Ticks of a value axis over [lo, hi]: multiples of 1, 2 or 5 times a power of ten, about `count` of them,
// covering the range (the first <= lo, the last >= hi).
std::vector<double> axisTicks(double lo, double hi, int count);

}  // namespace aramis::study
