#include "aramis/hal/kuka/kuka_kr6.hpp"

#include <cmath>
#include <thread>

#include "aramis/model/json_reader.hpp"

namespace aramis::hal {

namespace {
constexpr const char* kProtocolVersion = "1";
}

KukaLinkConfig KukaLinkConfig::load(const std::filesystem::path& file) {
  const model::JsonReader root = model::JsonReader::fromFile(file);
  root.expectSchema("aramis.kuka-link/1");
  KukaLinkConfig c;
  c.device = root.string("device");
  const double baud = root.number("baud", 115200);
  c.baud = static_cast<int>(baud);
  if (c.baud != baud) root.child("baud").fail("baud must be an integer");
  if (!SerialPort::supportedBaud(c.baud)) root.child("baud").fail("unsupported baud rate " + std::to_string(c.baud));
  c.reply_timeout = std::chrono::milliseconds(std::lround(root.numberIn("reply_timeout_ms", 100, 1, 60000)));
  c.watchdog_cycles = root.integer("watchdog_cycles", 3);
  if (c.watchdog_cycles < 1 || c.watchdog_cycles > 1000)
    root.child("watchdog_cycles").fail("must be a whole number 1 .. 1000");
  c.send_period_fraction = root.number("send_period_fraction", 0.5);
  if (!(c.send_period_fraction > 0 && c.send_period_fraction <= 1))
    root.child("send_period_fraction").fail("must be in (0, 1]");
  return c;
}

KukaKR6::KukaKR6(model::RobotDescription description, KukaLinkConfig config)
    : description_(std::move(description)), config_(std::move(config)) {}

KukaKR6::~KukaKR6() { disconnect(); }

std::chrono::nanoseconds KukaKR6::controllerCycle() const {
  return std::chrono::nanoseconds(static_cast<long long>(std::llround(description_.controller_cycle_s * 1e9)));
}

KukaLinkCounts KukaKR6::counts() const {
  KukaLinkCounts c = counts_;
  c.bad_frames = reader_.badFrames() + unparsable_;
  return c;
}

void KukaKR6::fail(const std::string& what) {
  fault_ = name() + ": " + what;
  logLine("kuka", fault_ + "; safe stop (RT 0, SRV 0)");
  safeStop();
  state_ = LinkState::Fault;
  throw LinkError(fault_);
}

void KukaKR6::requireState(LinkState wanted, const char* operation) const {
  if (state_ != wanted)
    throw LinkError(name() + ": " + operation + " needs the link " + toString(wanted) + ", it is " + toString(state_));
}

void KukaKR6::send(const std::string& body) { port_->writeAll(kuka::encodeFrame(body), config_.reply_timeout); }

void KukaKR6::pump() {
  inbox_.clear();
  if (!port_->readAvailable(inbox_)) {
    reader_.feed(inbox_.data(), inbox_.size());
    fail("serial line hung up (the server side closed)");
  }
  reader_.feed(inbox_.data(), inbox_.size());
}

std::vector<std::string> KukaKR6::request(const std::string& body, const std::string& expect) {
  try {
    send(body);
  } catch (const LinkError& e) {
    fail(e.what());
  }
  const auto deadline = Clock::now() + config_.reply_timeout;
  const std::string command = kuka::tokens(body).at(0);
  for (;;) {
    pump();
    while (auto frame = reader_.next()) {
      auto t = kuka::tokens(*frame);
      if (t.empty()) continue;
      if (t[0] == expect && (expect != "OK" || (t.size() > 1 && t[1] == command))) return t;
      if (t[0] == "ERR" && t.size() > 1 && t[1] == command) {
        const std::string reason = t.size() > 2 ? t[2] : "unknown";
        std::string message = name();
        message += ": server refused ";
        message += command;
        message += ": ";
        message += reason;
        throw LinkError(message);
      }
      // ACK/DROP left over from real-time mode, or a reply to an earlier request: skip.
    }
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero())
      fail("no reply to " + command + " within " + std::to_string(config_.reply_timeout.count()) + " ms");
    waitReadable(port_->fd(), left);
  }
}

