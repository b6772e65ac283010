#pragma once
// A format-1 recording (tip poses, grip, forces per track) stored as a recorded session of the store, as the
// recorder would have written it: the study panel stores a GUI console run this way, so that its samples carry
// the run's tags and the operator's activity annotation and `aramis-cli study measures` measures it like a run of
// `aramis-cli teleop --db`.
#include <cstdint>
#include <utility>
#include <vector>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/storage/store.hpp"

namespace aramis::storage {

// The current-activity annotation of a recording (thesis 3.4.1): (t, code) pairs in ascending t, each code holding
// from its t (recording time) until the next pair; 0 (none) before the first.
using ActivityTimeline = std::vector<std::pair<double, std::int32_t>>;

// The code `activity` holds at time t.
std::int32_t activityAt(const ActivityTimeline& activity, double t);

// One session (info.name, setup, program, operator, tags; started now, ended at the recording's last time) with
// every sample of every track in time order (seq from 0 per track, no joints, no pedals), each sample's activity
// the code `activity` holds at its time.
Id storeRecordingAsSession(Store& store, SessionInfo info, const io::Recording& recording,
                           const ActivityTimeline& activity = {});

}  // namespace aramis::storage
