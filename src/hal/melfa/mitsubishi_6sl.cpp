#include "aramis/hal/melfa/mitsubishi_6sl.hpp"

#include <sys/socket.h>
#include <cerrno>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "../net.hpp"
#include "aramis/hal/melfa/mxt_packet.hpp"
#include "aramis/hal/melfa/r3_protocol.hpp"
#include "aramis/kinematics/frame.hpp"

namespace aramis::hal {

namespace {

using net::Clock;

constexpr std::uint8_t kServoOnBit = 0x20;  // DSTATE run-status byte (docs/protocols/melfa.md)

mxt::JointValues toWire(const kinematics::Joints& q) {
  mxt::JointValues v{};
  for (int i = 0; i < kinematics::kRobotDof; ++i) v[static_cast<std::size_t>(i)] = static_cast<float>(q[i]);
  return v;
}

kinematics::Joints fromWire(const mxt::JointValues& v) {
  kinematics::Joints q;
  for (int i = 0; i < kinematics::kRobotDof; ++i) q[i] = static_cast<double>(v[static_cast<std::size_t>(i)]);
  return q;
}

// "J1;<deg>;J2;<deg>;...": the six joint angles in degrees (docs/protocols/melfa.md, assumed layout).
std::optional<kinematics::Joints> parseJposf(const std::string& answer) {
  std::vector<std::string> fields;
  std::stringstream ss(answer);
  for (std::string f; std::getline(ss, f, ';');) fields.push_back(f);
  kinematics::Joints q = kinematics::Joints::Zero();
  int found = 0;
  for (std::size_t i = 0; i + 1 < fields.size(); ++i) {
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      if (fields[i] != "J" + std::to_string(j + 1)) continue;
      char* end = nullptr;
      const double v = std::strtod(fields[i + 1].c_str(), &end);
      if (end == fields[i + 1].c_str() || !std::isfinite(v)) return std::nullopt;
      q[j] = kinematics::deg2rad(v);
      ++found;
    }
  }
  if (found != kinematics::kRobotDof) return std::nullopt;
  return q;
}

}  // namespace

struct Mitsubishi6SL::Impl {
  model::RobotDescription desc;
  Mitsubishi6SLConfig cfg;
  LinkState state = LinkState::Disconnected;
  std::string last_fault;
  UniqueFd tcp;
  UniqueFd udp;
  sockaddr_in tcp_addr{};
  sockaddr_in udp_addr{};
  bool uploaded = false;
  bool servos_on = false;

  // Real-time state.
  MxtStats stats;
  std::uint32_t ccount = 0;
  bool awaiting = false;
  Clock::time_point last_send{};
  std::uint32_t consecutive_lost = 0;
  std::uint32_t consecutive_malformed = 0;
  std::uint64_t controller_cycle = 0;
  kinematics::Joints last_command = kinematics::Joints::Zero();
  kinematics::Joints measured = kinematics::Joints::Zero();
  std::chrono::nanoseconds cycle{};

  Impl(model::RobotDescription d, Mitsubishi6SLConfig c) : desc(std::move(d)), cfg(std::move(c)) {
    const double ms = cfg.cycle_ms > 0.0 ? cfg.cycle_ms : desc.controller_cycle_s * 1e3;
    cycle = std::chrono::nanoseconds(static_cast<long long>(std::llround(ms * 1e6)));
    if (!cfg.log) cfg.log = [](const std::string& line) { std::cerr << "aramis: " << line << std::endl; };
  }

  std::string who() const { return "robot " + cfg.name + " (" + cfg.host + ":" + std::to_string(cfg.tcp_port) + ")"; }

  // Discards bytes of replies that came after their request timed out.
  void drainTcp() const {
    char buf[512];
    while (::recv(tcp.get(), buf, sizeof buf, MSG_DONTWAIT) > 0) {
    }
  }

