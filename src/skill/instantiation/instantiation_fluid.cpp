// 2d tasklets by fluid simulation (thesis 5.7.4, 5.7.5, 5.8): a grid on the learned plane in the new task frame,
// the virtual obstacles of the track and the scene obstacles as obstacle cells, the fluid stirred along the
// learned path, the traced particle mapped back onto the plane and timed with the learned speed profile.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "aramis/fluid/stirred_flow.hpp"
#include "instantiation_detail.hpp"

namespace aramis::skill::inst {

namespace {

// The learned path on its plane, in the basis frame.
struct LearnedPath {
  Vec centre, normal, u, v;         // plane (basis)
  std::vector<Eigen::Vector2d> uv;  // in-plane coordinates relative to the centroid
  std::vector<Vec> points;          // basis
  double duration = 0.0;
};

LearnedPath learnedPath(const Context& c, const nlohmann::json& k) {
  LearnedPath l;
  const nlohmann::json& plane = k.at("plane");
  l.centre = c.toBasis(vecOf(plane.at("centroid")));
  l.normal = c.dirToBasis(vecOf(plane.at("normal"))).normalized();
  l.u = c.dirToBasis(vecOf(plane.at("u"))).normalized();
  l.v = c.dirToBasis(vecOf(plane.at("v"))).normalized();
  for (const auto& p : k.at("path2d")) {
    l.uv.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    l.points.emplace_back(l.centre + l.uv.back().x() * l.u + l.uv.back().y() * l.v);
  }
  l.duration = k.at("duration_s").get<double>();
  return l;
}

fluid::GridPlane gridFor(const LearnedPath& l, const InstantiationSettings& s) {
  Eigen::Vector2d lo = l.uv.front(), hi = l.uv.front();
  for (const auto& p : l.uv) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const double size = (hi - lo).maxCoeff() + 2.0 * s.grid_margin_mm;
  return fluid::GridPlane(l.centre + mid.x() * l.u + mid.y() * l.v, l.normal, l.u, size, s.cells);
}

bool nearObstacle(const model::SceneObstacle& o, const Vec& p, double inflate) {
  if (o.type == model::SceneObstacle::Type::Sphere) return (p - o.center_mm).norm() <= o.radius_mm + inflate;
  const Vec local = o.orientation.conjugate() * (p - o.center_mm);
  return (local.cwiseAbs() - o.half_mm).maxCoeff() <= inflate;
}

// Scene obstacles as obstacle cells: a cell whose centre lies within the clearance plus half a cell diagonal.
void addSceneObstacles(const model::Scene& scene, const fluid::GridPlane& plane, double clearance,
                       fluid::FlagGrid& flags) {
  const double inflate = clearance + 0.5 * std::sqrt(2.0) * plane.cellSize();
  for (int iy = 0; iy < flags.height(); ++iy)
    for (int ix = 0; ix < flags.width(); ++ix) {
      const Vec p = plane.toBasis({ix + 0.5, iy + 0.5});
      for (const model::SceneObstacle& o : scene.obstacles)
        if (nearObstacle(o, p, inflate)) flags.setObstacle(ix, iy);
    }
}

bool cellBlocked(const fluid::FlagGrid& f, const fluid::Vec2& g) {
  return f.obstacleOrOutside(static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())));
}

// Cumulative arc length of a polyline, normalised to [0, 1].
std::vector<double> arcFractions(const std::vector<Vec>& pts) {
  std::vector<double> s(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) s[i] = s[i - 1] + (pts[i] - pts[i - 1]).norm();
  if (s.back() > 0.0)
    for (double& x : s) x /= s.back();
  return s;
}

// How far (mm) an instantiated 2d primitive may stray from the learned one where no scene obstacle lies: under
// the 2 mm of the criterion, which the discrete Frechet distance measures (at least the furthest point's distance).
constexpr double kFaithfulMm = 1.8;

// The 90th percentile of the speeds (mm/s) between consecutive learned points (evenly spaced in time).
double fastSpeed(const LearnedPath& l) {
  std::vector<double> v;
  const double dt = l.duration / static_cast<double>(std::max<std::size_t>(l.points.size(), 2) - 1);
  for (std::size_t i = 1; i < l.points.size(); ++i) v.push_back((l.points[i] - l.points[i - 1]).norm() / dt);
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

double length(const std::vector<Vec>& pts) {
  double L = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) L += (pts[i] - pts[i - 1]).norm();
  return L;
}

