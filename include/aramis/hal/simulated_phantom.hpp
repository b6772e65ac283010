#pragma once
// A simulated PHANToM (thesis 3.1.3; docs/hal.md "The simulator"): the stylus follows a script
// (a function of time, or the rows of a master-console script / recording of docs/formats/console-script.md
// for this device, each pose holding until the next row), and every force the
// controller asks for is recorded.
//
// Device clock: servo frame n is at t = n / servo_rate_hz (deterministic, no wall clock).
// Script positions are offsets from the device's workspace centre (docs/formats/console-script.md: "around
// the device's workspace centre at the origin of P"); StylusState::pose and the joints are
// in the kinematic frame P of kinematics/phantom.hpp, i.e. centre + script position.
// Joints come from PhantomKinematics IK (nearest to the previous solution); a pose
// outside the workspace is refused: the stylus stays at the last reachable pose and the
// frame is counted in outsideWorkspace(). Forces are clamped to the peak force (direction
// kept); the force actually displayed is what the servo torques produce (0 near the axis
// of servo 1, kinematics/phantom.hpp).
#include <functional>
#include <string>
#include <vector>

#include "aramis/hal/phantom_device.hpp"
#include "aramis/io/master_script.hpp"
#include "aramis/kinematics/phantom.hpp"

namespace aramis::hal {

struct StylusSample {
  kinematics::Transform pose =
      kinematics::Transform::Identity();  // offset from the workspace centre (position) and orientation in P
  bool button = false;
};
using StylusScript = std::function<StylusSample(double t_s)>;

struct ForceRecord {
  double t_s = 0.0;
  kinematics::Vector3 requested_n = kinematics::Vector3::Zero();  // what servoFrame() was given (0 if not finite)
  kinematics::Vector3 applied_n = kinematics::Vector3::Zero();    // after the clamp and the servo mapping
};

struct SimulatedPhantomConfig {
  std::string name = "phantom-right";
  kinematics::PhantomGeometry geometry;
  kinematics::Vector3 workspace_center_mm = kinematics::Vector3::Zero();  // in P; see defaultWorkspaceCenter()
  std::size_t record_capacity = 600000;  // forces kept (10 min at 1 kHz), reserved at open()
};

// FK of the arm posture q = (0, 20, 40) deg: a central, well-conditioned point of the workspace.
kinematics::Vector3 defaultWorkspaceCenter(const kinematics::PhantomGeometry& geometry);

class SimulatedPhantom final : public PhantomDevice {
 public:
  SimulatedPhantom(SimulatedPhantomConfig config, StylusScript script);
  // Replays the rows of `config.name` in a master-console script (other devices' rows are ignored).
  SimulatedPhantom(const SimulatedPhantomConfig& config, const std::vector<io::MasterScriptRow>& script_rows);

  std::string name() const override { return config_.name; }
  void open() override;
  void close() noexcept override;
  StylusState servoFrame(const kinematics::Vector3& force_N) override;
  double peakForceN() const override { return config_.geometry.max_force_n; }

  const std::vector<ForceRecord>& forces() const { return forces_; }
  std::uint64_t forcesNotRecorded() const { return not_recorded_; }
  std::uint64_t outsideWorkspace() const { return outside_; }
  // Non-finite force requests: displayed and recorded as zero.
  std::uint64_t invalidForces() const { return invalid_forces_; }
  // Writes the recorded forces as CSV "t,fx,fy,fz,requested_fx,requested_fy,requested_fz" (atomic).
  void writeForcesCsv(const std::filesystem::path& file) const;

 private:
  SimulatedPhantomConfig config_;
  kinematics::PhantomKinematics kinematics_;
  StylusScript script_;
  bool open_ = false;
  std::uint64_t frame_ = 0;
  StylusState last_;
  bool outside_now_ = false;
  std::uint64_t outside_ = 0;
  std::vector<ForceRecord> forces_;
  std::uint64_t not_recorded_ = 0;
  std::uint64_t invalid_forces_ = 0;
};

}  // namespace aramis::hal
