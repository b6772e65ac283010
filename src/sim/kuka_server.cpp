#include "aramis/sim/kuka_server.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>

#include "aramis/hal/serial_port.hpp"

namespace aramis::sim {

namespace {
constexpr const char* kLog = "aramis-simkuka";
using Clock = std::chrono::steady_clock;
}  // namespace

PseudoTerminal PseudoTerminal::open() {
  PseudoTerminal pty;
  pty.master.reset(::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC));
  if (!pty.master.valid()) throw std::runtime_error("posix_openpt: " + hal::errnoText(errno));
  if (::grantpt(pty.master.get()) < 0 || ::unlockpt(pty.master.get()) < 0)
    throw std::runtime_error("grantpt/unlockpt: " + hal::errnoText(errno));
  char name[128] = {};
  if (::ptsname_r(pty.master.get(), name, sizeof name) != 0)
    throw std::runtime_error("ptsname_r: " + hal::errnoText(errno));
  pty.slave_path = name;
  pty.slave_hold.reset(::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC));
  if (!pty.slave_hold.valid()) throw std::runtime_error(std::string("open ") + name + ": " + hal::errnoText(errno));
  hal::SerialPort::makeRaw(pty.slave_hold.get(), 115200, name);  // no echo, no line editing before a client comes
  hal::setNonBlocking(pty.master.get(), "pty master");
  return pty;
}

KukaServer::KukaServer(model::RobotDescription robot, hal::UniqueFd line, std::chrono::microseconds cycle)
    : robot_(std::move(robot)), line_(std::move(line)), cycle_(cycle), measured_(robot_.home), target_(robot_.home) {}

KukaServer::~KukaServer() { stop(); }

void KukaServer::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { loop(); });
}

void KukaServer::stop() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void KukaServer::injectNoise(const std::string& bytes) {
  const std::lock_guard<std::mutex> lock(noise_mutex_);
  noise_ += bytes;
}

KukaServerCounts KukaServer::counts() const {
  return {cycles_.load(std::memory_order_relaxed), drops_.load(std::memory_order_relaxed),
          bad_.load(std::memory_order_relaxed)};
}

void KukaServer::reply(const std::string& body) {
  if (mute_.load(std::memory_order_acquire)) return;
  const std::string frame = hal::kuka::encodeFrame(body);
  std::size_t done = 0;
  const auto deadline = Clock::now() + std::chrono::milliseconds(100);
  while (done < frame.size() && Clock::now() < deadline) {
    const ssize_t n = ::write(line_.get(), frame.data() + done, frame.size() - done);
    if (n > 0)
      done += static_cast<std::size_t>(n);
    else if (n < 0 && errno != EAGAIN && errno != EINTR)
      return;
  }
}

void KukaServer::loop() {
  char buffer[512];
  while (running_.load(std::memory_order_acquire)) {
    const auto now0 = Clock::now();
    const auto timeout = real_time_.load() ? std::max(next_poll_ - now0, Clock::duration::zero())
                                           : Clock::duration(std::chrono::milliseconds(20));
    hal::waitReadable(line_.get(), std::min(timeout, Clock::duration(std::chrono::milliseconds(20))));
    for (;;) {
      const ssize_t n = ::read(line_.get(), buffer, sizeof buffer);
      if (n <= 0) break;
      reader_.feed(buffer, static_cast<std::size_t>(n));
    }
    bad_.store(reader_.badFrames(), std::memory_order_relaxed);
    const auto now = Clock::now();
    while (auto body = reader_.next())
      if (!mute_.load(std::memory_order_acquire)) handle(*body, now);
    {
      const std::lock_guard<std::mutex> lock(noise_mutex_);
      if (!noise_.empty()) {
        const ssize_t ignored = ::write(line_.get(), noise_.data(), noise_.size());
        (void)ignored;
        noise_.clear();
      }
    }
    if (real_time_.load() && Clock::now() >= next_poll_) {
      poll();
      next_poll_ += cycle_;
      if (next_poll_ < Clock::now()) next_poll_ = Clock::now() + cycle_;  // the server itself was late
    }
  }
}

void KukaServer::handle(const std::string& body, Clock::time_point now) {
  const auto t = hal::kuka::tokens(body);
  if (t.empty()) return;
  const std::string& cmd = t[0];
  if (cmd == "HELLO") {
    reply("OK HELLO KR6 " + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(cycle_).count()));
  } else if (cmd == "SRV" && t.size() == 2 && (t[1] == "0" || t[1] == "1")) {
    servo_.store(t[1] == "1");
    if (t[1] == "0") real_time_.store(false);
    reply("OK SRV " + t[1]);
  } else if (cmd == "STATE") {
    reply(std::string("STATE ") + (real_time_.load() ? "1" : "0") + (servo_.load() ? " 1 " : " 0 ") +
          hal::kuka::jointsToken(measured_));
  } else if (cmd == "RT" && t.size() == 2 && t[1] == "1") {
    if (!servo_.load()) return reply("ERR RT SERVO_OFF");
    target_ = measured_;
    fresh_ = false;
    next_poll_ = now + cycle_;
    real_time_.store(true);
    reply("OK RT 1");
  } else if (cmd == "RT" && t.size() == 2 && t[1] == "0") {
    real_time_.store(false);
    reply("OK RT 0");
  } else if (cmd == "POS") {
    if (!real_time_.load()) return reply("ERR POS NOT_RT");
    const auto q = hal::kuka::parseJoints(t, 2);
    if (t.size() != 8 || !q) return reply("ERR POS SYNTAX");
    if (const int j = hal::kuka::firstJointOutsideLimits(robot_, *q); j >= 0) {
      real_time_.store(false);
      drops_.fetch_add(1);
      hal::logLine(kLog, "position outside the joint limits (" + hal::kuka::describeLimitViolation(robot_, *q, j) +
                             "): leaving real-time mode");
      return reply("DROP " + std::to_string(cycle_count_) + " LIMIT " + robot_.joint_names[j]);
    }
    target_ = *q;
    target_seq_ = static_cast<std::uint32_t>(std::stoul(t[1]));
    fresh_ = true;
  } else {
    reply("ERR " + cmd + " UNKNOWN");
  }
}

void KukaServer::poll() {
  ++cycle_count_;
  cycles_.fetch_add(1, std::memory_order_relaxed);
  if (!fresh_) {
    real_time_.store(false);
    drops_.fetch_add(1);
    hal::logLine(kLog, "missed cycle " + std::to_string(cycle_count_) + ": no new position within " +
                           std::to_string(cycle_.count() / 1000) + " ms; leaving real-time mode");
    reply("DROP " + std::to_string(cycle_count_) + " MISSED");
    return;
  }
  fresh_ = false;
  const double dt = std::chrono::duration<double>(cycle_).count();
  for (int i = 0; i < kinematics::kRobotDof; ++i) {
    const double step = robot_.chain.limits(i).max_speed_rad_s * dt;
    measured_[i] += std::clamp(target_[i] - measured_[i], -step, step);
  }
  reply("ACK " + std::to_string(cycle_count_) + " " + std::to_string(target_seq_) + " " +
        hal::kuka::jointsToken(measured_));
}

}  // namespace aramis::sim
