// Synchronized tasklets (thesis 5.7.4, eq. 5.15-5.20): the learned affine map applied to the instantiated
// partner, in task-frame coordinates, at the partner's sample times; linked by a straight move.
#include <Eigen/Dense>

#include "instantiation_detail.hpp"

namespace aramis::skill::inst {

namespace {

Eigen::Matrix<double, 3, 4> affineOf(const Context& c, const TaskletDef& def, const nlohmann::json& k) {
  if (!k.contains("affine") || !k.at("affine").contains("map") || k.at("affine").at("map").size() != 12)
    throw Refusal(describe(c.task, def.id) + ": the knowledge base holds no affine map for it");
  const nlohmann::json& m = k.at("affine").at("map");
  Eigen::Matrix<double, 3, 4> a;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 4; ++j)
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m.at(4 * i + j).get<double>();
  return a;
}

}  // namespace

TaskletInstance instantiateSync(Context& c, const TaskletDef& def, const TrackState& current) {
  const nlohmann::json& k = c.learned(def);
  const Eigen::Matrix<double, 3, 4> map = affineOf(c, def, k);
  const TaskletInstance& partner = c.done.at(def.partner->str());
  const Eigen::Isometry3d task_T_basis = c.basis_T_task.inverse();
  const auto retract = c.sync_retract_mm.find(def.id.str());
  const Vec back =
      retract == c.sync_retract_mm.end() ? Vec::Zero() : Vec(-retract->second * (current.q * Vec::UnitX()));
  std::vector<Waypoint> pts;
  for (const Waypoint& w : partner.main.points()) {
    Waypoint o;
    o.t = w.t;
    o.p = c.toBasis(Vec(map.leftCols<3>() * (task_T_basis * w.p) + map.col(3))) + back;
    o.q = current.q;
    o.grip = current.grip;
    pts.push_back(o);
  }
  TaskletInstance inst;
  inst.lead_in = linkMove(c, current, pts.front().p, current.q);
  inst.main = Piece(std::move(pts));
  applyEndGrip(def, inst.main);
  return inst;
}

std::vector<TaskletRef> geometryDependencies(const Context& c, const TaskletDef& def) {
  std::vector<TaskletRef> out;
  if (def.type == TaskletType::kSync && def.partner) out.push_back(*def.partner);
  if (const auto it = c.settings.programmed.find(def.id.str()); it != c.settings.programmed.end())
    if (it->second.target_end) out.push_back(*it->second.target_end);
  return out;
}

}  // namespace aramis::skill::inst
