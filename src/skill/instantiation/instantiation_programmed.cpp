// Programmed tasklets of non-learned tracks (the assistant of the knot task), from the tasklets' "apply" keys:
// force = strain (pull at most pull_mm away from another track's initial tip, the expected force rising to the
// stop force), linear = go to where another tasklet ends (plus an offset in the task frame), release = open.
#include <algorithm>

#include "aramis/model/config_error.hpp"
#include "instantiation_detail.hpp"

namespace aramis::skill::inst {

namespace {

const ProgrammedSettings& settingsOf(const Context& c, const TaskletDef& def) {
  static const ProgrammedSettings kDefaults;
  const auto it = c.settings.programmed.find(def.id.str());
  return it == c.settings.programmed.end() ? kDefaults : it->second;
}

Piece strain(const Context& c, const TaskletDef& def, const TrackState& current) {
  const ProgrammedSettings& s = settingsOf(c, def);
  Vec dir = current.q.toRotationMatrix().col(1) * -1.0;
  if (s.away_from_track != 0 && c.initial.count(s.away_from_track)) {
    const Vec away = current.p - c.initial.at(s.away_from_track).p;
    if (away.norm() > 1e-6) dir = away.normalized();
  }
  Piece out = straightMove(current, current.p + s.pull_mm * dir, current.q, s.duration_s);
  std::vector<Waypoint> pts = out.points();
  for (Waypoint& w : pts) w.f = -def.stop_force_n * ((w.p - current.p).norm() / std::max(s.pull_mm, 1e-9)) * dir;
  return Piece(std::move(pts));
}

Piece deliver(const Context& c, const TaskletDef& def, const TrackState& current) {
  const ProgrammedSettings& s = settingsOf(c, def);
  if (!s.target_end)
    throw model::ConfigError(
        c.task.source + ": tasklet " + def.id.str() +
        ".apply.target_end_of: a programmed linear tasklet needs the tasklet whose end it goes to");
  const Vec target = endState(c.done.at(s.target_end->str()).main).p + c.dirToBasis(s.offset_mm);
  const double d = (target - current.p).norm();
  return straightMove(current, target, current.q, std::max(0.2, 1.875 * d / s.speed_mm_s));
}

// Opens; then, with withdraw_mm, the tip draws back along the line from it to its port (at speed_mm_s), so that the
// instrument that let go leaves the way of the others (the left jaw pulling the thread end away from it, 2.4): its
// shaft stays on its line and only its end moves back, towards where it entered.
Piece release(const Context& c, const TaskletDef& def, const TrackState& current) {
  const ProgrammedSettings& s = settingsOf(c, def);
  TrackState opened = current;
  opened.grip = 0.0;
  Piece open = straightMove(opened, current.p, current.q, s.duration_s);
  const Vec to_port = c.scene.setup.track(def.id.track).port_mm - current.p;
  if (s.withdraw_mm <= 0.0 || to_port.norm() < 1e-6) return open;
  const Vec back = current.p + s.withdraw_mm * to_port.normalized();
  const Piece away = straightMove(opened, back, current.q, std::max(0.2, 1.875 * s.withdraw_mm / s.speed_mm_s));
  std::vector<Waypoint> pts = open.points();
  appendAfter(pts, away);
  return Piece(std::move(pts));
}

}  // namespace

TaskletInstance instantiateProgrammed(Context& c, const TaskletDef& def, const TrackState& current) {
  TaskletInstance inst;
  switch (def.type) {
    case TaskletType::kForce: inst.main = strain(c, def, current); break;
    case TaskletType::kLinear: inst.main = deliver(c, def, current); break;
    case TaskletType::kRelease: inst.main = release(c, def, current); break;
    case TaskletType::k2d:
    case TaskletType::kSync:
      throw model::ConfigError(c.task.source + ": tasklet " + def.id.str() + ": a programmed track has no " +
                               toString(def.type) + " tasklets");
  }
  if (def.type != TaskletType::kRelease) applyEndGrip(def, inst.main);
  return inst;
}

}  // namespace aramis::skill::inst
