#include "aramis/storage/session_import.hpp"

#include <chrono>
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

Id storeRecordingAsSession(Store& store, SessionInfo info, const io::Recording& recording) {
  info.started = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const Id session = store.startSession(info);
  double last = 0.0;
  for (const auto& [track, samples] : recording.tracks) {
    std::vector<SampleRow> rows;
    rows.reserve(samples.size());
    for (const io::TrajectorySample& s : samples) {
      rows.push_back(sampleRow(track, static_cast<std::int64_t>(rows.size()), s));
      last = std::max(last, s.t);
    }
    if (!rows.empty()) store.insertSamples(session, rows.data(), rows.size());
  }
  store.endSession(session, info.started + last);
  return session;
}

}  // namespace aramis::storage
