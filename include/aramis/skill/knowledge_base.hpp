#pragma once
// The task-specific knowledge base of thesis 5.7.3 (fig. 5.11) on top of the storage
// layer's Store: an accepted demonstration is stored as its trajectory plus one
// primitive record (track, index, type, t0, t1, features JSON) per tasklet, and the
// knowledge of a task is combined from all its stored demonstrations.
#include <nlohmann/json.hpp>
#include <string>

#include "aramis/skill/learner.hpp"
#include "aramis/storage/store.hpp"

namespace aramis::skill {

class KnowledgeBase {
 public:
  explicit KnowledgeBase(storage::Store& store) : store_(store) {}

  // Imports the recording under `name` and saves the demonstration; returns its id.
  storage::Id save(const Task& task, const std::string& name, const io::Recording& recording,
                   const LearnOutcome& learned);
  // Saves the demonstration of a trajectory the store already holds (`trajectory`, its id); returns its id.
  storage::Id save(const Task& task, storage::Id trajectory, const LearnOutcome& learned);
  // The combined knowledge of a task (features.hpp combineKnowledge).
  nlohmann::json knowledge(const Task& task);
  // Every stored demonstration: id, task, trajectory, primitive count.
  nlohmann::json list();

 private:
  storage::Store& store_;
};

}  // namespace aramis::skill