  // One request and its reply before `deadline`; nullopt on timeout, a closed link or an unparsable reply.
  std::optional<r3::Reply> exchange(const std::string& command, Clock::time_point deadline, std::string& why) {
    if (!tcp.valid()) {
      why = "data link not open";
      return std::nullopt;
    }
    drainTcp();
    const std::string req = r3::formatRequest({cfg.robot, cfg.slot, command});
    if (!net::sendAll(tcp.get(), req, deadline)) {
      why = errno == EPIPE || errno == ECONNRESET ? "controller closed the data link before " + command
                                                  : "sending " + command + " failed";
      return std::nullopt;
    }
    bool closed = false;
    const auto text = net::recvSome(tcp.get(), r3::kMaxMessage, deadline, closed);
    if (!text || closed) {
      why = closed ? "controller closed the data link during " + command
                   : "no reply to " + command + " within " + std::to_string(cfg.reply_timeout.count()) + " ms";
      if (closed) tcp.reset();
      return std::nullopt;
    }
    auto reply = r3::parseReply(*text);
    if (!reply) why = "malformed reply to " + command + ": '" + text->substr(0, 40) + "'";
    return reply;
  }

  // A request that must succeed: a timeout or QeR is a fault (safe state, LinkError).
  std::string request(const std::string& command) {
    std::string why;
    const auto reply = exchange(command, Clock::now() + cfg.reply_timeout, why);
    if (!reply) fault(why);
    if (!reply->ok()) fault("controller refused " + command + " (error " + reply->answer + ")");
    return reply->answer;
  }

  void sendPacket(mxt::Command command, const kinematics::Joints* joints) {
    mxt::Packet p;
    p.command = static_cast<std::uint16_t>(command);
    p.send_type = static_cast<std::uint16_t>(joints ? mxt::DataType::Joint : mxt::DataType::None);
    p.recv_type = static_cast<std::uint16_t>(mxt::DataType::Joint);
    if (joints) p.data = mxt::jointData(toWire(*joints));
    p.monitor[0].type = static_cast<std::uint16_t>(mxt::DataType::JointEncoder);
    p.monitor[1].type = static_cast<std::uint16_t>(mxt::DataType::JointFiltered);
    p.ccount = ccount;
    const auto bytes = mxt::encode(p);
    net::sendTo(udp.get(), bytes, udp_addr);
  }

