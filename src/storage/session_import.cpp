#include "aramis/storage/session_import.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <vector>

namespace aramis::storage {

namespace {

SampleRow sampleRow(int track, std::int64_t seq, const io::TrajectorySample& s) {
  SampleRow r;
  r.track = track;
  r.seq = seq;
  r.t = s.t;
  for (int k = 0; k < 3; ++k) r.pose[k] = s.position[k];
  r.pose[3] = s.orientation.w();
  r.pose[4] = s.orientation.x();
  r.pose[5] = s.orientation.y();
  r.pose[6] = s.orientation.z();
  r.grip = s.grip;
  for (int k = 0; k < 3; ++k) r.force[k] = s.force[k];
  return r;
}

}  // namespace

std::int32_t activityAt(const ActivityTimeline& activity, double t) {
  const auto after = std::upper_bound(activity.begin(), activity.end(), t + 1e-9,
                                      [](double at, const std::pair<double, std::int32_t>& a) { return at < a.first; });
  return after == activity.begin() ? 0 : std::prev(after)->second;
}

Id storeRecordingAsSession(Store& store, SessionInfo info, const io::Recording& recording,
                           const ActivityTimeline& activity) {
  info.started = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const Id session = store.startSession(info);
  double last = 0.0;
  for (const auto& [track, samples] : recording.tracks) {
    std::vector<SampleRow> rows;
    rows.reserve(samples.size());
    for (const io::TrajectorySample& s : samples) {
      rows.push_back(sampleRow(track, static_cast<std::int64_t>(rows.size()), s));
      rows.back().activity = activityAt(activity, s.t);
      last = std::max(last, s.t);
    }
    if (!rows.empty()) store.insertSamples(session, rows.data(), rows.size());
  }
  store.endSession(session, info.started + last);
  return session;
}

}  // namespace aramis::storage
