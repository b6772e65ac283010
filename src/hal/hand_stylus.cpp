#include "aramis/hal/hand_stylus.hpp"

#include <stdexcept>

namespace aramis::hal {

kinematics::Vector3 defaultHandStylusBox() { return {40.0, 60.0, 40.0}; }

HandStylus::HandStylus(const kinematics::Vector3& half_extent_mm) : half_extent_(half_extent_mm) {
  if (!half_extent_.allFinite() || (half_extent_.array() <= 0.0).any())
    throw std::invalid_argument("HandStylus: every half extent of the workspace box must be > 0 mm");
  const std::lock_guard<std::mutex> lock(mutex_);
  publish();
}

kinematics::Vector3 HandStylus::clamp(const kinematics::Vector3& offset_mm) const {
  return offset_mm.cwiseMax(-half_extent_).cwiseMin(half_extent_);
}

void HandStylus::set(const StylusSample& sample) {
  const kinematics::Vector3 p = sample.pose.translation();
  const Eigen::Quaterniond q(sample.pose.linear());
  if (!p.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-9) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  current_.position_mm = clamp(p);
  current_.orientation = q.normalized();
  current_.button = sample.button;
  publish();
}

void HandStylus::setPose(const kinematics::Transform& pose) {
  StylusSample s;
  s.pose = pose;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    s.button = current_.button;
  }
  set(s);
}

void HandStylus::moveBy(const kinematics::Vector3& delta_mm) {
  if (!delta_mm.allFinite()) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  current_.position_mm = clamp(current_.position_mm + delta_mm);
  publish();
}

void HandStylus::rotateBy(const kinematics::Vector3& axis_angle_rad) {
  if (!axis_angle_rad.allFinite()) return;
  const double angle = axis_angle_rad.norm();
  if (angle == 0.0) return;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(angle, axis_angle_rad / angle));
  const std::lock_guard<std::mutex> lock(mutex_);
  current_.orientation = (turn * current_.orientation).normalized();
  publish();
}

void HandStylus::setButton(bool down) {
  const std::lock_guard<std::mutex> lock(mutex_);
  current_.button = down;
  publish();
}

void HandStylus::centre() {
  const std::lock_guard<std::mutex> lock(mutex_);
  current_.position_mm.setZero();
  current_.orientation.setIdentity();
  publish();
}

void HandStylus::publish() {
  Published p{};
  for (int i = 0; i < 3; ++i) p.position_mm[i] = current_.position_mm[i];
  p.quaternion[0] = current_.orientation.w();
  p.quaternion[1] = current_.orientation.x();
  p.quaternion[2] = current_.orientation.y();
  p.quaternion[3] = current_.orientation.z();
  p.button = current_.button;
  published_.store(p);
}

StylusSample HandStylus::toSample(const Published& p) {
  const Eigen::Quaterniond q(p.quaternion[0], p.quaternion[1], p.quaternion[2], p.quaternion[3]);
  StylusSample s;
  s.pose = kinematics::makeTransform(q.toRotationMatrix(),
                                     kinematics::Vector3(p.position_mm[0], p.position_mm[1], p.position_mm[2]));
  s.button = p.button;
  return s;
}

StylusSample HandStylus::sample() const { return toSample(published_.load()); }

bool HandStylus::trySample(StylusSample& out, int attempts) const {
  Published p{};
  if (!published_.tryLoad(p, attempts)) return false;
  out = toSample(p);
  return true;
}

std::uint64_t HandStylus::version() const { return published_.version(); }

StylusScript handScript(std::shared_ptr<const HandStylus> hand) {
  if (!hand) throw std::invalid_argument("handScript: no HandStylus");
  return [hand = std::move(hand), last = StylusSample{}](double /*t_s*/) mutable {
    hand->trySample(last, 8);
    return last;
  };
}

}  // namespace aramis::hal