  // The safe state within one reply timeout: END packet, servos off over the data link.
  bool toSafeState() noexcept {
    bool servo_off = false;
    try {
      if (state == LinkState::RealTime && udp.valid()) {
        ++ccount;
        sendPacket(mxt::Command::End, nullptr);
        ++stats.end_sent;
        stats.last_ccount = ccount;
      }
      const auto deadline = Clock::now() + cfg.reply_timeout;
      std::string why;
      if (!tcp.valid()) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (left.count() > 0) tcp = net::tcpConnect(tcp_addr, left);
      }
      const auto reply = exchange("SRVOFF", deadline, why);
      servo_off = reply && reply->ok();
    } catch (const std::exception&) {
      servo_off = false;
    }
    servos_on = false;
    return servo_off;
  }

  [[noreturn]] void fault(const std::string& cause) {
    const bool was_realtime = state == LinkState::RealTime;
    const bool off = toSafeState();
    std::ostringstream line;
    line << who() << " FAULT at controller cycle " << ccount << ": " << cause
         << "; safe state: " << (was_realtime ? "END sent, " : "")
         << (off ? "servos off" : "servos-off attempted, not confirmed");
    last_fault = line.str();
    state = LinkState::Fault;
    cfg.log(last_fault);
    throw LinkError(last_fault);
  }

  void requireState(LinkState wanted, const char* op) {
    if (state != wanted)
      throw LinkError(who() + ": " + op + " needs state " + toString(wanted) + ", link is " + toString(state));
  }

  void upload() {
    if (uploaded || !cfg.upload_program) return;
    request("NEW");
    request("LOAD=" + cfg.program);
    request("ECLR");
    std::string chunk;
    for (const std::string& line : cfg.program_lines) {
      std::string next = chunk;
      if (!next.empty()) next += r3::kLineSeparator;
      next += line;
      if (next.size() + 16 > r3::kMaxMessage && !chunk.empty()) {
        request("EMDAT" + chunk);
        chunk = line;
      } else {
        chunk = std::move(next);
      }
    }
    if (!chunk.empty()) request("EMDAT" + chunk);
    request("SAVE");
    uploaded = true;
  }

  std::uint8_t runStatus() {
    const std::string a = request("DSTATE");
    if (a.size() < 2) fault("DSTATE answer '" + a + "' has no run-status byte");
    char* end = nullptr;
    const std::string hex = a.substr(0, 2);
    const long v = std::strtol(hex.c_str(), &end, 16);
    if (end != hex.c_str() + 2) fault("DSTATE answer '" + a + "' has no run-status byte");
    return static_cast<std::uint8_t>(v);
  }

  // Drains every waiting datagram; returns true when the reply to the last packet came.
  bool receive() {
    bool got = false;
    std::array<std::uint8_t, 512> buf{};
    for (;;) {
      sockaddr_in from{};
      const long n = net::recvFrom(udp.get(), buf, from);
      if (n < 0) break;
      if (!net::sameEndpoint(from, udp_addr)) {
        ++stats.foreign;
        continue;
      }
      const auto size = static_cast<std::size_t>(n);
      const auto packet =
          size <= buf.size() ? mxt::decode(std::span<const std::uint8_t>(buf.data(), size)) : std::nullopt;
      const bool command_ok = packet && (packet->command == 0 || packet->command == 1 || packet->command == 255);
      if (!command_ok) {
        ++stats.malformed;
        if (++consecutive_malformed >= cfg.max_malformed)
          fault(std::to_string(consecutive_malformed) + " malformed datagrams in a row from the controller");
        continue;
      }
      consecutive_malformed = 0;
      if (!awaiting || packet->ccount != ccount) {
        ++stats.stale;
        continue;
      }
      awaiting = false;
      got = true;
      ++stats.replies;
      stats.idle += packet->tcount;
      consecutive_lost = 0;
      if (packet->monitor[0].type == static_cast<std::uint16_t>(mxt::DataType::JointEncoder))
        measured = fromWire(mxt::jointsOf(packet->monitor[0].data));
      else if (packet->recv_type == static_cast<std::uint16_t>(mxt::DataType::Joint))
        measured = fromWire(mxt::jointsOf(packet->data));
      controller_cycle = packet->ccount;
    }
    return got;
  }

  void checkCommand(const kinematics::Joints& q) {
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      if (!std::isfinite(q[j])) fault("command of " + desc.joint_names[j] + " is not a finite number");
      const kinematics::JointLimits& lim = desc.chain.limits(j);
      if (!lim.contains(q[j])) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "joint limit: %s command %.3f deg outside [%.1f, %.1f] deg",
                      desc.joint_names[j].c_str(), kinematics::rad2deg(q[j]), kinematics::rad2deg(lim.min_rad),
                      kinematics::rad2deg(lim.max_rad));
        fault(buf);
      }
      const double cycle_s = std::chrono::duration<double>(cycle).count();
      const double speed = std::abs(q[j] - last_command[j]) / cycle_s;
      if (speed > lim.max_speed_rad_s * (1.0 + cfg.speed_tolerance)) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "speed limit: %s step %.4f deg in one %.2f ms cycle = %.1f deg/s > %.1f deg/s",
                      desc.joint_names[j].c_str(), kinematics::rad2deg(q[j] - last_command[j]), cycle_s * 1e3,
                      kinematics::rad2deg(speed), kinematics::rad2deg(lim.max_speed_rad_s));
        fault(buf);
      }
    }
  }

  CycleResult tick(const kinematics::Joints& command) {
    requireState(LinkState::RealTime, "tick");
    const auto now = Clock::now();
    receive();
    const auto lost_after = std::chrono::duration_cast<Clock::duration>(cycle * cfg.lost_after_cycles);
    if (awaiting && now - last_send > lost_after) {
      awaiting = false;
      ++stats.lost;
      if (++consecutive_lost >= cfg.max_consecutive_lost)
        fault("controller stopped answering: " + std::to_string(consecutive_lost) + " consecutive replies lost");
    }
    CycleResult r;
    r.reply = stats.replies > 0 && !awaiting;
    if (!awaiting) {
      checkCommand(command);
      if (now - last_send > cycle * 3 / 2) ++stats.late;
      ++ccount;
      sendPacket(mxt::Command::Move, &command);
      ++stats.sent;
      stats.last_ccount = ccount;
      last_command = command;
      last_send = now;
      awaiting = true;
      r.sent = true;
    }
    r.measured = measured;
    r.controller_cycle = controller_cycle;
    r.lost = static_cast<std::uint32_t>(stats.lost);
    r.late = static_cast<std::uint32_t>(stats.late);
    r.idle = stats.idle;
    return r;
  }

  void startRealTime() {
    requireState(LinkState::Connected, "startRealTime");
    upload();
    request("CNTLON");
    request("SLOTINIT");
    request("RUN" + cfg.program + ";1");
    request("CNTLOFF");
    stats = MxtStats{};
    consecutive_lost = consecutive_malformed = 0;
    ccount = 0;
    // Stale datagrams of an earlier session.
    receive();
    state = LinkState::RealTime;
    sendPacket(mxt::Command::Null, nullptr);
    awaiting = true;
    last_send = Clock::now();
    // The first packet is resent (still CCount 0) every controller cycle until the controller answers.
    const auto deadline = last_send + cfg.realtime_timeout;
    auto resend = last_send + cycle;
    while (awaiting) {
      const bool readable = waitReadable(udp.get(), std::min(deadline, resend));
      if (readable) receive();
      if (!awaiting) break;
      if (Clock::now() >= deadline)
        fault("no MXT reply to the first packet within " + std::to_string(cfg.realtime_timeout.count()) +
              " ms (is the Mxt program running?)");
      if (Clock::now() >= resend) {
        sendPacket(mxt::Command::Null, nullptr);
        resend += cycle;
      }
    }
    last_command = measured;
  }

  void stopRealTime() noexcept {
    if (state != LinkState::RealTime) return;
    try {
      ++ccount;
      sendPacket(mxt::Command::End, nullptr);
      ++stats.end_sent;
      stats.last_ccount = ccount;
      // The controller confirms END with one last reply; wait for it at most as long as for any reply.
      awaiting = true;
      const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(cycle * cfg.lost_after_cycles);
      while (awaiting && waitReadable(udp.get(), deadline)) receive();
    } catch (...) {
    }
    awaiting = false;
    state = LinkState::Connected;
  }
};