Vec pointAtFraction(const std::vector<Vec>& pts, const std::vector<double>& frac, double f) {
  const auto it = std::lower_bound(frac.begin(), frac.end(), f);
  if (it == frac.begin()) return pts.front();
  if (it == frac.end()) return pts.back();
  const auto i = static_cast<std::size_t>(it - frac.begin());
  const double span = frac[i] - frac[i - 1];
  const double s = span > 0.0 ? (f - frac[i - 1]) / span : 1.0;
  return pts[i - 1] + s * (pts[i] - pts[i - 1]);
}

// The traced path timed like the learned one: at each learned time the same fraction of the arc length, the
// duration stretched by the length ratio where the detour is longer (the learned speeds are kept, not exceeded).
Piece timedPiece(const LearnedPath& l, const std::vector<Vec>& traced, const TrackState& from, const Quat& end_q,
                 double& stretch) {
  const std::vector<double> learned_frac = arcFractions(l.points);
  const std::vector<double> traced_frac = arcFractions(traced);
  stretch = std::max(1.0, length(traced) / std::max(length(l.points), 1e-9));
  const double duration = l.duration * stretch;
  const int n = std::max(2, static_cast<int>(std::ceil(duration / 0.005)) + 1);
  Quat target = end_q;
  if (target.dot(from.q) < 0.0) target.coeffs() *= -1.0;
  std::vector<Waypoint> pts;
  const double m = static_cast<double>(l.points.size() - 1);
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / (n - 1);
    const double x = u * m;
    const auto a = static_cast<std::size_t>(std::min(std::floor(x), m - 1));
    const double frac = learned_frac[a] + (x - static_cast<double>(a)) * (learned_frac[a + 1] - learned_frac[a]);
    Waypoint w;
    w.t = u * duration;
    w.p = pointAtFraction(traced, traced_frac, frac);
    w.q = from.q.slerp(u, target).normalized();
    w.grip = from.grip;
    pts.push_back(w);
  }
  return Piece(std::move(pts));
}

