#include "aramis/fluid/virtual_obstacles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <thread>

#include "aramis/collision/collision_model.hpp"
#include "aramis/fluid/row_pool.hpp"
#include "vobs_cpu_kernel.hpp"

namespace aramis::fluid {

namespace {

// Offsets of shaders/vobs_kernel.glsl (the kernel's #defines; kept in step by the layout test).
constexpr int kOrigin = 0, kDu = 3, kDv = 6, kTipR = 9, kPort = 18, kShaft = 21, kWrist = 22, kInsMin = 23,
              kInsMax = 24, kYaw = 25, kPitch = 27, kRoll = 29, kTrocarSign = 31, kRobotRoll = 32, kTiltT = 33,
              kTilt = 42, kRobotFromBasis = 51, kBasisFromChain = 63, kDh = 75, kIk = 129, kBranch = 144, kTol = 147,
              kCounts = 148, kFrameParts = 151, kLists = 164, kPartSize = 20, kObstacleSize = 17, kEntrySize = 20;
constexpr int kMaxEntriesPerRecord = 32;    // the kernel's candidate mask (one uint per part record)
constexpr int kMaxRecords = 32;             // VO_MAX_RECORDS: one bit per record in stage 2
constexpr double kTouchToleranceMm = 1e-3;  // SAT slack of the binary32 kernel

class Writer {
 public:
  explicit Writer(std::vector<float>& d) : d_(d) {}
  void at(int k, double v) {
    if (static_cast<std::size_t>(k) >= d_.size()) d_.resize(static_cast<std::size_t>(k) + 1, 0.0f);
    d_[static_cast<std::size_t>(k)] = static_cast<float>(v);
  }
  void vec(int k, const kinematics::Vector3& v) {
    for (int i = 0; i < 3; ++i) at(k + i, v[i]);
  }
  void mat(int k, const kinematics::Matrix3& m) {  // columns
    for (int c = 0; c < 3; ++c) vec(k + 3 * c, m.col(c));
  }
  void push(double v) { d_.push_back(static_cast<float>(v)); }
  void pushVec(const kinematics::Vector3& v) {
    for (int i = 0; i < 3; ++i) push(v[i]);
  }
  void pushMat(const kinematics::Matrix3& m) {
    for (int c = 0; c < 3; ++c) pushVec(m.col(c));
  }

 private:
  std::vector<float>& d_;
};

kinematics::ArmJoints solveScenePose(const model::Scene& scene, const model::Track& track) {
  const kinematics::ArmSolution s = track.kinematics().solve(scene.track(track.id).basis_T_tip, {track.home, {}});
  if (!s.ok)
    throw VobsError(scene.file.string() + ".tracks." + std::to_string(track.id) + ".pose: not reachable (" + s.message +
                    ")");
  return s.joints;
}

// Balls that hold the origin of each frame the moving arm's parts hang on (collision_model.cpp armFrames:
// 0 base, 1..6 links, 7 instrument base I, 8 wrist joint L) for every tip on the grid, from the kernel's
// geometry: the base is fixed; link frame f is within sum_{j<f} |(a_j, d_j)| of it and, counted from the
// flange, within sum_{j>=f} |(a_j, d_j)| of the flange; the flange (= I) is on the shaft line behind the
// port, |flange - port| = l - insertion <= l - insertion_min; L = port + insertion * s is within the
// largest insertion of the port and within w of the tip, which is on the grid square. A frame's origin
// lies in every one of its balls; a part (offset t from its frame, bounding radius r) lies within
// |t| + r of that origin.
class ReachBalls {
 public:
  ReachBalls(const GridPlane& plane, const model::Track& track, const kinematics::Vector3& base) : base_(base) {
    const kinematics::InstrumentGeometry& g = track.instrument.geometry;
    const auto& rows = track.robot.chain.standardRows();
    rows_ = rows;
    port_ = track.port_mm;
    grid_centre_ = plane.centre();
    grid_radius_ = 0.5 * plane.size() * std::sqrt(2.0);
    wrist_ = g.wrist_length_mm;
    flangeBall(g);
    for (int f = 0; f <= kinematics::kRobotDof; ++f) {
      double from_base = 0.0, from_flange = flange_radius_;
      for (int j = 0; j < kinematics::kRobotDof; ++j) {
        const kinematics::DhRow& r = rows[static_cast<std::size_t>(j)];
        (j < f ? from_base : from_flange) += std::hypot(r.a_mm, r.d_mm);
      }
      base_radius_[static_cast<std::size_t>(f)] = from_base;
      port_radius_[static_cast<std::size_t>(f)] = from_flange;
    }
    port_radius_[collision::kInstrumentBaseFrame] = flange_radius_;
  }

