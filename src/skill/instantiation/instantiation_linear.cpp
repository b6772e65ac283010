// Linear and force-controlled tasklets (thesis 5.7.4): learned poses mapped into the new task frame.
#include <algorithm>
#include <cmath>

#include "instantiation_detail.hpp"

namespace aramis::skill::inst {

namespace {

// The learned duration, stretched where the linked distance would make the minimum-jerk peak speed exceed
// 90 % of the tip speed limit (the learned start need not coincide with where the track now is).
double safeDuration(const Context& c, double learned_s, double distance_mm) {
  return std::max({learned_s, 0.1, 1.875 * distance_mm / (0.9 * c.tip_speed_max_mm_s)});
}

}  // namespace

Vec heldBackBeforeSync(const Context& c, const TaskletDef& def, const Quat& q) {
  const TaskletDef* next = c.task.tasklet({def.id.track, def.id.index + 1});
  if (!next || next->type != TaskletType::kSync) return Vec::Zero();
  const auto it = c.sync_retract_mm.find(next->id.str());
  return it == c.sync_retract_mm.end() ? Vec::Zero() : Vec(-it->second * (q * Vec::UnitX()));
}

TaskletInstance instantiateLinear(Context& c, const TaskletDef& def, const TrackState& current) {
  const nlohmann::json& k = c.learned(def);
  const Quat q = c.toBasis(quatOf(k.at("end").at("q")));
  const Vec p = c.toBasis(vecOf(k.at("end").at("p"))) + heldBackBeforeSync(c, def, q);
  TaskletInstance inst;
  inst.main = straightMove(current, p, q, safeDuration(c, k.at("duration_s").get<double>(), (p - current.p).norm()));
  applyEndGrip(def, inst.main);
  return inst;
}

// Pull along the learned direction from where the track is, planned `elongation` beyond the learned end (the
// force may be reached later than in the demonstration); the gripper opens there (the latest point at which the
// controller's force trigger can open it) and the tip returns to the learned end. The force column carries the
// expected force: rising to the learned peak at the learned end.
TaskletInstance instantiateForce(Context& c, const TaskletDef& def, const TrackState& current) {
  const nlohmann::json& k = c.learned(def);
  const Vec pull = c.dirToBasis(vecOf(k.at("end").at("p")) - vecOf(k.at("start").at("p")));
  const Vec peak = c.dirToBasis(vecOf(k.at("peak_force")));
  const double e = c.settings.elongation;
  const double learned_s = k.at("duration_s").get<double>();
  const Vec far = current.p + (1.0 + e) * pull;
  const Vec back = current.p + pull;
  Piece out = straightMove(current, far, current.q, safeDuration(c, learned_s * (1.0 + e), (1.0 + e) * pull.norm()));
  std::vector<Waypoint> pts = out.points();
  const double len2 = std::max(pull.squaredNorm(), 1e-12);
  for (Waypoint& w : pts) w.f = std::min(1.0, (w.p - current.p).dot(pull) / len2) * peak;
  TrackState opened{far, current.q, current.grip};
  if (def.end == EventType::kGripOpen) opened.grip = 0.0;
  if (def.end == EventType::kGripClose) opened.grip = 1.0;
  Waypoint at_open = pts.back();
  at_open.grip = opened.grip;
  at_open.f = Vec::Zero();
  pts.push_back(at_open);
  if (e > 0.0) {
    appendAfter(pts, straightMove(opened, back, current.q, safeDuration(c, learned_s * e, e * pull.norm())));
  }
  TaskletInstance inst;
  inst.main = Piece(std::move(pts));
  return inst;
}

}  // namespace aramis::skill::inst
