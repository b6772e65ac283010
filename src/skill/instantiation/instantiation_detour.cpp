// Link moves led round a collision (docs/skill.md "Instantiation", step 7): where the final check finds a link move
// (a straight move into a 2d or sync primitive) colliding, e.g. an instrument's shaft sweeping through another
// instrument's shaft between two learned poses that are both clear of it, the link is replaced by two straight
// moves via a point off its middle. The candidates are checked against the set-up's collision model with the other
// tracks as the failed check found them at each time; the whole skill is then scheduled and checked again.
#include <algorithm>
#include <cmath>
#include <optional>

#include "aramis/kinematics/frame.hpp"
#include "instantiation_detail.hpp"

namespace aramis::skill::inst {

namespace {

// Two minimum-jerk straight moves, from the link's start via `via` to its end, at the link speed.
Piece viaMove(const Context& c, const Piece& link, const Vec& via) {
  const TrackState from = {link.front().p, link.front().q, link.front().grip};
  Quat to_q = link.back().q;
  if (to_q.dot(from.q) < 0.0) to_q.coeffs() *= -1.0;
  const Quat mid_q = from.q.slerp(0.5, to_q).normalized();
  const auto duration = [&](double d) { return std::max(0.1, 1.875 * d / c.settings.link_speed_mm_s); };
  const Piece first = straightMove(from, via, mid_q, duration((via - from.p).norm()));
  const Piece second =
      straightMove({via, mid_q, from.grip}, link.back().p, to_q, duration((link.back().p - via).norm()));
  std::vector<Waypoint> pts = first.points();
  appendAfter(pts, second);
  return Piece(std::move(pts));
}

std::size_t indexNear(const std::vector<double>& times, double t) {
  if (times.size() < 2) return 0;
  const double dt = times[1] - times[0];
  const double k = std::round((t - times.front()) / dt);
  return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(times.size() - 1)));
}

// Whether the track can follow `piece` from global time t0 on, with the other tracks as in the failed check: every
// sample reachable (continuous IK, no joint step the slow-down could not absorb), outside the scene obstacles, the
// refused pair at least the clearance apart, and no other collision that the settings refuse.
bool clearPiece(const Context& c, const CollisionRefusal& e, int track_id, double t0, const Piece& piece,
                double clearance, collision::SetUpCollisionModel& model, collision::CollisionReport& report) {
  const model::Track& track = c.scene.setup.track(track_id);
  const kinematics::ArmKinematics arm = track.kinematics();
  const auto slot = static_cast<std::size_t>(track_id - 1);
  const double dt = e.times().size() > 1 ? e.times()[1] - e.times()[0] : 0.0071;
  kinematics::ArmJoints q = e.joints()[indexNear(e.times(), t0)][slot];
  const int steps = std::max(1, static_cast<int>(std::ceil(piece.duration() / dt)));
  for (int s = 0; s <= steps; ++s) {
    const double tau = std::min(piece.duration(), s * dt);
    const Waypoint w = piece.at(tau);
    for (const model::SceneObstacle& o : c.scene.obstacles)
      if (o.contains(w.p)) return false;
    kinematics::Transform pose = kinematics::Transform::Identity();
    pose.linear() = w.q.toRotationMatrix();
    pose.translation() = w.p;
    const kinematics::ArmSolution sol = arm.solve(pose, q);
    if (!sol.ok) return false;
    for (int j = 0; j < kinematics::kRobotDof; ++j)
      if (std::abs(sol.joints.robot[j] - q.robot[j]) >
          track.robot.chain.limits(j).max_speed_rad_s * dt * c.settings.max_slowdown)
        return false;
    q = sol.joints;
    collision::TrackJoints tj = e.joints()[indexNear(e.times(), t0 + tau)];
    tj[slot] = q;
    model.check(tj, report);
    for (const collision::PartPair& p : report.pairs)
      if (!allowedContact(c, model, p)) return false;
    if (collision::separation(model.worldBox(e.pair().a).box, model.worldBox(e.pair().b).box) < clearance) return false;
  }
  return true;
}

// The shortest qualifying detour of `link` (starting at global time t0), if any.
std::optional<Piece> bestDetour(const Context& c, const CollisionRefusal& e, int track_id, double t0,
                                const Piece& link) {
  const Vec a = link.front().p, b = link.back().p;
  const Vec u = (b - a).norm() > 1e-6 ? Vec((b - a).normalized()) : Vec::UnitZ();
  const Vec e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  const Vec mid = 0.5 * (a + b);
  std::vector<std::pair<double, Vec>> vias;
  for (double d = 2.0; d <= c.settings.link_detour_mm + 1e-9; d += 2.0)
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * kinematics::kPi * k / 8.0;
      const Vec via = mid + d * (std::cos(phi) * e1 + std::sin(phi) * e2);
      vias.emplace_back((via - a).norm() + (b - via).norm(), via);
    }
  std::stable_sort(vias.begin(), vias.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  collision::SetUpCollisionModel model(c.scene.setup);
  collision::CollisionReport report;
  // Where the link starts or ends closer than the clearance (a learned pose next to the part), that distance is
  // the least the detour keeps.
  double clearance = c.settings.link_detour_clearance_mm;
  for (const double t : {t0, t0 + link.duration()}) {
    collision::TrackJoints tj = e.joints()[indexNear(e.times(), t)];
    model.update(tj);
    clearance = std::min(clearance,
                         0.9 * collision::separation(model.worldBox(e.pair().a).box, model.worldBox(e.pair().b).box));
  }
  for (const auto& [length, via] : vias) {
    Piece p = viaMove(c, link, via);
    if (clearPiece(c, e, track_id, t0, p, clearance, model, report)) return p;
  }
  return std::nullopt;
}

}  // namespace

bool detourLinkAt(Context& c, const CollisionRefusal& e, std::map<std::string, int>& detours) {
  if (c.settings.link_detour_mm <= 0.0) return false;
  for (const collision::PartRef& r : {e.pair().a, e.pair().b}) {
    const TrackDef* track = r.scene() ? nullptr : c.task.track(r.track);
    if (!track) continue;
    for (const TaskletDef& d : track->tasklets) {
      TaskletInstance& i = c.done.at(d.id.str());
      const double t0 = i.start - i.lead();
      // The link move into the tasklet, or the main motion of a learned linear tasklet (a straight move whose
      // learned end is what counts; its end event is kept).
      const bool in_lead = !i.lead_in.empty() && e.t() >= t0 - 1e-9 && e.t() <= i.start + 1e-9;
      const bool linear = track->learned && d.type == TaskletType::kLinear && !i.main.empty();
      const bool in_main = linear && e.t() >= i.start - 1e-9 && e.t() <= i.end() + 1e-9;
      if (!in_lead && !in_main) continue;
      const std::string key = d.id.str() + (in_lead ? "/lead" : "");
      int& count = detours[key];
      if (count >= 3) break;
      Piece& piece = in_lead ? i.lead_in : i.main;
      std::optional<Piece> best = bestDetour(c, e, r.track, in_lead ? t0 : i.start, piece);
      if (!best) break;
      ++count;
      piece = std::move(*best);
      if (in_main) applyEndGrip(d, piece);
      return true;
    }
  }
  return false;
}

}  // namespace aramis::skill::inst
