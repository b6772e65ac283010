#include "aramis/model/robot_description.hpp"

#include <cmath>

#include "aramis/model/json_reader.hpp"
#include "joint_limits_reader.hpp"

namespace aramis::model {

namespace {

kinematics::DhConvention parseConvention(const JsonReader& dh) {
  const std::string c = dh.string("convention");
  if (c == "standard") return kinematics::DhConvention::Standard;
  if (c == "modified") return kinematics::DhConvention::Modified;
  dh.child("convention").fail("must be 'standard' or 'modified', not '" + c + "'");
}

kinematics::DhRow parseRow(const JsonReader& row, const JsonReader& joint) {
  kinematics::DhRow r;
  r.a_mm = row.number("a");
  r.alpha_rad = kinematics::deg2rad(row.number("alpha"));
  r.d_mm = row.number("d");
  r.offset_rad = kinematics::deg2rad(row.number("offset", 0.0));
  r.sign = row.number("sign", 1.0);
  if (r.sign != 1.0 && r.sign != -1.0) row.child("sign").fail("must be +1 or -1");
  r.limits = readJointLimits(joint);
  return r;
}

kinematics::Branch parseBranch(const JsonReader& b) {
  kinematics::Branch out;
  const std::string shoulder = b.string("shoulder", "front");
  const std::string elbow = b.string("elbow", "up");
  const std::string wrist = b.string("wrist", "no-flip");
  if (shoulder != "front" && shoulder != "back") b.child("shoulder").fail("must be 'front' or 'back'");
  if (elbow != "up" && elbow != "down") b.child("elbow").fail("must be 'up' or 'down'");
  if (wrist != "flip" && wrist != "no-flip") b.child("wrist").fail("must be 'flip' or 'no-flip'");
  out.shoulder_back = shoulder == "back";
  out.elbow_down = elbow == "down";
  out.wrist_flip = wrist == "flip";
  return out;
}

// {"link": i, "name": "...", "center": [x,y,z], "half": [hx,hy,hz], "quaternion": [w,x,y,z]} in link-frame mm.
LinkBox parseLinkBox(const JsonReader& j) {
  LinkBox b;
  const double link = j.number("link");
  if (link < 0.0 || link > kinematics::kRobotDof || link != std::floor(link))
    j.child("link").fail("must be a link index 0 (base) .. 6 (flange)");
  b.link = static_cast<int>(link);
  b.name = j.string("name", "link" + std::to_string(b.link));
  const auto c = j.numbers<3>("center");
  const auto h = j.numbers<3>("half");
  b.link_T_box = kinematics::translation(kinematics::Vector3(c[0], c[1], c[2]));
  b.half_mm = kinematics::Vector3(h[0], h[1], h[2]);
  if ((b.half_mm.array() < 0.0).any()) j.child("half").fail("half extents must not be negative");
  if (j.has("quaternion")) {
    const auto q = j.unitQuaternion("quaternion");
    b.link_T_box.linear() = kinematics::Quaternion(q[0], q[1], q[2], q[3]).toRotationMatrix();
  }
  return b;
}

}  // namespace

RobotDescription RobotDescription::load(const std::filesystem::path& file) {
  const JsonReader root = JsonReader::fromFile(file);
  root.expectSchema("aramis.robot/1");
  RobotDescription d;
  d.name = root.string("name");
  d.vendor = root.string("vendor", "");
  d.model = root.string("model", "");
  const JsonReader dh = root.child("dh");
  const JsonReader rows = dh.child("rows");
  const JsonReader joints = root.child("joints");
  if (rows.size() != kinematics::kRobotDof) rows.fail("expected 6 rows");
  if (joints.size() != kinematics::kRobotDof) joints.fail("expected 6 joints");
  std::array<kinematics::DhRow, kinematics::kRobotDof> parsed;
  for (int i = 0; i < kinematics::kRobotDof; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    parsed[idx] = parseRow(rows.element(idx), joints.element(idx));
    d.joint_names[i] = joints.element(idx).string("name", "J" + std::to_string(i + 1));
  }
  d.chain = kinematics::DhChain(parseConvention(dh), parsed);
  if (root.has("preferred_branch")) d.preferred_branch = parseBranch(root.child("preferred_branch"));
  if (root.has("home")) {
    const auto home = root.numbers<kinematics::kRobotDof>("home");
    for (int i = 0; i < kinematics::kRobotDof; ++i) d.home[i] = kinematics::deg2rad(home[static_cast<std::size_t>(i)]);
    if (const std::string v = d.chain.limitViolation(d.home); !v.empty()) root.child("home").fail(v);
  }
  if (root.has("controller"))
    d.controller_cycle_s = root.child("controller").numberIn("cycle_ms", 0.1, 1000.0) / 1000.0;
  if (root.has("collision")) {
    const JsonReader boxes = root.child("collision");
    for (std::size_t i = 0; i < boxes.size(); ++i) d.collision_boxes.push_back(parseLinkBox(boxes.element(i)));
  }
  try {
    kinematics::SphericalWristIk check(d.chain);
  } catch (const std::invalid_argument& e) {
    dh.fail(e.what());
  }
  return d;
}

RobotDescription RobotDescription::loadNamed(const std::string& name_or_path) {
  return load(resolveModel("robots", name_or_path));
}

}  // namespace aramis::model