Mitsubishi6SL::Mitsubishi6SL(model::RobotDescription description, Mitsubishi6SLConfig config)
    : impl_(std::make_unique<Impl>(std::move(description), std::move(config))) {}

Mitsubishi6SL::~Mitsubishi6SL() { disconnect(); }

const model::RobotDescription& Mitsubishi6SL::description() const { return impl_->desc; }
LinkState Mitsubishi6SL::state() const { return impl_->state; }
std::string Mitsubishi6SL::lastFault() const { return impl_->last_fault; }
const MxtStats& Mitsubishi6SL::stats() const { return impl_->stats; }
std::chrono::nanoseconds Mitsubishi6SL::controllerCycle() const { return impl_->cycle; }

void Mitsubishi6SL::connect() {
  Impl& m = *impl_;
  if (m.state == LinkState::Connected || m.state == LinkState::RealTime) return;
  try {
    m.tcp_addr = net::resolve(m.cfg.host, m.cfg.tcp_port);
    m.udp_addr = net::resolve(m.cfg.host, m.cfg.udp_port);
    m.tcp = net::tcpConnect(m.tcp_addr, m.cfg.connect_timeout);
    m.udp = net::udpBind(net::resolve("0.0.0.0", 0));
  } catch (const std::exception& e) {
    m.tcp.reset();
    m.state = LinkState::Disconnected;
    m.last_fault = m.who() + ": cannot open the link: " + e.what();
    m.cfg.log(m.last_fault);
    throw LinkError(m.last_fault);
  }
  m.uploaded = false;
  m.state = LinkState::Connected;
  m.request("OPEN=" + m.cfg.client);
}