void KukaKR6::connect() {
  disconnect();
  fault_.clear();
  try {
    port_ = std::make_unique<SerialPort>(config_.device, config_.baud);
  } catch (const std::invalid_argument& e) {
    throw LinkError(name() + ": " + e.what());
  }
  reader_ = {};
  counts_ = {};
  unparsable_ = 0;
  state_ = LinkState::Connected;
  const auto t = request(std::string("HELLO ") + kProtocolVersion, "OK");
  if (t.size() < 4 || t[2] != "KR6") fail("unexpected greeting from the server");
  logLine("kuka", name() + ": connected (server cycle " + t[3] + " ms)");
}

void KukaKR6::disconnect() noexcept {
  if (!port_) return;
  if (state_ == LinkState::RealTime) stopRealTime();
  if (state_ == LinkState::Connected) {
    try {
      request("SRV 0", "OK");
    } catch (const std::exception&) {
    }
  }
  port_.reset();
  state_ = LinkState::Disconnected;
}

void KukaKR6::servosOn() {
  requireState(LinkState::Connected, "servosOn");
  request("SRV 1", "OK");
}

void KukaKR6::servosOff() {
  if (state_ == LinkState::RealTime) stopRealTime();
  requireState(LinkState::Connected, "servosOff");
  request("SRV 0", "OK");
}

KukaKR6::Status KukaKR6::queryState() {
  const auto t = request("STATE", "STATE");
  const auto q = kuka::parseJoints(t, 3);
  if (t.size() != 9 || !q) fail("malformed STATE reply");
  return {t[1] == "1", t[2] == "1", *q};
}

bool KukaKR6::servosAreOn() {
  requireState(LinkState::Connected, "servosAreOn");
  return queryState().servo;
}

kinematics::Joints KukaKR6::readJoints() {
  requireState(LinkState::Connected, "readJoints");
  return queryState().joints;
}

void KukaKR6::startRealTime() {
  requireState(LinkState::Connected, "startRealTime");
  const Status s = queryState();
  if (!s.servo) throw LinkError(name() + ": startRealTime needs the servos on");
  request("RT 1", "OK");
  rt_at_ = Clock::now();
  pending_reply_ = false;
  state_ = LinkState::RealTime;
  last_sent_ = s.joints;
  measured_ = s.joints;
  have_cycle_ = false;
  lost_ = late_ = 0;
  // The first poll comes one server cycle after "OK RT 1": send the current posture now.
  try {
    send("POS " + std::to_string(++seq_) + " " + kuka::jointsToken(last_sent_));
  } catch (const LinkError& e) {
    fail(e.what());
  }
  ++counts_.positions_sent;
  last_send_ = last_ack_ = Clock::now();
}

void KukaKR6::handleRealTimeFrame(const std::vector<std::string>& t, CycleResult& result) {
  if (t[0] == "ACK") {
    const auto q = kuka::parseJoints(t, 3);
    if (t.size() != 9 || !q) {
      ++unparsable_;
      return;
    }
    const std::uint64_t cycle = std::stoull(t[1]);
    if (have_cycle_ && cycle > controller_cycle_ + 1)
      lost_ += static_cast<std::uint32_t>(cycle - controller_cycle_ - 1);
    have_cycle_ = true;
    controller_cycle_ = cycle;
    measured_ = *q;
    last_ack_ = Clock::now();
    ++counts_.acks;
    result.reply = true;
  } else if (t[0] == "DROP") {
    ++late_;
    const std::string why = t.size() > 2 ? t[2] : "?";
    fail("server left real-time mode at cycle " + (t.size() > 1 ? t[1] : std::string("?")) + ": " +
         (why == "MISSED" ? std::string("no new position within one cycle") : why + (t.size() > 3 ? " " + t[3] : "")));
  }
}