  // Whether a part (frame, offset t from the frame's origin, bounding radius pr) may come within reach of
  // the sphere (c, r). Seen from the flange, a link part is also within |t - d_f z| + |a_f| of the next
  // frame's origin (origin_f+1 = origin_f + d_f z_f + a_f x_f+1, x_f+1 normal to z_f).
  bool mayTouch(const collision::PartShape& part, double pr, const kinematics::Vector3& c, double r) const {
    const int frame = part.frame;
    const kinematics::Vector3 t = part.frame_T_box.translation();
    const double slack = pr + r + kMarginMm;
    const auto f = static_cast<std::size_t>(frame);
    if (frame == collision::kWristFrame) return (c - grid_centre_).norm() <= grid_radius_ + wrist_ + slack;
    if (frame <= kinematics::kRobotDof && (c - base_).norm() > base_radius_[f] + t.norm() + slack) return false;
    double from_flange = port_radius_[f] + t.norm();
    if (frame < kinematics::kRobotDof) {
      const kinematics::DhRow& row = rows_[f];
      from_flange = std::min(
          from_flange, port_radius_[f + 1] + (t - row.d_mm * kinematics::Vector3::UnitZ()).norm() + std::abs(row.a_mm));
    }
    return (c - flange_centre_).norm() <= from_flange + slack;
  }

 private:
  // The flange is port - lambda s, lambda = l - insertion in [l - insertion_max, l - insertion_min], s the unit
  // direction from the port to L, and L is within w of the grid: s lies in the cone from the port around the
  // grid's ball (axis -a, half angle theta), the flange in the opposite cone. Ball around port + mu a with
  // mu = lambda_max cos theta: |lambda u - mu a|^2 <= lambda^2 + mu^2 - 2 lambda mu cos theta, largest at an
  // end of the lambda range. Without a cone (the port inside the grid's ball), the ball around the port.
  void flangeBall(const kinematics::InstrumentGeometry& g) {
    const double lo = g.min_outside_mm, hi = g.shaft_length_mm - g.min_insertion_mm;
    const kinematics::Vector3 to_grid = grid_centre_ - port_;
    const double dist = to_grid.norm(), reach = grid_radius_ + wrist_;
    flange_centre_ = port_;
    flange_radius_ = hi;
    if (!(dist > reach)) return;
    const double cos_t = std::sqrt(1.0 - (reach / dist) * (reach / dist));
    const double mu = hi * cos_t;
    auto r2 = [&](double l) { return l * l + mu * mu - 2.0 * l * mu * cos_t; };
    flange_centre_ = port_ - (mu / dist) * to_grid;
    flange_radius_ = std::sqrt(std::max(r2(lo), r2(hi)));
  }

