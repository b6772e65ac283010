#include "aramis/trajectory/keyframe_plan.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "aramis/io/csv.hpp"

namespace aramis::trajectory {

const char* toString(Interpolation i) { return i == Interpolation::Linear ? "linear" : "spline"; }
const char* toString(Mode m) { return m == Mode::Stop ? "stop" : "nonstop"; }

namespace {

constexpr double kQuaternionTolerance = 1e-3;  // docs/formats/trajectory.md, docs/formats/keyframes.md
// Key-frames at most an hour after the plan's first (a checked plan samples every controller cycle: 0.5 million
// set-points at 7.11 ms) and at least 1 ms apart (a segment shorter than any controller cycle has no set-point
// to check).
constexpr double kMinKeyFrameGap = 1e-3;

void rejectUnknownKeys(const model::JsonReader& node, const std::set<std::string>& known) {
  if (!node.raw().is_object()) node.fail("expected an object");
  for (const auto& item : node.raw().items())
    if (!known.contains(item.key())) node.fail("unknown key '" + item.key() + "'");
}

std::string choice(const model::JsonReader& node, const std::string& key, const std::string& a, const std::string& b) {
  const std::string v = node.string(key);
  if (v != a && v != b) node.child(key).fail("expected \"" + a + "\" or \"" + b + "\", found \"" + v + "\"");
  return v;
}

Tcb parseTcb(const model::JsonReader& kf) {
  if (!kf.has("tcb")) return {};
  const auto v = kf.numbers<3>("tcb");
  return {v[0], v[1], v[2]};
}

KeyFrame parseKeyFrame(const model::JsonReader& kf) {
  rejectUnknownKeys(kf, {"t", "pose", "grip", "tcb"});
  KeyFrame out;
  out.t = kf.number("t");
  const auto p = kf.numbers<7>("pose");
  const kinematics::Quaternion q(p[3], p[4], p[5], p[6]);
  if (std::abs(q.norm() - 1.0) > kQuaternionTolerance)
    kf.child("pose").fail("quaternion qw,qx,qy,qz has length " + std::to_string(q.norm()) + ", not 1 (tolerance 1e-3)");
  out.pose.position_mm = kinematics::Vector3(p[0], p[1], p[2]);
  out.pose.orientation = q.normalized();
  out.grip = kf.number("grip", 0.0);
  out.tcb = parseTcb(kf);
  return out;
}

nlohmann::ordered_json toJson(const KeyFramePlan& plan) {
  nlohmann::ordered_json j;
  j["track"] = plan.track;
  j["interpolation"] = toString(plan.interpolation);
  j["mode"] = toString(plan.mode);
  nlohmann::ordered_json kfs = nlohmann::ordered_json::array();
  for (const KeyFrame& k : plan.keyframes) {
    nlohmann::ordered_json e;
    e["t"] = k.t;
    const kinematics::Vector3& p = k.pose.position_mm;
    const kinematics::Quaternion& q = k.pose.orientation;
    e["pose"] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
    e["grip"] = k.grip;
    if (!k.tcb.zero()) e["tcb"] = {k.tcb.tension, k.tcb.continuity, k.tcb.bias};
    kfs.push_back(e);
  }
  j["keyframes"] = kfs;
  return j;
}

}  // namespace

void KeyFramePlan::validate(const std::string& context) const {
  const auto fail = [&](const std::string& where, const std::string& what) {
    throw model::ConfigError(context + where + ": " + what);
  };
  if (track < 1 || track > 4)
    fail(".track", "must be 1..4 (docs/formats/trajectory.md), found " + std::to_string(track));
  if (keyframes.size() < 2)
    fail(".keyframes", "a plan needs at least two key-frames, found " + std::to_string(keyframes.size()));
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const KeyFrame& k = keyframes[i];
    const std::string at = ".keyframes[" + std::to_string(i) + "]";
    if (!std::isfinite(k.t)) fail(at + ".t", "not finite");
    if (!(k.t - keyframes.front().t <= kMaxPlanSpan))
      fail(at + ".t", "time " + io::formatNumber(k.t) + " s is more than " + io::formatNumber(kMaxPlanSpan) +
                          " s after the first key-frame (docs/formats/keyframes.md)");
    if (i > 0 && !(k.t >= keyframes[i - 1].t + kMinKeyFrameGap))
      fail(at + ".t", "time " + io::formatNumber(k.t) + " s is not at least " + io::formatNumber(kMinKeyFrameGap) +
                          " s after key-frame " + std::to_string(i - 1) + " (" + io::formatNumber(keyframes[i - 1].t) +
                          " s)");
    if (!k.pose.position_mm.allFinite()) fail(at + ".pose", "position not finite");
    if (!(std::abs(k.pose.orientation.norm() - 1.0) <= kQuaternionTolerance))
      fail(at + ".pose", "not a unit quaternion");
    if (!(k.grip >= 0.0 && k.grip <= 1.0)) fail(at + ".grip", "must be between 0 (open) and 1 (closed)");
    for (const double v : {k.tcb.tension, k.tcb.continuity, k.tcb.bias})
      if (!(std::abs(v) <= 1.0)) fail(at + ".tcb", "tension, continuity and bias must lie in [-1, 1]");
  }
}

