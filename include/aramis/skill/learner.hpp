#pragma once
// The skill-learning pipeline of thesis 5.7 for one demonstration: prepare (resample,
// initial condition, idle chunks, events), decompose against the task, extract the
// features of every primitive. Storing is the knowledge base's job (knowledge_base.hpp).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/skill/decomposition.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {

struct LearnOutcome {
  bool accepted = false;
  std::string reason;                    // rejected: names track, tasklet and what failed
  Decomposition decomposition;           // accepted: the primitives, by track then index
  std::vector<nlohmann::json> features;  // one per primitive, same order
  Prepared prepared;                     // the resampled tracks, spans and detected events (when prepare passed)
  bool prepared_ok = false;              // prepare passed (events and spans are set)
  int retry = 0;                         // accepted with the task's thresholds (0) or with its retry N (1-based)
};

// Prepares, decomposes and extracts the features with the task's thresholds; where that rejects the demonstration,
// again with each of the task's retries in order (Task::retries): the first accepted wins. A rejection reports the
// reason of the task's own thresholds.
LearnOutcome learnDemonstration(const Task& task, const io::Recording& recording);

// The primitives list of docs/cli.md "skill": [{"track":1,"index":1,"type":"linear","t0":..,"t1":..},...], each
// extended by "why" (which candidate was chosen and the figures of its checks).
nlohmann::ordered_json primitivesJson(const Decomposition& d);  // keys in the order of docs/cli.md "skill"

}  // namespace aramis::skill