std::string cells(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Frees the cells within `radius` cells of a grid point.
void clearAround(fluid::FlagGrid& flags, const fluid::Vec2& g, double radius) {
  for (int iy = 0; iy < flags.height(); ++iy)
    for (int ix = 0; ix < flags.width(); ++ix)
      if ((fluid::Vec2(ix + 0.5, iy + 0.5) - g).norm() <= radius) flags.setObstacle(ix, iy, false);
}

// The primitive's start or learned end inside a scene obstacle refuses: the task puts the tip there. Near one, in a
// cell that the cell-wise growth (clearance plus half a cell diagonal) blocks, the cells round the point whose
// centres keep half the clearance are freed: the particle leaves from there, the clearance applies to the way in
// between (and the final check refuses a tip that enters an obstacle).
void checkEndClear(const Context& c, const TaskletDef& def, const fluid::GridPlane& plane, const fluid::Vec2& g,
                   const char* what, fluid::FlagGrid& scene_cells) {
  auto near = [&](const Vec& p, double grow) {
    return std::any_of(c.scene.obstacles.begin(), c.scene.obstacles.end(),
                       [&](const model::SceneObstacle& o) { return nearObstacle(o, p, grow); });
  };
  if (near(plane.toBasis(g), 0.0))
    throw Refusal(describe(c.task, def.id) + ": its " + what + " lies in a scene obstacle");
  if (!cellBlocked(scene_cells, g)) return;
  const double half = 0.5 * c.settings.obstacle_clearance_mm;
  for (int iy = 0; iy < scene_cells.height(); ++iy)
    for (int ix = 0; ix < scene_cells.width(); ++ix) {
      const fluid::Vec2 centre(ix + 0.5, iy + 0.5);
      if ((centre - g).norm() <= 1.5 && !near(plane.toBasis(centre), half)) scene_cells.setObstacle(ix, iy, false);
    }
}

// The set-up with the track's home moved to the posture at its (moved) scene pose on the other wrist branch
// (sin theta5 of the other sign, same shoulder and elbow): the virtual-obstacle kernel takes its robot branch from
// the solution nearest home, so this scene gives the map of the other wrist branch. Empty when there is none.
std::optional<model::Scene> otherWristScene(const model::Scene& scene, int track_id) {
  model::Scene out = scene;
  const auto it = std::find_if(out.setup.tracks.begin(), out.setup.tracks.end(),
                               [&](const model::Track& t) { return t.id == track_id; });
  if (it == out.setup.tracks.end()) return std::nullopt;
  model::Track& track = *it;
  const std::vector<kinematics::ArmJoints> postures = startPostures(track, scene.track(track_id).basis_T_tip);
  if (postures.empty()) return std::nullopt;
  const kinematics::ArmKinematics arm = track.kinematics();
  const bool flip = arm.robotIk().classify(postures.front().robot).wrist_flip;
  for (const kinematics::ArmJoints& q : postures)
    if (arm.robotIk().classify(q.robot).wrist_flip != flip) {
      track.home = q.robot;
      return out;
    }
  return std::nullopt;
}

// Virtual obstacles (the track's scene orientation, the other arms at their scene poses: an approximation of
// the motion, checked exactly at the end) and scene obstacles as obstacle cells. Where the track starts and
// where the learned path ends must stay fluid: virtual-obstacle cells around them are freed (the final check
// decides about the real motion there), a scene obstacle there refuses. With `both_wrists` a sample is an
// obstacle only where it is one for both wrist branches of the track's robot: near the wrist singularity the
// arm passes from one branch to the other continuously (theta5 through 0), while the kernel keeps one branch and
// finds the other side out of the joint limits (docs/skill.md "Status", scene 3).
fluid::FlagGrid obstacleCellsFor(Context& c, const TaskletDef& def, const fluid::GridPlane& plane,
                                 const fluid::Vec2& start, const fluid::Vec2& end, bool both_wrists,
                                 bool without_allowed) {
  auto t = std::chrono::steady_clock::now();
  fluid::FlagGrid flags;
  // The kernel takes the robot branch from the track's scene pose; near a wrist singularity that branch need not
  // be the one the motion uses, so the track's pose is moved to where the primitive starts (its orientation kept).
  model::Scene scene = sceneWithStartPostures(c);
  scene.tracks[def.id.track].basis_T_tip.translation() = plane.toBasis(start);
  // With `without_allowed`, contacts the final check allows (an instrument's wrist against another instrument)
  // make no obstacle.
  const InstantiationSettings& settings = c.settings;
  fluid::VobsAllowedPair allowed;
  if (without_allowed)
    allowed = [&settings](const collision::SetUpCollisionModel& model, const collision::PartRef& mine,
                          const collision::PartRef& other) {
      return allowedWristContact(settings, model, mine, other);
    };
  const auto problem = [&](const model::Scene& s) {
    return fluid::VirtualObstacleProblem(s, def.id.track, plane, c.settings.sub, fluid::VobsPairs::Reachable, allowed);
  };
  try {
    fluid::SampleMap samples = c.vobs(problem(scene));
    if (both_wrists)
      if (const std::optional<model::Scene> other = otherWristScene(scene, def.id.track)) {
        const fluid::SampleMap more = c.vobs(problem(*other));
        for (std::size_t i = 0; i < samples.size() && i < more.size(); ++i) samples[i] = samples[i] && more[i];
      }
    flags = fluid::obstacleCells(samples, plane.cells(), c.settings.sub);
  } catch (const fluid::VobsError& e) {
    throw Refusal(describe(c.task, def.id) + ": virtual obstacles: " + e.what(), def.id.track);
  }
  (*c.timing)["vobs"] += msSince(t);
  fluid::FlagGrid scene_cells(plane.cells(), plane.cells());
  addSceneObstacles(c.scene, plane, c.settings.obstacle_clearance_mm, scene_cells);
  checkEndClear(c, def, plane, start, "start", scene_cells);
  checkEndClear(c, def, plane, end, "learned end", scene_cells);
  clearAround(flags, start, 2.5);
  clearAround(flags, end, 2.5);
  for (int iy = 0; iy < flags.height(); ++iy)
    for (int ix = 0; ix < flags.width(); ++ix)
      if (scene_cells.obstacle(ix, iy)) flags.setObstacle(ix, iy);
  fluid::applyNeighbourRule(flags);
  return flags;
}

// Everything a fluid run depends on, byte for byte: the grid's cells, the stirring samples, the clearances.
std::string fluidRunKey(const fluid::FlagGrid& flags, const std::vector<fluid::PathSample>& samples,
                        const std::vector<double>& clearances) {
  std::string key = std::to_string(flags.width()) + "x" + std::to_string(flags.height()) + ":";
  for (int iy = 0; iy < flags.height(); ++iy)
    for (int ix = 0; ix < flags.width(); ++ix) key.push_back(flags.obstacle(ix, iy) ? '1' : '0');
  auto bytes = [&key](double v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    key.append(b, sizeof v);
  };
  for (const fluid::PathSample& p : samples)
    for (const double v : {p.t_s, p.xy.x(), p.xy.y()}) bytes(v);
  for (const double v : clearances) bytes(v);
  return key;
}

// The fluid stirred along the learned path over `flags`, round obstacles on the path with each detour clearance of
// the settings in turn until the particle reaches the learned end (a wider detour keeps the group off the no-slip
// walls, a narrower one passes where a wide one finds no way; docs/fluid.md).
fluid::StirredRun stir(Context& c, const LearnedPath& l, const fluid::GridPlane& plane, const fluid::FlagGrid& flags) {
  // The fluid parameters suit paths of up to a few tens of cells per second; a faster learned path is stirred
  // slowed down (its geometry is what the trace keeps: timedPiece gives it the learned speed profile again).
  // The bound is on the speed where the hand was fast (the 90th percentile of the learned points' speeds), not on
  // the mean: a demonstration that creeps into its rest has a low mean and a fast middle, where the particle would
  // lag and cut the loop.
  const double slow = std::max(1.0, fastSpeed(l) / plane.cellSize() / c.settings.fluid_speed_cells_s);
  std::vector<fluid::PathSample> samples;
  for (std::size_t i = 0; i < l.points.size(); ++i)
    samples.push_back({slow * l.duration * static_cast<double>(i) / static_cast<double>(l.points.size() - 1),
                       plane.toGrid(l.points[i])});
  const auto t = std::chrono::steady_clock::now();
  const std::string key = fluidRunKey(flags, samples, c.settings.detour_clearances_cells);
  if (c.fluid_runs)
    if (const auto it = c.fluid_runs->find(key); it != c.fluid_runs->end()) return it->second;
  fluid::StirredRun run =
      fluid::stirAroundObstacles(flags, fluid::StirringPath(samples), c.settings.detour_clearances_cells);
  (*c.timing)["fluid"] += msSince(t);
  if (c.fluid_runs) c.fluid_runs->emplace(key, run);
  return run;
}

// What the refusal says: how the fluid failed, and what fills the grid (scene obstacles, the rest virtual obstacles).
std::string whyNotCarried(const Context& c, const fluid::GridPlane& plane, const fluid::FlagGrid& flags,
                          const fluid::StirredRun& run) {
  fluid::FlagGrid scene_cells(plane.cells(), plane.cells());
  addSceneObstacles(c.scene, plane, c.settings.obstacle_clearance_mm, scene_cells);
  const int total = flags.obstacleCount(), scene = scene_cells.obstacleCount();
  const std::string grid = " (the grid holds " + std::to_string(total) + " obstacle cells of " +
                           std::to_string(flags.width() * flags.height()) + ": " + std::to_string(scene) +
                           " of scene obstacles, " + std::to_string(std::max(0, total - scene)) +
                           " of virtual obstacles, i.e. reach, joint limits or collisions of the set-up)";
  if (!run.traced.reached_end)
    return "the fluid does not carry the tip to the learned end (" + cells(run.traced.end_distance_cells) +
           " cells short): the way is blocked" + grid;
  return "the traced path turns " + cells(run.turning_difference) +
         " times more than the stirring path (the tip circles in a recirculation)" + grid;
}

// The furthest a path's point lies from a polyline (mm).
double furthestFrom(const std::vector<Vec>& path, const std::vector<Vec>& line) {
  double worst = 0.0;
  for (const Vec& p : path) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < line.size(); ++k) {
      const Vec ab = line[k + 1] - line[k];
      const double u = std::clamp((p - line[k]).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
      d = std::min(d, (p - (line[k] + u * ab)).norm());
    }
    worst = std::max(worst, d);
  }
  return worst;
}

