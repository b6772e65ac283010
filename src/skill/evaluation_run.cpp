// The evaluation loop and its JSON (evaluation.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <string>

#include "aramis/skill/evaluation.hpp"

namespace aramis::skill {

namespace {

std::vector<TaskletDuration> durations(const SkillResult& r, const nlohmann::json& knowledge) {
  std::vector<TaskletDuration> out;
  const nlohmann::json& tasklets = knowledge.at("tasklets");
  for (const InstantiatedPrimitive& p : r.primitives) {
    const std::string id = p.id.str();
    const auto k = tasklets.find(id);
    const bool known = k != tasklets.end() && k->contains("duration_s") && k->at("duration_s").is_number();
    const double learned = known ? k->at("duration_s").get<double>() : std::nan("");
    out.push_back({id, learned, p.t1 - p.t0});
  }
  return out;
}

double learnedDuration(const nlohmann::json& knowledge) {
  std::map<std::string, double> per_track;
  for (const auto& [key, k] : knowledge.at("tasklets").items())
    if (k.is_object() && k.contains("duration_s") && k.at("duration_s").is_number())
      per_track[key.substr(0, key.find('.'))] += k.at("duration_s").get<double>();
  double longest = 0.0;
  for (const auto& [track, d] : per_track) longest = std::max(longest, d);
  return longest;
}

std::vector<SyncError> syncErrors(const nlohmann::json& knowledge) {
  std::vector<SyncError> out;
  for (const auto& [key, k] : knowledge.at("tasklets").items()) {
    if (!k.is_object() || k.value("type", "") != "sync" || !k.contains("heldout_rms_mm")) continue;
    const nlohmann::json& e = k.at("heldout_rms_mm");
    out.push_back({key, e.value("affine", 0.0), e.value("rnn", 0.0), "affine"});
  }
  return out;
}

bool allPassed(const std::vector<CriterionResult>& criteria) {
  return std::all_of(criteria.begin(), criteria.end(), [](const CriterionResult& c) { return !c.applies || c.passed; });
}

PlacementOutcome evaluateAt(const Instantiator& inst, const nlohmann::json& knowledge, Placement placement,
                            const CriteriaLimits& limits) {
  PlacementOutcome o;
  const auto t0 = std::chrono::steady_clock::now();
  const SkillResult r = inst.apply(knowledge, placement.scene);
  o.apply_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  o.instantiated = r.ok;
  o.reason = r.reason;
  if (r.ok) {
    o.criteria = checkCriteria(r, placement.scene, knowledge, limits);
    o.success = allPassed(o.criteria);
    o.duration_s = r.duration;
    o.tasklets = durations(r, knowledge);
  }
  o.placement = std::move(placement);
  return o;
}

nlohmann::ordered_json criterionJson(const CriterionResult& c) {
  nlohmann::ordered_json j;
  j["id"] = c.id;
  j["name"] = c.name;
  j["applies"] = c.applies;
  j["passed"] = c.passed;
  j["value"] = c.value;
  j["limit"] = c.limit;
  if (!c.detail.empty()) j["detail"] = c.detail;
  return j;
}

nlohmann::ordered_json outcomeJson(const PlacementOutcome& o) {
  const Placement& p = o.placement;
  nlohmann::ordered_json j;
  j["placement"] = p.index;
  j["tilt_deg"] = p.tilt_deg;
  j["tilt_axis"] = {p.tilt_axis.x(), p.tilt_axis.y(), p.tilt_axis.z()};
  j["shift_mm"] = {p.shift_mm.x(), p.shift_mm.y(), p.shift_mm.z()};
  j["obstacles"] = p.scene.obstacles.size();
  j["draws"] = p.draws;
  j["base"] = p.from_demonstration ? "demonstration" : "situs";
  j["instantiated"] = o.instantiated;
  j["success"] = o.success;
  if (!o.instantiated) j["reason"] = o.reason;
  j["duration_s"] = o.duration_s;
  j["apply_ms"] = o.apply_ms;
  j["criteria"] = nlohmann::ordered_json::array();
  for (const CriterionResult& c : o.criteria) j["criteria"].push_back(criterionJson(c));
  return j;
}

// Per criterion (by name): on how many instantiated placements it applied and passed.
nlohmann::ordered_json criteriaSummary(const Evaluation& e) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  std::map<std::string, std::size_t> row;
  for (const PlacementOutcome& o : e.outcomes)
    for (const CriterionResult& c : o.criteria) {
      if (!row.count(c.name)) {
        row[c.name] = out.size();
        out.push_back({{"id", c.id}, {"name", c.name}, {"applied", 0}, {"passed", 0}});
      }
      nlohmann::ordered_json& r = out[row[c.name]];
      if (!c.applies) continue;
      r["applied"] = r["applied"].get<int>() + 1;
      if (c.passed) r["passed"] = r["passed"].get<int>() + 1;
    }
  return out;
}

nlohmann::ordered_json durationSummary(const Evaluation& e) {
  std::map<std::string, std::pair<double, std::vector<double>>> by_id;
  for (const PlacementOutcome& o : e.outcomes)
    for (const TaskletDuration& d : o.tasklets) {
      by_id[d.id].first = d.learned_s;
      by_id[d.id].second.push_back(d.instantiated_s);
    }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (auto& [id, v] : by_id) {
    std::vector<double>& xs = v.second;
    std::sort(xs.begin(), xs.end());
    out.push_back({{"tasklet", id},
                   {"learned_s", v.first},
                   {"instantiated_min_s", xs.front()},
                   {"instantiated_median_s", xs[xs.size() / 2]},
                   {"instantiated_max_s", xs.back()}});
  }
  return out;
}

}  // namespace

int Evaluation::successes() const {
  return static_cast<int>(std::count_if(outcomes.begin(), outcomes.end(), [](const auto& o) { return o.success; }));
}

int Evaluation::refusals() const {
  return static_cast<int>(
      std::count_if(outcomes.begin(), outcomes.end(), [](const auto& o) { return !o.instantiated; }));
}

Evaluation evaluateSkill(const Instantiator& instantiator, const nlohmann::json& knowledge, PlacementDrawer& placements,
                         int count, const CriteriaLimits& limits) {
  Evaluation e;
  e.sync = syncErrors(knowledge);
  e.learned_duration_s = learnedDuration(knowledge);
  for (int i = 0; i < count; ++i) e.outcomes.push_back(evaluateAt(instantiator, knowledge, placements.next(), limits));
  return e;
}

nlohmann::ordered_json evaluationJson(const Evaluation& e) {
  nlohmann::ordered_json j;
  j["placements"] = e.outcomes.size();
  j["successes"] = e.successes();
  j["refusals"] = e.refusals();
  j["success_rate"] =
      e.outcomes.empty() ? 0.0 : static_cast<double>(e.successes()) / static_cast<double>(e.outcomes.size());
  j["criteria"] = criteriaSummary(e);
  j["learned_duration_s"] = e.learned_duration_s;
  j["durations"] = durationSummary(e);
  j["sync"] = nlohmann::ordered_json::array();
  for (const SyncError& s : e.sync)
    j["sync"].push_back({{"tasklet", s.id},
                         {"affine_rms_mm", s.affine_rms_mm},
                         {"network_rms_mm", s.network_rms_mm},
                         {"used", s.used}});
  j["outcomes"] = nlohmann::ordered_json::array();
  for (const PlacementOutcome& o : e.outcomes) j["outcomes"].push_back(outcomeJson(o));
  return j;
}

}  // namespace aramis::skill
