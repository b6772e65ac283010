#include "aramis/hal/simulated_phantom.hpp"

#include <algorithm>
#include <memory>

#include "aramis/hal/posix_io.hpp"
#include "aramis/hal/robot.hpp"
#include "aramis/io/csv.hpp"

namespace aramis::hal {

kinematics::Vector3 defaultWorkspaceCenter(const kinematics::PhantomGeometry& geometry) {
  return kinematics::PhantomKinematics(geometry).forward({0.0, kinematics::deg2rad(20.0), kinematics::deg2rad(40.0)});
}

SimulatedPhantom::SimulatedPhantom(SimulatedPhantomConfig config, StylusScript script)
    : config_(std::move(config)), kinematics_(config_.geometry), script_(std::move(script)) {
  if (!script_) script_ = [](double) { return StylusSample{}; };
}

namespace {

// Step-hold replay of one device's rows; before the first row the first pose holds.
StylusScript replay(const std::vector<io::MasterScriptRow>& all, const std::string& device) {
  auto rows = std::make_shared<std::vector<io::MasterScriptRow>>(io::rowsOf(all, device));
  return [rows](double t) {
    StylusSample s;
    if (rows->empty()) return s;
    auto it = std::upper_bound(rows->begin(), rows->end(), t,
                               [](double value, const io::MasterScriptRow& r) { return value < r.t_s; });
    const io::MasterScriptRow& r = it == rows->begin() ? rows->front() : *(it - 1);
    s.pose = r.pose.toTransform();
    s.button = r.button;
    return s;
  };
}

}  // namespace

SimulatedPhantom::SimulatedPhantom(const SimulatedPhantomConfig& config,
                                   const std::vector<io::MasterScriptRow>& script_rows)
    : SimulatedPhantom(config, replay(script_rows, config.name)) {}

void SimulatedPhantom::open() {
  open_ = true;
  frame_ = 0;
  outside_ = 0;
  invalid_forces_ = 0;
  outside_now_ = false;
  forces_.clear();
  forces_.reserve(config_.record_capacity);
  not_recorded_ = 0;
  const kinematics::PhantomIkResult rest = kinematics_.inverse(config_.workspace_center_mm);
  if (!rest.ok())
    throw LinkError(config_.name + ": the workspace centre (" + std::to_string(config_.workspace_center_mm.x()) + ", " +
                    std::to_string(config_.workspace_center_mm.y()) + ", " +
                    std::to_string(config_.workspace_center_mm.z()) + ") mm is outside the device's workspace");
  last_ = {};
  last_.pose = kinematics::translation(config_.workspace_center_mm);
  last_.joints_rad = rest.q;
}

void SimulatedPhantom::close() noexcept {
  if (!open_) return;
  if (forces_.size() < config_.record_capacity)
    forces_.push_back({static_cast<double>(frame_) / config_.geometry.servo_rate_hz, kinematics::Vector3::Zero(),
                       kinematics::Vector3::Zero()});  // forces to zero first
  open_ = false;
}

StylusState SimulatedPhantom::servoFrame(const kinematics::Vector3& force_N) {
  if (!open_) throw LinkError(config_.name + ": servoFrame on a closed device");
  ++frame_;
  const double t = static_cast<double>(frame_) / config_.geometry.servo_rate_hz;
  const StylusSample sample = script_(t);
  const kinematics::Vector3 p = config_.workspace_center_mm + sample.pose.translation();
  const kinematics::PhantomIkResult ik = kinematics_.inverseNearest(p, last_.joints_rad);
  if (ik.ok()) {
    last_.pose = kinematics::makeTransform(sample.pose.rotation(), p);
    last_.joints_rad = ik.q;
    if (outside_now_)
      logLine("phantom", config_.name + ": stylus back inside the workspace at t = " + std::to_string(t));
    outside_now_ = false;
  } else {
    ++outside_;
    if (!outside_now_)
      logLine("phantom", config_.name + ": scripted pose outside the workspace at t = " + std::to_string(t) +
                             " s; holding the last reachable pose");
    outside_now_ = true;
  }
  last_.t_s = t;
  last_.button = sample.button;
  last_.frame = frame_;

  const bool finite = force_N.allFinite();
  if (!finite) ++invalid_forces_;
  ForceRecord rec{t, finite ? force_N : kinematics::Vector3::Zero(), kinematics::Vector3::Zero()};
  const kinematics::ServoTorques servo = kinematics_.servoTorques(rec.requested_n, last_.joints_rad);
  if (servo.on()) rec.applied_n = servo.force_n;
  if (forces_.size() < config_.record_capacity)
    forces_.push_back(rec);
  else
    ++not_recorded_;
  return last_;
}

void SimulatedPhantom::writeForcesCsv(const std::filesystem::path& file) const {
  io::AtomicFile out(file);
  std::fprintf(out.handle(), "t,fx,fy,fz,requested_fx,requested_fy,requested_fz\n");
  for (const ForceRecord& r : forces_) {
    std::string line;
    for (const double v : {r.t_s, r.applied_n.x(), r.applied_n.y(), r.applied_n.z(), r.requested_n.x(),
                           r.requested_n.y(), r.requested_n.z()}) {
      if (!line.empty()) line += ',';
      io::appendNumber(line, v);
    }
    line += '\n';
    std::fputs(line.c_str(), out.handle());
  }
  out.commit();
}

}  // namespace aramis::hal
