// Links only aramis_core (tests/checks/CMakeLists.txt): the layering check runs ldd on it and fails if a Qt GUI,
// Coin or SoQt library shows up. It uses a core symbol so that the library is really linked in.
#include "aramis/kinematics/frame.hpp"

int main() {
  const aramis::kinematics::Matrix3 rotation = aramis::kinematics::rotZ(aramis::kinematics::deg2rad(90.0));
  return rotation(0, 0) > 0.5 ? 1 : 0;
}