CycleResult KukaKR6::tick(const kinematics::Joints& command) {
  requireState(LinkState::RealTime, "tick");
  const auto now = Clock::now();
  if (!command.allFinite()) fail("non-finite joint command");
  if (const int j = kuka::firstJointOutsideLimits(description_, command); j >= 0)
    fail("command outside the joint limits (" + kuka::describeLimitViolation(description_, command, j) + ")");
  const double cycle_s = description_.controller_cycle_s;
  const double send_period_s = config_.send_period_fraction * cycle_s;
  const double since_send = std::chrono::duration<double>(now - last_send_).count();
  for (int i = 0; i < kinematics::kRobotDof; ++i) {
    const double allowed = description_.chain.limits(i).max_speed_rad_s * std::max(since_send, send_period_s);
    if (std::abs(command[i] - last_sent_[i]) > allowed * 1.05 + 1e-9)
      fail("command faster than the speed limit of " + description_.joint_names[i]);
  }

  CycleResult result;
  result.reply = pending_reply_;
  pending_reply_ = false;
  drainFrames(result);
  const double silent_s = std::chrono::duration<double>(now - last_ack_).count();
  if (silent_s > config_.watchdog_cycles * cycle_s)
    fail("no reply from the server for " + std::to_string(static_cast<int>(silent_s * 1000)) + " ms (watchdog " +
         std::to_string(config_.watchdog_cycles) + " cycles)");
  if (since_send >= send_period_s) {
    try {
      send("POS " + std::to_string(++seq_) + " " + kuka::jointsToken(command));
    } catch (const LinkError& e) {
      fail(e.what());
    }
    last_sent_ = command;
    last_send_ = now;
    ++counts_.positions_sent;
    result.sent = true;
  }
  result.measured = measured_;
  result.controller_cycle = controller_cycle_;
  result.lost = lost_;
  result.late = late_;
  return result;
}

void KukaKR6::drainFrames(CycleResult& result) {
  pump();
  while (auto frame = reader_.next()) {
    const auto t = kuka::tokens(*frame);
    if (!t.empty()) handleRealTimeFrame(t, result);
  }
}

// The server takes the newest POS at each poll and numbers its polls consecutively (ACK <cycle>, the first poll is 1,
// one cycle after RT 1; docs/protocols/kuka.md). With every ACK read off the line now, a POS sent now is taken at
// the poll after the last acknowledged one, or later by the polls whose ACK is overdue.
std::uint64_t KukaKR6::commandCycle() {
  requireState(LinkState::RealTime, "commandCycle");
  CycleResult read;
  drainFrames(read);
  pending_reply_ = pending_reply_ || read.reply;
  const double cycle_s = description_.controller_cycle_s;
  const auto since = [&](Clock::time_point t) {
    return static_cast<std::uint64_t>(std::floor(std::chrono::duration<double>(Clock::now() - t).count() / cycle_s));
  };
  if (!have_cycle_) return 1 + since(rt_at_);
  return controller_cycle_ + 1 + since(last_ack_);
}

void KukaKR6::stopRealTime() noexcept {
  if (state_ != LinkState::RealTime) return;
  state_ = LinkState::Connected;
  try {
    request("RT 0", "OK");
  } catch (const std::exception&) {
    // fail() already logged and went to the safe state
  }
}

void KukaKR6::safeStop() noexcept {
  if (!port_) return;
  try {
    send("RT 0");
    send("SRV 0");
    // Wait (bounded) for the servo-off confirmation; a silent server gets no more time than that.
    const auto deadline = Clock::now() + config_.reply_timeout;
    while (Clock::now() < deadline) {
      inbox_.clear();
      if (!port_->readAvailable(inbox_)) break;
      reader_.feed(inbox_.data(), inbox_.size());
      while (auto frame = reader_.next())
        if (frame->rfind("OK SRV 0", 0) == 0) return;
      waitReadable(port_->fd(), deadline - Clock::now());
    }
    logLine("kuka", name() + ": safe stop: no confirmation of SRV 0 within " +
                        std::to_string(config_.reply_timeout.count()) + " ms");
  } catch (const std::exception& e) {
    logLine("kuka", name() + ": safe stop: " + e.what());
  }
}

}  // namespace aramis::hal
