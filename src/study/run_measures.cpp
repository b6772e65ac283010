#include "aramis/study/run_measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aramis::study {

namespace {

double forceNorm(const storage::SampleRow& s) {
  return std::sqrt(s.force[0] * s.force[0] + s.force[1] * s.force[1] + s.force[2] * s.force[2]);
}

double distance(const storage::SampleRow& a, const storage::SampleRow& b) {
  const double dx = b.pose[0] - a.pose[0], dy = b.pose[1] - a.pose[1], dz = b.pose[2] - a.pose[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Per track: the path, and the force integrated over each sample's interval (to the next sample), so that an
// uneven sampling rate does not weigh some stretches more than others.
void trackMeasures(int track, const std::vector<storage::SampleRow>& rows, const MeasureOptions& o,
                   std::vector<std::pair<std::string, double>>& out) {
  double path = 0.0, peak = 0.0, force_time = 0.0, above = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double f = forceNorm(rows[i]);
    peak = std::max(peak, f);
    if (i + 1 == rows.size()) break;
    path += distance(rows[i], rows[i + 1]);
    const double dt = rows[i + 1].t - rows[i].t;
    force_time += f * dt;
    if (f > o.force_threshold_n) above += dt;
  }
  const double span = rows.back().t - rows.front().t;
  const std::string k = "_t" + std::to_string(track);
  out.emplace_back("path_length_mm" + k, path);
  out.emplace_back("peak_force_n" + k, peak);
  out.emplace_back("mean_force_n" + k, span > 0.0 ? force_time / span : forceNorm(rows.front()));
  out.emplace_back("time_above_force_s" + k, above);
}

// The annotation is the same on every track (the operator's); it is read from the track with the most samples.
void activityMeasures(const std::map<int, std::vector<storage::SampleRow>>& samples,
                      std::vector<std::pair<std::string, double>>& out) {
  if (samples.empty()) return;
  const auto longest = std::max_element(samples.begin(), samples.end(),
                                        [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
  const std::vector<storage::SampleRow>& rows = longest->second;
  std::map<int, std::pair<int, double>> codes;  // code -> (times entered, time)
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int code = rows[i].activity;
    if (code <= 0) continue;
    auto& c = codes[code];
    if (i == 0 || rows[i - 1].activity != code) ++c.first;
    if (i + 1 < rows.size()) c.second += rows[i + 1].t - rows[i].t;
  }
  for (const auto& [code, c] : codes) {
    out.emplace_back("activity_count_c" + std::to_string(code), c.first);
    out.emplace_back("activity_time_s_c" + std::to_string(code), c.second);
  }
}

}  // namespace

std::vector<std::pair<std::string, double>> runMeasures(const std::map<int, std::vector<storage::SampleRow>>& samples,
                                                        const MeasureOptions& options) {
  std::vector<std::pair<std::string, double>> out;
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const auto& [track, rows] : samples) {
    if (rows.empty()) continue;
    first = std::min(first, rows.front().t);
    last = std::max(last, rows.back().t);
  }
  if (!(last >= first)) return out;
  out.emplace_back("completion_time_s", last - first);
  for (const auto& [track, rows] : samples)
    if (!rows.empty()) trackMeasures(track, rows, options, out);
  activityMeasures(samples, out);
  return out;
}

std::map<int, std::vector<storage::SampleRow>> loadSessionSamples(storage::Store& store, storage::Id session) {
  std::map<int, std::vector<storage::SampleRow>> samples;
  for (int track = 1; track <= 16; ++track)
    if (auto list = store.loadSamples(session, track); !list.empty()) samples.emplace(track, std::move(list));
  return samples;
}

}  // namespace aramis::study
