#include "aramis/skill/learner.hpp"

#include "aramis/skill/events.hpp"
#include "aramis/skill/features.hpp"

namespace aramis::skill {

namespace {

LearnOutcome learnOnce(const Task& task, const io::Recording& recording) {
  LearnOutcome out;
  const PrepareResult prepared = prepare(task, recording);
  if (!prepared.reason.empty()) {
    out.reason = prepared.reason;
    return out;
  }
  out.prepared = prepared.prepared;
  out.prepared_ok = true;
  out.decomposition = decompose(task, out.prepared);
  if (!out.decomposition.accepted) {
    out.reason = out.decomposition.reason;
    return out;
  }
  for (const PrimitiveSpan& p : out.decomposition.primitives)
    out.features.push_back(extractFeatures(task, out.prepared, p, out.decomposition.primitives));
  out.accepted = true;
  return out;
}

}  // namespace

LearnOutcome learnDemonstration(const Task& task, const io::Recording& recording) {
  LearnOutcome first = learnOnce(task, recording);
  if (first.accepted || task.retries.empty()) return first;
  Task again = task;
  for (std::size_t i = 0; i < task.retries.size(); ++i) {
    again.thresholds = task.retries[i];
    LearnOutcome out = learnOnce(again, recording);
    if (!out.accepted) continue;
    out.retry = static_cast<int>(i) + 1;
    return out;
  }
  first.reason += " (rejected with each of the task's " + std::to_string(task.retries.size()) + " retries too)";
  return first;
}

nlohmann::ordered_json primitivesJson(const Decomposition& d) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const PrimitiveSpan& p : d.primitives)
    list.push_back({{"track", p.id.track},
                    {"index", p.id.index},
                    {"type", toString(p.type)},
                    {"t0", p.t0},
                    {"t1", p.t1},
                    {"why", p.why}});
  return list;
}

}  // namespace aramis::skill