// Where no scene obstacle lies on the grid the instantiated primitive must follow the learned one (docs/skill.md,
// "What a correct instantiation shows", 7: within 2 mm): how far a traced path strays beyond kFaithfulMm (the
// particle caught in a recirculation behind virtual obstacles), 0 where it does not or a scene obstacle lies there.
double strayingOf(const Context& c, const fluid::GridPlane& plane, const LearnedPath& l,
                  const std::vector<Vec>& traced) {
  fluid::FlagGrid scene_cells(plane.cells(), plane.cells());
  addSceneObstacles(c.scene, plane, c.settings.obstacle_clearance_mm, scene_cells);
  if (scene_cells.obstacleCount() > 0) return 0.0;
  const double strays = furthestFrom(traced, l.points);
  return strays > kFaithfulMm ? strays : 0.0;
}

// The traced particle on the plane, from the learned start to the learned end (the outflow absorbs within a cell:
// it finishes exactly on the learned end).
std::vector<Vec> tracedOf(const LearnedPath& l, const fluid::GridPlane& plane, const fluid::StirredRun& run) {
  std::vector<Vec> out{l.points.front()};
  for (const fluid::PathSample& s : run.traced.samples) out.push_back(plane.toBasis(s.xy));
  out.push_back(l.points.back());
  return out;
}