  static constexpr double kMarginMm = 1.0;  // far above the binary32 kernel's rounding and its SAT slack
  kinematics::Vector3 base_, port_, grid_centre_, flange_centre_;
  double grid_radius_ = 0.0, wrist_ = 0.0, flange_radius_ = 0.0;
  std::array<double, collision::kArmFrames> base_radius_{}, port_radius_{};
  std::array<kinematics::DhRow, kinematics::kRobotDof> rows_{};
};

const model::Track& checkedTrack(const model::Scene& scene, int track_id, int cells, int sub) {
  if (sub < 1) throw std::invalid_argument("sub-cells per cell must be positive");
  if (cells * sub > 4096) throw std::invalid_argument("at most 4096 samples per side");
  if (!scene.tracks.count(track_id))
    throw std::invalid_argument("track " + std::to_string(track_id) + " has no pose in " + scene.file.string());
  const model::Track& track = scene.setup.track(track_id);
  if (!track.instrument.geometry.has_wrist)
    throw std::invalid_argument("track " + std::to_string(track_id) +
                                ": the virtual-obstacle kernel needs a wristed instrument");
  return track;
}

// Every arm at its scene pose (home where the scene gives none); the target's pose fixes branch and 2 pi turns.
collision::TrackJoints scenePoses(const model::Scene& scene) {
  collision::TrackJoints joints;
  for (const model::Track& t : scene.setup.tracks)
    joints[static_cast<std::size_t>(t.id - 1)] =
        scene.tracks.count(t.id) ? solveScenePose(scene, t) : kinematics::ArmJoints{t.home, {}};
  return joints;
}

// The grid, the target tip's orientation, the port and the instrument's geometry and joint ranges.
void writeGridAndInstrument(Writer& w, const GridPlane& plane, int samples, const kinematics::Transform& tip,
                            const model::Track& track) {
  const double step = plane.size() / samples;
  w.vec(kOrigin, plane.centre() - 0.5 * plane.size() * (plane.axisU() + plane.axisV()));
  w.vec(kDu, step * plane.axisU());
  w.vec(kDv, step * plane.axisV());
  w.mat(kTipR, tip.linear());
  w.vec(kPort, track.port_mm);
  const kinematics::InstrumentGeometry& g = track.instrument.geometry;
  w.at(kShaft, g.shaft_length_mm);
  w.at(kWrist, g.wrist_length_mm);
  w.at(kInsMin, g.min_insertion_mm);
  w.at(kInsMax, g.shaft_length_mm - g.min_outside_mm);
  w.at(kYaw, g.yaw.min_rad);
  w.at(kYaw + 1, g.yaw.max_rad);
  w.at(kPitch, g.pitch.min_rad);
  w.at(kPitch + 1, g.pitch.max_rad);
  w.at(kRoll, g.roll.min_rad);
  w.at(kRoll + 1, g.roll.max_rad);
}

// The trocar branch of the scene pose (the sign of the pitch axis that reproduces its yaw), the robot's roll
// and the excentricity tilt.
void writeTrocar(Writer& w, const kinematics::Transform& tip, const model::Track& track,
                 const kinematics::ArmJoints& ref) {
  const kinematics::Vector3 pa = tip.linear().col(1).cross(tip.translation() - track.port_mm).normalized();
  const double yaw_plus = std::atan2(-pa.dot(tip.linear().col(0)), pa.dot(tip.linear().col(2)));
  w.at(kTrocarSign, std::abs(kinematics::wrapAngle(yaw_plus - ref.instrument.yaw_rad)) < 1e-6 ? 1.0 : -1.0);
  w.at(kRobotRoll, track.robot_roll ? 1.0 : 0.0);
  const kinematics::Matrix3 tilt = track.excentricity.tilt(track.instrument.geometry.shaft_length_mm);
  w.mat(kTiltT, tilt.transpose());
  w.mat(kTilt, tilt);
}

// The chain's frames in the basis and its DH rows with the scene pose's joints; returns basis_T_chain.
kinematics::Transform writeChain(Writer& w, const model::Track& track, const kinematics::ArmJoints& ref) {
  const kinematics::DhChain& chain = track.robot.chain;
  const kinematics::Transform basis_T_robot = track.mounting.basisTRobot();
  const kinematics::Transform chain_T_basis = chain.base().inverse() * basis_T_robot.inverse();
  w.mat(kRobotFromBasis, chain_T_basis.linear());
  w.vec(kRobotFromBasis + 9, chain_T_basis.translation());
  const kinematics::Transform basis_T_chain = basis_T_robot * chain.base();
  w.mat(kBasisFromChain, basis_T_chain.linear());
  w.vec(kBasisFromChain + 9, basis_T_chain.translation());
  const auto& rows = chain.standardRows();
  for (int j = 0; j < kinematics::kRobotDof; ++j) {
    const kinematics::DhRow& r = rows[static_cast<std::size_t>(j)];
    const int k = kDh + 9 * j;
    w.at(k, std::cos(r.alpha_rad));
    w.at(k + 1, std::sin(r.alpha_rad));
    w.at(k + 2, r.a_mm);
    w.at(k + 3, r.d_mm);
    w.at(k + 4, r.sign);
    w.at(k + 5, r.offset_rad);
    w.at(k + 6, r.limits.min_rad);
    w.at(k + 7, r.limits.max_rad);
    w.at(k + 8, ref.robot[j]);
  }
  return basis_T_chain;
}

// The constants of the kernel's closed-form IK, and the SAT tolerance.
void writeIkConstants(Writer& w, const kinematics::DhChain& chain) {
  const auto& rows = chain.standardRows();
  const double s3 = std::sin(rows[2].alpha_rad), d4 = rows[3].d_mm, a3 = rows[2].a_mm;
  const double phi_v = std::atan2(-s3 * d4, a3);
  const double ik[] = {std::sin(rows[0].alpha_rad),
                       s3,
                       std::sin(rows[3].alpha_rad),
                       std::sin(rows[4].alpha_rad),
                       rows[0].d_mm,
                       rows[0].a_mm,
                       rows[1].a_mm,
                       rows[5].d_mm,
                       rows[1].d_mm + rows[2].d_mm,
                       std::hypot(a3, d4),
                       std::cos(phi_v),
                       std::sin(phi_v),
                       0.0,
                       std::sin(rows[5].alpha_rad),
                       std::cos(rows[5].alpha_rad)};
  for (int i = 0; i < 15; ++i) w.at(kIk + i, ik[i]);
  w.at(kTol, kTouchToleranceMm);
}

// A bounding sphere around each box (padded so that binary32 rounding cannot make it smaller than the box):
// the broad phase's and the records' radii.
double boxRadius(const kinematics::Vector3& half) { return half.norm() * (1.0 + 1e-5) + 1e-3; }

// The arm's parts sorted by the frame they hang on (the kernel builds the frames in order); `order` keeps each
// one's index in armParts (its PartRef).
struct SortedParts {
  std::vector<int> order;
  std::vector<collision::PartShape> parts;
};

SortedParts sortedArmParts(const model::Track& track) {
  const std::vector<collision::PartShape> all_parts = collision::armParts(track.robot, track.instrument);
  SortedParts out;
  out.order.resize(all_parts.size());
  for (std::size_t i = 0; i < out.order.size(); ++i) out.order[i] = static_cast<int>(i);
  std::stable_sort(out.order.begin(), out.order.end(), [&](int x, int y) {
    return all_parts[static_cast<std::size_t>(x)].frame < all_parts[static_cast<std::size_t>(y)].frame;
  });
  out.parts.reserve(out.order.size());
  for (int i : out.order) out.parts.push_back(all_parts[static_cast<std::size_t>(i)]);
  return out;
}

// One part record of the kernel: a part (index into SortedParts::parts) and at most 32 of the other boxes.
struct VobsRecord {
  std::size_t part;
  std::vector<int> boxes;
};

struct PairSelection {
  const collision::SetUpCollisionModel& model;
  const std::vector<const collision::WorldBox*>& others;
  const ReachBalls& reach;
  VobsPairs pairs;
  const VobsAllowedPair& allowed;
};

// Per-map broad phase: a ball that holds each part for every sample of the grid; the other boxes whose
// bounding spheres lie outside it are not listed for that part (neither back end tests them).
// The kernel marks a part's candidate pairs in one 32-bit mask: a part with more entries is listed as
// several records (the same box, consecutive, on the same frame), each with at most 32. `pair_count` counts
// the listed pairs.
std::vector<VobsRecord> partRecords(const SortedParts& sorted, int track_id, const PairSelection& sel,
                                    int& pair_count) {
  std::vector<VobsRecord> records;
  for (std::size_t i = 0; i < sorted.parts.size(); ++i) {
    const collision::PartRef mine{track_id, sorted.order[i]};
    const collision::PartShape& part = sorted.parts[i];
    records.push_back({i, {}});
    for (std::size_t j = 0; j < sel.others.size(); ++j) {
      const collision::WorldBox& other = *sel.others[j];
      if (!sel.model.tested(mine, other.part) || (sel.allowed && sel.allowed(sel.model, mine, other.part)) ||
          (sel.pairs == VobsPairs::Reachable &&
           !sel.reach.mayTouch(part, boxRadius(part.half_mm), other.box.center, boxRadius(other.box.half))))
        continue;
      ++pair_count;
      if (static_cast<int>(records.back().boxes.size()) == kMaxEntriesPerRecord) records.push_back({i, {}});
      records.back().boxes.push_back(static_cast<int>(j));
    }
    if (records.back().boxes.empty()) records.pop_back();  // a part with no pair needs no record
  }
  if (static_cast<int>(records.size()) > kMaxRecords)
    throw std::invalid_argument("virtual-obstacle problem: " + std::to_string(records.size()) +
                                " part records (more than " + std::to_string(kMaxRecords) + " pairs per part)");
  return records;
}

// The first record of each frame, and the counts of records, pairs and obstacles.
void writeCounts(Writer& w, const std::vector<VobsRecord>& records, const SortedParts& sorted, int pair_count,
                 std::size_t obstacles) {
  for (int f = 0; f <= collision::kArmFrames; ++f) {
    int first = 0;
    while (first < static_cast<int>(records.size()) &&
           sorted.parts[records[static_cast<std::size_t>(first)].part].frame < f)
      ++first;
    w.at(kFrameParts + f, first);
  }
  w.at(kCounts, static_cast<double>(records.size()));
  w.at(kCounts + 1, static_cast<double>(pair_count));
  w.at(kCounts + 2, static_cast<double>(obstacles));
}

// The part records from kLists on, each naming where its entries start (`entry_list`, advanced past them).
void pushRecords(Writer& w, const std::vector<VobsRecord>& records, const SortedParts& sorted, int& entry_list) {
  for (const VobsRecord& r : records) {
    const collision::PartShape& p = sorted.parts[r.part];
    const kinematics::Matrix3 rot = p.frame_T_box.linear();
    const kinematics::Vector3 t = p.frame_T_box.translation();
    for (int c = 0; c < 3; ++c) {
      w.pushVec(rot.col(c));
      w.push(t[c]);
    }
    w.pushVec(p.half_mm);
    w.push(boxRadius(p.half_mm));
    w.push(entry_list);
    w.push(static_cast<double>(r.boxes.size()));
    w.push(p.frame);
    w.push(0.0);
    entry_list += kEntrySize * static_cast<int>(r.boxes.size());
  }
}

void pushObstacles(Writer& w, const std::vector<model::SceneObstacle>& obstacles) {
  for (const model::SceneObstacle& o : obstacles) {
    w.push(o.type == model::SceneObstacle::Type::Sphere ? 0.0 : 1.0);
    w.pushVec(o.center_mm);
    w.push(o.radius_mm);
    w.pushVec(o.half_mm);
    w.pushMat(o.orientation.toRotationMatrix());
  }
}

void pushEntries(Writer& w, const std::vector<VobsRecord>& records,
                 const std::vector<const collision::WorldBox*>& others) {
  for (const VobsRecord& r : records)
    for (int j : r.boxes) {
      const collision::Obb& b = others[static_cast<std::size_t>(j)]->box;
      // AABB half extents, padded like the radii
      const kinematics::Vector3 aabb =
          (b.axes.cwiseAbs() * b.half) * (1.0 + 1e-5) + kinematics::Vector3::Constant(1e-3);
      w.pushVec(b.center);
      w.pushVec(aabb);
      w.push(j);
      w.push(boxRadius(b.half));
      for (int c = 0; c < 3; ++c) {
        w.pushVec(b.axes.col(c));
        w.push(b.half[c]);
      }
    }
}

// The robot branch: of the kernel's eight, the one whose joints at the scene pose are nearest the set-up's
// solution (the double-precision ArmKinematics), so that both back ends and the CPU model agree on it.
VobsBranch kernelBranch(const std::vector<float>& data, const kinematics::Vector3& tip,
                        const kinematics::ArmJoints& ref, int track_id) {
  const std::array<float, 3> v{static_cast<float>(tip.x()), static_cast<float>(tip.y()), static_cast<float>(tip.z())};
  double best = std::numeric_limits<double>::infinity();
  std::optional<VobsBranch> branch;
  for (int b = 0; b < 8; ++b) {
    const detail::KernelArm arm = detail::kernelSolveArm(data.data(), v, b & 1, (b >> 1) & 1, (b >> 2) & 1);
    if (!arm.ok) continue;
    double d = 0.0;
    for (int j = 0; j < kinematics::kRobotDof; ++j)
      d += std::pow(static_cast<double>(arm.q[static_cast<std::size_t>(j)]) - ref.robot[j], 2);
    if (d < best) {
      best = d;
      branch = VobsBranch{b & 1, (b >> 1) & 1, (b >> 2) & 1};
    }
  }
  if (!branch || best > 1e-4)
    throw VobsError("track " + std::to_string(track_id) +
                    ": the binary32 kernel does not reproduce the scene pose's IK");
  return *branch;
}

}  // namespace

VirtualObstacleProblem::VirtualObstacleProblem(const model::Scene& scene, int track_id, const GridPlane& plane, int sub,
                                               VobsPairs pairs, const VobsAllowedPair& allowed)
    : cells_(plane.cells()), sub_(sub) {
  const model::Track& track = checkedTrack(scene, track_id, cells_, sub_);
  const collision::TrackJoints joints = scenePoses(scene);
  const kinematics::ArmJoints& ref = joints[static_cast<std::size_t>(track_id - 1)];
  collision::SetUpCollisionModel model(scene.setup);
  model.update(joints);

  Writer w(data_);
  const kinematics::Transform& tip = scene.track(track_id).basis_T_tip;
  writeGridAndInstrument(w, plane, samples(), tip, track);
  writeTrocar(w, tip, track, ref);
  const kinematics::Transform basis_T_chain = writeChain(w, track, ref);
  writeIkConstants(w, track.robot.chain);

  // Lists: the arm's parts, the other boxes (other arms and the fixed scene), the pairs the rules select.
  const SortedParts sorted = sortedArmParts(track);
  std::vector<const collision::WorldBox*> others;
  for (const collision::WorldBox& b : model.worldBoxes())
    if (b.part.track != track_id) others.push_back(&b);
  const ReachBalls reach(plane, track, basis_T_chain.translation());
  const std::vector<VobsRecord> records =
      partRecords(sorted, track_id, PairSelection{model, others, reach, pairs, allowed}, pairs_);
  writeCounts(w, records, sorted, pairs_, scene.obstacles.size());
  // The entry lists follow the obstacles (the last block of the buffer), at a multiple of 4 (FETCH4).
  int entry_list = (kLists + kPartSize * static_cast<int>(records.size()) +
                    kObstacleSize * static_cast<int>(scene.obstacles.size()) + 3) /
                   4 * 4;
  const int entries_begin = entry_list;
  data_.resize(kLists, 0.0f);
  pushRecords(w, records, sorted, entry_list);
  pushObstacles(w, scene.obstacles);
  data_.resize(static_cast<std::size_t>(entries_begin), 0.0f);
  pushEntries(w, records, others);
  if (static_cast<int>(data_.size()) != entry_list)
    throw std::logic_error("virtual-obstacle problem buffer: layout mismatch");

  branch_ = kernelBranch(data_, tip.translation(), ref, track_id);
  w.at(kBranch, branch_.shoulder);
  w.at(kBranch + 1, branch_.elbow);
  w.at(kBranch + 2, branch_.wrist_flip);
}

bool sampleObstacle(const VirtualObstacleProblem& problem, int a, int b) {
  return detail::kernelSample(problem.data().data(), a, b) != 0;
}

namespace {

// A stride coprime with n near n / golden ratio: i -> i * stride mod n visits every row once and deals each
// of the pool's contiguous chunks of i rows from all over the grid, so that a region of cheap samples
// (unreachable, inside an obstacle) or of dear ones does not land on one thread.
int vobsRowStride(int n) {
  int s = std::max(1, static_cast<int>(0.618 * n));
  while (std::gcd(s, n) != 1) ++s;
  return s;
}

}  // namespace

SampleMap computeSamplesCpu(const VirtualObstacleProblem& problem, RowPool& pool) {
  const int n = problem.samples();
  SampleMap out(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  const float* data = problem.data().data();
  const std::vector<float> splats = detail::kernelLaneSplats(problem.data());
  const long stride = vobsRowStride(n);
  pool.forRows(0, n, [&](int i) {
    const auto b = static_cast<int>(i * stride % n);
    detail::kernelRow(data, splats.data(), b, n,
                      out.data() + static_cast<std::size_t>(b) * static_cast<std::size_t>(n));
  });
  return out;
}

SampleMap computeSamplesCpu(const VirtualObstacleProblem& problem, int threads) {
  RowPool pool(threads);
  return computeSamplesCpu(problem, pool);
}

CpuVobs::CpuVobs(int threads)
    : pool_(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {}

FlagGrid obstacleCells(const SampleMap& samples, int cells, int sub) {
  const int n = cells * sub;
  FlagGrid grid(cells, cells);
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a)
      if (samples[static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)])
        grid.setObstacle(a / sub, b / sub);
  applyNeighbourRule(grid);
  return grid;
}

}  // namespace aramis::fluid
