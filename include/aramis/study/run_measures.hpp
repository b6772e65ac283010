#pragma once
// Task measures of one recorded run (docs/study.md "Task measures"), computed from the stored
// samples of its session: completion time, path length per instrument, peak and mean force, time above a
// force threshold, and per activity code of the annotation how often it was entered and for how long.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "aramis/storage/store.hpp"

namespace aramis::study {

struct MeasureOptions {
  double force_threshold_n = 2.0;  // time_above_force counts samples whose |force| exceeds this
};

// (name, value) pairs in a fixed order: completion_time_s, then per track (ascending) path_length_mm_tK,
// peak_force_n_tK, mean_force_n_tK, time_above_force_s_tK, then per activity code c > 0 (ascending, every track
// together: the annotation is the operator's) activity_count_cC and activity_time_s_cC. `samples` by track, each
// in time order; a track without samples is left out.
std::vector<std::pair<std::string, double>> runMeasures(const std::map<int, std::vector<storage::SampleRow>>& samples,
                                                        const MeasureOptions& options = {});

// The samples of a recorded session by track (tracks 1 .. 16, those with samples), each in time order.
std::map<int, std::vector<storage::SampleRow>> loadSessionSamples(storage::Store& store, storage::Id session);

}  // namespace aramis::study
