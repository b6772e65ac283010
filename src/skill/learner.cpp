#include "aramis/skill/learner.hpp"

#include "aramis/skill/events.hpp"
#include "aramis/skill/features.hpp"

namespace aramis::skill {

LearnOutcome learnDemonstration(const Task& task, const io::Recording& recording) {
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