void KeyFramePlan::stretchSegment(std::size_t segment, double extra_s) {
  for (std::size_t i = segment + 1; i < keyframes.size(); ++i) keyframes[i].t += extra_s;
}

double KeyFrameProgram::startTime() const {
  double t = std::numeric_limits<double>::infinity();
  for (const KeyFramePlan& p : plans) t = std::min(t, p.startTime());
  return t;
}

double KeyFrameProgram::endTime() const {
  double t = -std::numeric_limits<double>::infinity();
  for (const KeyFramePlan& p : plans) t = std::max(t, p.endTime());
  return t;
}

const KeyFramePlan* KeyFrameProgram::plan(int track) const {
  for (const KeyFramePlan& p : plans)
    if (p.track == track) return &p;
  return nullptr;
}

KeyFramePlan parsePlan(const model::JsonReader& node) {
  rejectUnknownKeys(node, {"track", "interpolation", "mode", "keyframes", "comment"});
  KeyFramePlan plan;
  const double track = node.number("track");
  if (track != std::floor(track) || track < 1 || track > 4)
    node.child("track").fail("must be 1..4 (docs/formats/trajectory.md: 1 right, 2 left, 3 assistant, 4 camera)");
  plan.track = static_cast<int>(track);
  plan.interpolation =
      choice(node, "interpolation", "spline", "linear") == "linear" ? Interpolation::Linear : Interpolation::Spline;
  plan.mode = choice(node, "mode", "nonstop", "stop") == "stop" ? Mode::Stop : Mode::NonStop;
  const model::JsonReader kfs = node.child("keyframes");
  for (std::size_t i = 0; i < kfs.size(); ++i) plan.keyframes.push_back(parseKeyFrame(kfs.element(i)));
  plan.validate(node.context());
  return plan;
}

KeyFrameProgram parseKeyFrames(const std::string& json_text, const std::string& context) {
  const model::JsonReader root = model::JsonReader::fromText(json_text, context);
  KeyFrameProgram program;
  if (root.has("plans")) {
    rejectUnknownKeys(root, {"plans", "comment"});
    const model::JsonReader plans = root.child("plans");
    if (plans.size() == 0) plans.fail("needs at least one plan");
    for (std::size_t i = 0; i < plans.size(); ++i) {
      const model::JsonReader p = plans.element(i);
      program.plans.push_back(parsePlan(p));
      for (std::size_t k = 0; k < i; ++k)
        if (program.plans[k].track == program.plans[i].track)
          p.child("track").fail("track " + std::to_string(program.plans[i].track) + " already planned in plans[" +
                                std::to_string(k) + "]");
    }
  } else {
    program.plans.push_back(parsePlan(root));
  }
  return program;
}

KeyFrameProgram loadKeyFrames(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw model::ConfigError(file.string() + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return parseKeyFrames(text.str(), file.string());
}

std::string keyFramesJson(const KeyFramePlan& plan) { return toJson(plan).dump(2) + "\n"; }

std::string keyFramesJson(const KeyFrameProgram& program) {
  if (program.plans.size() == 1) return keyFramesJson(program.plans.front());
  nlohmann::ordered_json j;
  j["plans"] = nlohmann::ordered_json::array();
  for (const KeyFramePlan& p : program.plans) j["plans"].push_back(toJson(p));
  return j.dump(2) + "\n";
}

void saveKeyFrames(const std::filesystem::path& file, const KeyFrameProgram& program) {
  const std::string text = keyFramesJson(program);
  io::AtomicFile out(file);
  if (std::fwrite(text.data(), 1, text.size(), out.handle()) != text.size())
    throw std::runtime_error(file.string() + ": write failed");
  out.commit();
}

KeyFramePlan insertPart(const KeyFramePlan& into, const KeyFramePlan& part, double from_s, double to_s, double at_s,
                        double gap_s) {
  const std::string context = "insert";
  if (!(to_s >= from_s))
    throw model::ConfigError(context + ": part end " + std::to_string(to_s) + " s is before its start");
  if (!(gap_s >= 0.0)) throw model::ConfigError(context + ": gap must not be negative");
  std::vector<KeyFrame> inserted;
  for (const KeyFrame& k : part.keyframes)
    if (k.t >= from_s && k.t <= to_s) inserted.push_back(k);
  if (inserted.empty())
    throw model::ConfigError(context + ": the part has no key-frame between " + std::to_string(from_s) + " and " +
                             std::to_string(to_s) + " s");
  KeyFramePlan out = into;
  out.keyframes.clear();
  const double shift_later = (to_s - from_s) + gap_s;
  for (const KeyFrame& k : into.keyframes)
    if (k.t < at_s) out.keyframes.push_back(k);
  for (KeyFrame k : inserted) {
    k.t = at_s + (k.t - from_s);
    out.keyframes.push_back(k);
  }
  for (KeyFrame k : into.keyframes) {
    if (k.t < at_s) continue;
    k.t += shift_later;
    out.keyframes.push_back(k);
  }
  out.validate(context);
  return out;
}

}  // namespace aramis::trajectory
