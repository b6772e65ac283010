// aramis-cli ik (docs/cli.md "ik"): flange poses in the robot base frame to joints.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "aramis/io/csv.hpp"
#include "aramis/model/robot_description.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

const std::vector<std::string> kPoseHeader = {"x", "y", "z", "qw", "qx", "qy", "qz"};

std::vector<kinematics::Transform> readPoses(const std::string& file) {
  std::vector<io::CsvRow> rows;
  try {
    rows = io::readNumericCsv(file, kPoseHeader);
  } catch (const io::CsvError& e) {
    throw UsageError(e.what());
  }
  std::vector<kinematics::Transform> poses;
  poses.reserve(rows.size());
  for (const io::CsvRow& r : rows) {
    const kinematics::Quaternion q(r.values[3], r.values[4], r.values[5], r.values[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw UsageError(file + ":" + std::to_string(r.line) + ": quaternion norm " + std::to_string(q.norm()) +
                       " is not 1 (tolerance 1e-3)");
    poses.push_back(kinematics::makeTransform(q.normalized().toRotationMatrix(),
                                              kinematics::Vector3(r.values[0], r.values[1], r.values[2])));
  }
  return poses;
}

struct Counts {
  int solved = 0, unreachable = 0, out_of_limits = 0, invalid = 0;
};

// The first pose takes the robot's preferred branch (thesis A.3) nearest to its
// home posture; every later pose the solution nearest to the previous one.
kinematics::IkResult solveInSequence(const kinematics::SphericalWristIk& ik, const model::RobotDescription& robot,
                                     const kinematics::Transform& pose, const kinematics::Joints* previous) {
  if (previous) return ik.solveNearest(pose, *previous);
  kinematics::IkResult r = ik.solveBranch(pose, robot.preferred_branch, robot.home);
  return r.ok() ? r : ik.solveNearest(pose, robot.home);
}

int runIk(const Args& args) {
  const model::RobotDescription robot = model::RobotDescription::loadNamed(args.require("robot"));
  const std::vector<kinematics::Transform> poses = readPoses(args.require("in"));
  const kinematics::SphericalWristIk ik(robot.chain);
  io::AtomicFile out(args.require("out"));
  std::fprintf(out.handle(), "ok,j1,j2,j3,j4,j5,j6\n");
  Counts counts;
  kinematics::Joints last;
  bool have_last = false;
  for (const kinematics::Transform& pose : poses) {
    const kinematics::IkResult r = solveInSequence(ik, robot, pose, have_last ? &last : nullptr);
    if (!r.ok()) {
      std::fprintf(out.handle(), "0,,,,,,\n");
      if (r.status == kinematics::IkStatus::Unreachable)
        ++counts.unreachable;
      else if (r.status == kinematics::IkStatus::OutOfLimits)
        ++counts.out_of_limits;
      else
        ++counts.invalid;
      continue;
    }
    std::fprintf(out.handle(), "1");
    for (int j = 0; j < kinematics::kRobotDof; ++j) std::fprintf(out.handle(), ",%.17g", r.q[j]);
    std::fprintf(out.handle(), "\n");
    last = r.q;
    have_last = true;
    ++counts.solved;
  }
  out.commit();
  std::printf("{\"robot\":\"%s\",\"poses\":%zu,\"solved\":%d,\"unreachable\":%d,\"out_of_limits\":%d,\"invalid\":%d}\n",
              robot.name.c_str(), poses.size(), counts.solved, counts.unreachable, counts.out_of_limits,
              counts.invalid);
  return kExitOk;
}

}  // namespace

Command ikCommand() {
  return {"ik",
          "closed-form robot IK of flange poses (CSV in, CSV out)",
          "usage: aramis-cli ik --robot melfa6sl|kr6|FILE.json --in POSES.csv --out JOINTS.csv\n\n"
          "POSES.csv header x,y,z,qw,qx,qy,qz: flange poses in the robot's base frame (mm, unit quaternion).\n"
          "JOINTS.csv header ok,j1,...,j6: ok=1 with controller joint angles in rad where a solution within\n"
          "the joint limits exists (FK per the DH table of thesis A.2 reproduces the pose), else ok=0 and\n"
          "empty joints. The first pose takes the robot's preferred branch nearest its home posture, each\n"
          "later pose the solution nearest the previous one (a continuous posture along the file).\n"
          "Prints {\"poses\":N,\"solved\":K,...} on stdout. Exit 2 on bad arguments or malformed input\n"
          "(nothing is written then).\n",
          {"robot", "in", "out"},
          {},
          runIk};
}

}  // namespace aramis::cli