// The fluid over the maps tried in turn: the start posture's wrist branch, both wrist branches (see above) and,
// where the task allows instrument contacts, that map without the contacts the final check allows (the other arms
// stand at their scene poses there, the left wrist where it starts, not where the winding finds it). The first run
// that reaches the end and, where no scene obstacle lies on the grid, follows the learned path is taken; otherwise
// the refusal says why the last one failed.
// Whether a path crosses no obstacle cell of the grid (sampled at a quarter cell): the fluid would only reproduce
// it, less closely (its particle lags where the hand was fast: up to 2.2 mm discrete Frechet on an empty grid).
bool pathFree(const fluid::FlagGrid& flags, const fluid::GridPlane& plane, const std::vector<Vec>& pts) {
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const fluid::Vec2 a = plane.toGrid(pts[i - 1]), b = plane.toGrid(pts[i]);
    const int n = std::max(1, static_cast<int>(std::ceil(4.0 * (b - a).norm())));
    for (int k = 0; k <= n; ++k)
      if (cellBlocked(flags, a + (b - a) * (static_cast<double>(k) / n))) return false;
  }
  return true;
}

FluidInstance fluidFor(Context& c, const TaskletDef& def, const LearnedPath& l, const fluid::GridPlane& plane) {
  const fluid::Vec2 g0 = plane.toGrid(l.points.front()), g1 = plane.toGrid(l.points.back());
  const int maps = c.settings.instrument_contacts ? 3 : 2;
  std::string why;
  for (int m = 0; m < maps; ++m) {
    fluid::FlagGrid flags = obstacleCellsFor(c, def, plane, g0, g1, m > 0, m > 1);
    if (m == 0 && (cellBlocked(flags, g0) || cellBlocked(flags, g1)))
      throw Refusal(describe(c.task, def.id) + ": its start or learned end lies in an obstacle cell");
    if (pathFree(flags, plane, l.points))  // nothing in the way: the learned path itself (the final check is exact)
      return FluidInstance{def.id, plane, std::move(flags), l.points, l.points, 1.0};
    const fluid::StirredRun run = stir(c, l, plane, flags);
    if (!run.accepted) {
      why = whyNotCarried(c, plane, flags, run);
      continue;
    }
    std::vector<Vec> traced = tracedOf(l, plane, run);
    if (const double strays = strayingOf(c, plane, l, traced); strays > 0.0) {
      why = "the fluid's path strays " + cells(strays) +
            " mm from the learned one where no scene obstacle lies (virtual obstacles of the set-up)";
      continue;
    }
    return FluidInstance{def.id, plane, std::move(flags), l.points, std::move(traced), 1.0};
  }
  throw Refusal(describe(c.task, def.id) + ": " + why, def.id.track);
}

}  // namespace

TaskletInstance instantiate2d(Context& c, const TaskletDef& def, const TrackState& current) {
  const nlohmann::json& k = c.learned(def);
  const LearnedPath l = learnedPath(c, k);
  if (l.points.size() < 2) throw Refusal(describe(c.task, def.id) + ": the learned path has fewer than 2 points");
  const fluid::GridPlane plane = gridFor(l, c.settings);
  FluidInstance fi = fluidFor(c, def, l, plane);
  TaskletInstance inst;
  const Quat start_q = c.toBasis(quatOf(k.at("start").at("q")));
  inst.lead_in = linkMove(c, current, l.points.front(), start_q);
  const TrackState from{l.points.front(), start_q, current.grip};
  inst.main = timedPiece(l, fi.traced, from, c.toBasis(quatOf(k.at("end").at("q"))), fi.stretch);
  applyEndGrip(def, inst.main);
  c.fluids->push_back(std::move(fi));
  return inst;
}

}  // namespace aramis::skill::inst
