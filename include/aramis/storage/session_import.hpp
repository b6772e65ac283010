#pragma once
// A format-1 recording (tip poses, grip, forces per track) stored as a recorded session of the store, as the
// recorder would have written it: the study panel stores a GUI console run this way, so that its samples carry
// the run's tags and `aramis-cli study measures` measures it like a run of `aramis-cli teleop --db`.
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/storage/store.hpp"

namespace aramis::storage {

// One session (info.name, setup, program, operator, tags; started now, ended at the recording's last time) with
// every sample of every track in time order (seq from 0 per track, no joints, no pedals, no activity).
Id storeRecordingAsSession(Store& store, SessionInfo info, const io::Recording& recording);

}  // namespace aramis::storage
