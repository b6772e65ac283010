#include "aramis/skill/knowledge_base.hpp"

#include "aramis/model/json_reader.hpp"
#include "aramis/skill/features.hpp"

namespace aramis::skill {

storage::Id KnowledgeBase::save(const Task& task, const std::string& name, const io::Recording& recording,
                                const LearnOutcome& learned) {
  return save(task, store_.importTrajectory(name, recording), learned);
}

storage::Id KnowledgeBase::save(const Task& task, storage::Id trajectory, const LearnOutcome& learned) {
  storage::DemonstrationRecord rec;
  rec.trajectory_id = trajectory;
  rec.task_name = task.name;
  rec.accepted = true;
  for (std::size_t i = 0; i < learned.decomposition.primitives.size(); ++i) {
    const PrimitiveSpan& p = learned.decomposition.primitives[i];
    storage::PrimitiveRecord pr;
    pr.track = p.id.track;
    pr.index = p.id.index;
    pr.type = toString(p.type);
    pr.t0 = p.t0;
    pr.t1 = p.t1;
    pr.features_json = learned.features[i].dump();
    rec.primitives.push_back(pr);
  }
  return store_.saveDemonstration(rec);
}

nlohmann::json KnowledgeBase::knowledge(const Task& task) {
  std::vector<DemoFeatures> demos;
  for (const storage::DemonstrationRecord& d : store_.loadKnowledge(task.name)) {
    if (!d.accepted) continue;
    DemoFeatures f;
    for (const storage::PrimitiveRecord& p : d.primitives)
      f[std::to_string(p.track) + "." + std::to_string(p.index)] = model::parseJson(
          p.features_json, "knowledge of task '" + task.name + "', demonstration " + std::to_string(d.id));
    demos.push_back(std::move(f));
  }
  return combineKnowledge(task, demos);
}

nlohmann::json KnowledgeBase::list() {
  nlohmann::json out = nlohmann::json::array();
  for (const storage::KnowledgeEntry& e : store_.listKnowledge())
    out.push_back({{"demonstration", e.demonstration_id},
                   {"trajectory", e.trajectory_id},
                   {"task", e.task_name},
                   {"accepted", e.accepted},
                   {"primitives", e.primitives}});
  return out;
}

}  // namespace aramis::skill
