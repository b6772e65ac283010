// Force progressions over normalised time (include/aramis/study/force_progression.hpp).
#include "aramis/study/force_progression.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "aramis/study/group_plot.hpp"
#include "aramis/study/run_measures.hpp"

namespace aramis::study {

RunSelection runSelection(const MeasureTable& table) {
  RunSelection s;
  s.conditions = table.conditions;
  for (const Measure& m : table.measures)
    if (isCompletionTime(m.name)) {
      const std::string task = m.name.size() > 17 ? m.name.substr(0, m.name.size() - 18) : "";
      s.tasks.push_back({task, std::set<std::string>(m.subjects.begin(), m.subjects.end())});
    }
  return s;
}

namespace {

double magnitudeOf(const storage::SampleRow& s) {  // as run_measures computes it
  return std::sqrt(s.force[0] * s.force[0] + s.force[1] * s.force[1] + s.force[2] * s.force[2]);
}

// The tag `key` of a session when it is a string, else "".
std::string tagText(const nlohmann::json& tags, const char* key) {
  const auto it = tags.find(key);
  return it != tags.end() && it->is_string() ? it->get<std::string>() : "";
}

bool selected(const RunSelection& sel, const ForceRun& run) {
  if (std::find(sel.conditions.begin(), sel.conditions.end(), run.condition) == sel.conditions.end()) return false;
  return std::any_of(sel.tasks.begin(), sel.tasks.end(),
                     [&](const RunSelection::Task& t) { return t.name == run.task && t.subjects.count(run.subject); });
}

// The tracks with a force, their times from the run's first sample (over every track).
void fillTracks(ForceRun& run, const std::map<int, std::vector<storage::SampleRow>>& samples) {
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const auto& [track, rows] : samples) {
    first = std::min(first, rows.front().t);
    last = std::max(last, rows.back().t);
  }
  run.duration = last - first;
  for (const auto& [track, rows] : samples) {
    ForceTrack ft{track, {}, {}};
    for (const storage::SampleRow& r : rows) {
      ft.t.push_back(r.t - first);
      ft.force.push_back(magnitudeOf(r));
    }
    if (std::any_of(ft.force.begin(), ft.force.end(), [](double f) { return f > 0.0; }))
      run.tracks.push_back(std::move(ft));
  }
}

}  // namespace

std::vector<ForceRun> loadForceRuns(storage::Store& store, const RunSelection& selection) {
  std::vector<ForceRun> runs;
  for (const storage::SessionInfo& info : store.listSessions()) {
    const nlohmann::json tags = nlohmann::json::parse(info.tags_json, nullptr, false);
    if (!tags.is_object()) continue;
    ForceRun run{info.id, tagText(tags, "subject"), tagText(tags, "condition"), tagText(tags, "task"), 0.0, {}};
    if (!selected(selection, run)) continue;
    const auto samples = loadSessionSamples(store, info.id);
    if (samples.empty()) continue;
    fillTracks(run, samples);
    runs.push_back(std::move(run));
  }
  return runs;
}

namespace {

// The force a track holds at time t: that of its last sample at or before t, before its first the first's.
double heldForce(const ForceTrack& track, double t) {
  const auto after = std::upper_bound(track.t.begin(), track.t.end(), t);
  const std::size_t i = after == track.t.begin() ? 0 : static_cast<std::size_t>(after - track.t.begin()) - 1;
  return track.force.at(i);
}

struct Accumulator {
  std::size_t runs = 0;
  std::vector<double> sum, min, max;
};

void accumulate(Accumulator& a, const ForceTrack& track, double duration, const std::vector<double>& u) {
  if (a.runs++ == 0) {
    a.sum.assign(u.size(), 0.0);
    a.min.assign(u.size(), std::numeric_limits<double>::infinity());
    a.max.assign(u.size(), -std::numeric_limits<double>::infinity());
  }
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double f = heldForce(track, u[i] * duration);
    a.sum[i] += f;
    a.min[i] = std::min(a.min[i], f);
    a.max[i] = std::max(a.max[i], f);
  }
}

ForceProgression progression(const std::string& task, const std::string& condition, int track, const Accumulator& a,
                             const std::vector<double>& u) {
  ForceProgression p{task, condition, track, a.runs, u, {}, a.min, a.max};
  for (double s : a.sum) p.mean.push_back(s / static_cast<double>(a.runs));
  return p;
}

// One task and condition: a progression per track that has runs.
void taskCondition(const std::vector<ForceRun>& runs, const std::string& task, const std::string& condition,
                   const std::vector<double>& u, std::vector<ForceProgression>& out) {
  std::map<int, Accumulator> tracks;
  for (const ForceRun& run : runs)
    if (run.task == task && run.condition == condition)
      for (const ForceTrack& t : run.tracks) accumulate(tracks[t.track], t, run.duration, u);
  for (const auto& [track, a] : tracks) out.push_back(progression(task, condition, track, a, u));
}

}  // namespace

std::vector<ForceProgression> forceProgressions(const std::vector<ForceRun>& runs, const RunSelection& selection,
                                                int points) {
  if (points < 2 || points > 100000) throw std::invalid_argument("forceProgressions: points must be 2 .. 100000");
  std::vector<double> u;
  u.reserve(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) u.push_back(static_cast<double>(i) / static_cast<double>(points - 1));
  std::vector<ForceProgression> out;
  for (const RunSelection::Task& task : selection.tasks)
    for (const std::string& condition : selection.conditions) taskCondition(runs, task.name, condition, u, out);
  return out;
}

std::vector<ForceProgression> forceProgressions(storage::Store& store, const MeasureTable& table, int points) {
  const RunSelection selection = runSelection(table);
  return forceProgressions(loadForceRuns(store, selection), selection, points);
}

}  // namespace aramis::study