void Mitsubishi6SL::disconnect() noexcept {
  Impl& m = *impl_;
  if (m.state == LinkState::Disconnected) return;
  stopRealTime();
  if (m.state == LinkState::Connected && m.tcp.valid()) {
    std::string why;
    const auto deadline = net::Clock::now() + m.cfg.reply_timeout;
    try {
      if (m.servos_on) m.exchange("SRVOFF", deadline, why);
      m.exchange("CLOSE", deadline, why);
    } catch (...) {
    }
  }
  m.tcp.reset();
  m.udp.reset();
  m.servos_on = false;
  m.state = LinkState::Disconnected;
}

void Mitsubishi6SL::servosOn() {
  Impl& m = *impl_;
  m.requireState(LinkState::Connected, "servosOn");
  m.upload();
  m.request("CNTLON");
  m.request("SRVON");
  m.request("CNTLOFF");
  const auto deadline = net::Clock::now() + m.cfg.servo_on_timeout;
  while ((m.runStatus() & kServoOnBit) == 0) {
    if (net::Clock::now() > deadline)
      m.fault("servos not on " + std::to_string(m.cfg.servo_on_timeout.count()) + " ms after SRVON");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  m.servos_on = true;
}

void Mitsubishi6SL::servosOff() {
  Impl& m = *impl_;
  if (m.state == LinkState::RealTime) stopRealTime();
  m.requireState(LinkState::Connected, "servosOff");
  m.request("SRVOFF");
  m.servos_on = false;
}

bool Mitsubishi6SL::servosAreOn() {
  Impl& m = *impl_;
  if (m.state != LinkState::Connected) return m.state == LinkState::RealTime && m.servos_on;
  m.servos_on = (m.runStatus() & kServoOnBit) != 0;
  return m.servos_on;
}

kinematics::Joints Mitsubishi6SL::readJoints() {
  Impl& m = *impl_;
  if (m.state == LinkState::RealTime) return m.measured;
  m.requireState(LinkState::Connected, "readJoints");
  const std::string a = m.request("JPOSF");
  const auto q = parseJposf(a);
  if (!q) m.fault("JPOSF answer '" + a.substr(0, 60) + "' does not hold six joints");
  return *q;
}

void Mitsubishi6SL::startRealTime() { impl_->startRealTime(); }
CycleResult Mitsubishi6SL::tick(const kinematics::Joints& command) { return impl_->tick(command); }

// tick() increments CCount once per MOVE packet, and sends one packet per controller cycle (docs/protocols/melfa.md
// "What the link does"), so the next packet's CCount numbers the controller cycle it will be used in. A cycle
// without a packet (a reply counted lost) is not counted: the trajectory then resumes where it was, one cycle later.
std::uint64_t Mitsubishi6SL::commandCycle() {
  impl_->requireState(LinkState::RealTime, "commandCycle");
  return static_cast<std::uint64_t>(impl_->ccount) + 1;
}
void Mitsubishi6SL::stopRealTime() noexcept { impl_->stopRealTime(); }

void Mitsubishi6SL::safeStop() noexcept {
  Impl& m = *impl_;
  if (m.state == LinkState::Disconnected) return;
  const bool was_realtime = m.state == LinkState::RealTime;
  const bool off = m.toSafeState();
  if (m.state != LinkState::Fault) m.state = LinkState::Connected;
  m.cfg.log(m.who() + " safe stop at controller cycle " + std::to_string(m.ccount) + ": " +
            (was_realtime ? "END sent, " : "") + (off ? "servos off" : "servos-off attempted, not confirmed"));
}

std::string Mitsubishi6SL::request(const std::string& command) {
  impl_->requireState(LinkState::Connected, "request");
  return impl_->request(command);
}

}  // namespace aramis::hal
