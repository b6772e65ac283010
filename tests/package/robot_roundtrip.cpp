// Loads a shipped robot by name through the installed data directory, and checks FK(IK(FK(q))) = FK(q).
#include <cstdio>
#include <exception>

#include "aramis/kinematics/robot_ik.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/model/robot_description.hpp"

int main(int argc, char** argv) {
  try {
    const auto robot = aramis::model::RobotDescription::loadNamed(argc > 1 ? argv[1] : "melfa6sl");
    aramis::kinematics::Joints q = robot.home;
    q[1] += 0.3;
    q[4] += 0.4;
    const aramis::kinematics::Transform target = robot.chain.forward(q);
    const aramis::kinematics::SphericalWristIk ik(robot.chain);
    const auto solution = ik.solveNearest(target, robot.home);
    if (!solution.ok()) {
      std::fprintf(stderr, "ik: %s\n", solution.message.c_str());
      return 1;
    }
    const double error_mm = (robot.chain.forward(solution.q).translation() - target.translation()).norm();
    std::printf("data %s robot %s fk-ik error %.3g mm\n", aramis::model::dataDir().c_str(), robot.name.c_str(),
                error_mm);
    return error_mm < 1e-6 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot_roundtrip: %s\n", e.what());
    return 1;
  }
}
