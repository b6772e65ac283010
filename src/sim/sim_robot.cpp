#include "aramis/sim/sim_robot.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "../hal/net.hpp"
#include "aramis/hal/melfa/mxt_packet.hpp"
#include "aramis/hal/melfa/r3_protocol.hpp"

namespace aramis::sim {

namespace {

using hal::net::Clock;
namespace mxt = hal::mxt;
namespace r3 = hal::r3;

constexpr std::uint8_t kRunning = 0x01;  // DSTATE run-status bits (0x20 of docs/protocols/melfa.md; the others assumed)
constexpr std::uint8_t kServoOn = 0x20;
constexpr std::uint8_t kErrorBit = 0x80;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

struct SimRobot::Impl {
  // A reply waiting for its (simulated) transport delay.
  struct Outgoing {
    Clock::time_point due;
    std::vector<std::uint8_t> bytes;
    bool foreign = false;
  };

  model::RobotDescription desc;
  SimRobotOptions opt;
  hal::UniqueFd listener, udp, foreign_udp;
  std::vector<hal::UniqueFd> clients;
  std::chrono::nanoseconds cycle{};
  std::mt19937_64 rng;

  // Controller state.
  bool operation_right = false;
  bool servo_requested = false;
  Clock::time_point servo_on_at{};
  int error = 0;
  std::string error_text;
  int override_pct = 100;
  struct Program {
    std::vector<std::string> lines;
  };
  std::vector<std::pair<std::string, Program>> programs;
  std::string editing;
  Program edit_buffer;
  std::string running;  // program name while running
  bool mxt_active = false;

  // Kinematic model: the commanded joints and the encoders one cycle behind.
  kinematics::Joints command;
  kinematics::Joints encoder;

  // Real-time channel.
  std::optional<mxt::Packet> pending;
  sockaddr_in pending_from{};
  std::uint64_t received = 0, dropped_fast = 0, processed = 0, cycles = 0;
  std::uint16_t tcount = 0;
  std::optional<Outgoing> held;  // reorder
  std::deque<Outgoing> outbox;
  std::optional<Clock::time_point> first_udp;

  Impl(model::RobotDescription d, SimRobotOptions o) : desc(std::move(d)), opt(std::move(o)), rng(opt.faults.seed) {
    const double ms = opt.cycle_ms > 0 ? opt.cycle_ms : desc.controller_cycle_s * 1e3;
    cycle = std::chrono::nanoseconds(static_cast<long long>(std::llround(ms * 1e6)));
    listener = hal::net::tcpListen(hal::net::resolve(opt.bind, opt.tcp_port));
    udp = hal::net::udpBind(hal::net::resolve(opt.bind, opt.udp_port));
    foreign_udp = hal::net::udpBind(hal::net::resolve(opt.bind, 0));
    command = opt.initial.value_or(desc.home);
    encoder = command;
    if (!desc.chain.withinLimits(command)) throw std::runtime_error("initial joints outside the joint limits");
  }

  void log(const std::string& line) const { std::cerr << "simrobot " << desc.name << ": " << line << std::endl; }

  bool chance(double pct) { return pct > 0 && std::uniform_real_distribution<double>(0, 100)(rng) < pct; }

  bool silent(Clock::time_point now) const {
    return opt.faults.silent_after_s >= 0 && first_udp &&
           now - *first_udp > std::chrono::duration<double>(opt.faults.silent_after_s);
  }

  bool servoOn(Clock::time_point now) const { return servo_requested && now >= servo_on_at; }

  void raise(int number, const std::string& text) {
    error = number;
    error_text = text;
    servo_requested = false;
    mxt_active = false;
    running.clear();
    log("error " + std::to_string(number) + ": " + text + "; servos off, program stopped");
  }

  Program* findProgram(const std::string& name) {
    for (auto& [n, p] : programs)
      if (n == name) return &p;
    return nullptr;
  }

  // Mxt mode of a program: the `Mxt 1,<mode>,<filter>` line, or -1.
  static int mxtMode(const Program& p) {
    for (const std::string& l : p.lines) {
      const std::string u = upper(l);
      const std::size_t at = u.find("MXT ");
      if (at == std::string::npos) continue;
      int ch = 0, mode = -1, filter = 0;
      if (std::sscanf(u.c_str() + at + 4, "%d,%d,%d", &ch, &mode, &filter) >= 2) return mode;
    }
    return -1;
  }

  // ---- R3 ----
  r3::Reply ok(std::string answer = {}) const {
    return {error ? r3::ReplyKind::OkErrorActive : r3::ReplyKind::Ok, std::move(answer)};
  }
  static r3::Reply refuse(int number) { return {r3::ReplyKind::Error, std::to_string(number)}; }

  r3::Reply handle(const std::string& cmd, Clock::time_point now) {
    if (auto a = r3::argumentsOf(cmd, "OPEN=")) return ok(desc.model);
    if (cmd == "CLOSE") {
      operation_right = false;
      return ok();
    }
    if (cmd == "CNTLON") {
      operation_right = true;
      return ok();
    }
    if (cmd == "CNTLOFF") {
      operation_right = false;
      return ok();
    }
    if (cmd == "SRVON") {
      if (!operation_right) return refuse(kErrorNeedsOperationRight);
      if (error) return refuse(kErrorActive);
      if (!servo_requested)
        servo_on_at = now + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double, std::milli>(opt.servo_on_delay_ms));
      servo_requested = true;
      return ok();
    }
    if (cmd == "SRVOFF") {
      servo_requested = false;
      mxt_active = false;
      running.clear();
      log("servos off (SRVOFF)");
      return ok();
    }
    if (cmd == "DSTATE") {
      const std::uint8_t status = static_cast<std::uint8_t>((servoOn(now) ? kServoOn : 0) |
                                                            (running.empty() ? 0 : kRunning) | (error ? kErrorBit : 0));
      char buf[64];
      std::snprintf(buf, sizeof buf, "%02X;%s;%d", status, running.c_str(), override_pct);
      return ok(buf);
    }
    if (cmd == "STATE") {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s;%d;%d;%d", running.c_str(), running.empty() ? 0 : 1, override_pct, error);
      return ok(buf);
    }
    if (cmd == "JPOSF") {
      std::string s;
      char buf[48];
      for (int j = 0; j < kinematics::kRobotDof; ++j) {
        std::snprintf(buf, sizeof buf, "%sJ%d;%.5f", j ? ";" : "", j + 1, kinematics::rad2deg(encoder[j]));
        s += buf;
      }
      return ok(s);
    }
    if (cmd == "PPOSF") {
      const kinematics::Transform t = desc.chain.forward(encoder);
      const kinematics::Vector3 abc = t.rotation().eulerAngles(2, 1, 0);  // C, B, A (R = Rz(C) Ry(B) Rx(A))
      char buf[200];
      std::snprintf(buf, sizeof buf, "X;%.3f;Y;%.3f;Z;%.3f;A;%.4f;B;%.4f;C;%.4f", t.translation().x(),
                    t.translation().y(), t.translation().z(), kinematics::rad2deg(abc[2]), kinematics::rad2deg(abc[1]),
                    kinematics::rad2deg(abc[0]));
      return ok(buf);
    }
    if (cmd == "ERROR") return ok(std::to_string(error));
    if (auto a = r3::argumentsOf(cmd, "ERRORMES")) return ok(error ? error_text : std::string("no error"));
    if (cmd == "RSTALRM") {
      if (error) log("error " + std::to_string(error) + " reset (RSTALRM)");
      error = 0;
      error_text.clear();
      return ok();
    }
    if (auto a = r3::argumentsOf(cmd, "OVRD=")) {
      const int v = std::atoi(std::string(*a).c_str());
      if (v < 1 || v > 100) return refuse(kErrorBadArgument);
      override_pct = v;
      return ok();
    }
    if (cmd == "SLOTINIT") {
      if (!operation_right) return refuse(kErrorNeedsOperationRight);
      running.clear();
      mxt_active = false;
      return ok();
    }
    if (cmd == "STOP") {
      running.clear();
      mxt_active = false;
      return ok();
    }
    if (auto a = r3::argumentsOf(cmd, "RUN")) {
      if (!operation_right) return refuse(kErrorNeedsOperationRight);
      if (error) return refuse(kErrorActive);
      if (!servoOn(now)) return refuse(kErrorServoOff);
      const std::string args(*a);
      const std::string name = args.substr(0, args.find(';'));
      const Program* p = findProgram(name);
      if (!p) return refuse(kErrorNoProgram);
      running = name;
      const int mode = mxtMode(*p);
      mxt_active = mode == 1;
      if (mode >= 0 && mode != 1) {
        raise(kErrorBadArgument,
              "program " + name + ": Mxt mode " + std::to_string(mode) + " is not simulated (joint mode 1 only)");
        return refuse(kErrorBadArgument);
      }
      log("program " + name + " running" + (mxt_active ? ", Mxt joint mode" : ""));
      tcount = 0;
      return ok();
    }
    if (cmd == "NEW") {
      editing.clear();
      edit_buffer = {};
      return ok();
    }
    if (auto a = r3::argumentsOf(cmd, "LOAD=")) {
      if (a->empty()) return refuse(kErrorBadArgument);
      editing = std::string(*a);
      const Program* p = findProgram(editing);
      edit_buffer = p ? *p : Program{};
      return ok();
    }
    if (cmd == "ECLR") {
      edit_buffer.lines.clear();
      return ok();
    }
    if (auto a = r3::argumentsOf(cmd, "EMDAT")) {
      if (editing.empty()) return refuse(kErrorNoProgram);
      std::string line;
      for (const char c : *a) {
        if (c == r3::kLineSeparator) {
          edit_buffer.lines.push_back(line);
          line.clear();
        } else {
          line += c;
        }
      }
      if (!line.empty()) edit_buffer.lines.push_back(line);
      return ok();
    }
    if (cmd == "SAVE") {
      if (editing.empty()) return refuse(kErrorNoProgram);
      if (Program* p = findProgram(editing))
        *p = edit_buffer;
      else
        programs.emplace_back(editing, edit_buffer);
      log("program " + editing + " saved (" + std::to_string(edit_buffer.lines.size()) + " lines)");
      return ok();
    }
    return refuse(kErrorUnknownCommand);
  }

  void serveClient(std::size_t i, Clock::time_point now) {
    bool closed = false;
    const auto text = hal::net::recvSome(clients[i].get(), r3::kMaxMessage, now, closed);
    if (closed || !text) {
      if (closed) clients[i].reset();
      return;
    }
    if (silent(now)) return;
    const auto req = r3::parseRequest(*text);
    const r3::Reply reply = req ? handle(req->command, now) : refuse(kErrorUnknownCommand);
    const std::string out = r3::formatReply(reply);
    hal::net::sendAll(clients[i].get(), out, now + std::chrono::milliseconds(100));
  }

  // ---- MXT ----
  void receiveUdp(Clock::time_point now) {
    std::array<std::uint8_t, 512> buf{};
    for (;;) {
      sockaddr_in from{};
      const long n = hal::net::recvFrom(udp.get(), buf, from);
      if (n < 0) return;
      if (!first_udp) first_udp = now;
      const auto size = static_cast<std::size_t>(n);
      const auto p = size <= buf.size() ? mxt::decode(std::span<const std::uint8_t>(buf.data(), size)) : std::nullopt;
      if (!p) continue;  // not an MXT packet: ignored, no reply
      ++received;
      if (p->command == static_cast<std::uint16_t>(mxt::Command::End))
        log("END packet received (CCount " + std::to_string(p->ccount) + ")");
      if (pending) ++dropped_fast;  // a second packet within one controller cycle: only the latest is used
      pending = p;
      pending_from = from;
    }
  }

  void fill(std::uint16_t type, mxt::Data& data) const {
    switch (static_cast<mxt::DataType>(type)) {
      case mxt::DataType::Joint:
      case mxt::DataType::JointFiltered: data = mxt::jointData(wire(command)); break;
      case mxt::DataType::JointEncoder: data = mxt::jointData(wire(encoder)); break;
      case mxt::DataType::Pose:
      case mxt::DataType::PoseFiltered:
      case mxt::DataType::PoseEncoder: {
        const kinematics::Transform t = desc.chain.forward(type == 7 ? encoder : command);
        const kinematics::Vector3 cba = t.rotation().eulerAngles(2, 1, 0);
        const mxt::JointValues v = {static_cast<float>(t.translation().x()),
                                    static_cast<float>(t.translation().y()),
                                    static_cast<float>(t.translation().z()),
                                    static_cast<float>(cba[2]),
                                    static_cast<float>(cba[1]),
                                    static_cast<float>(cba[0]),
                                    0.0F,
                                    0.0F};
        data = mxt::jointData(v);
        break;
      }
      default: data = {}; break;
    }
  }

  static mxt::JointValues wire(const kinematics::Joints& q) {
    mxt::JointValues v{};
    for (int i = 0; i < kinematics::kRobotDof; ++i) v[static_cast<std::size_t>(i)] = static_cast<float>(q[i]);
    return v;
  }

  // A MOVE: the joint and speed limits of the robot description; a violation is an error (servos off).
  bool accept(const mxt::Packet& p) {
    if (p.send_type != static_cast<std::uint16_t>(mxt::DataType::Joint)) {
      raise(kErrorBadPacket, "MOVE with SendType " + std::to_string(p.send_type) + " (joint mode expects 2)");
      return false;
    }
    const mxt::JointValues v = mxt::jointsOf(p.data);
    const double cycle_s = std::chrono::duration<double>(cycle).count();
    kinematics::Joints q;
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      q[j] = static_cast<double>(v[static_cast<std::size_t>(j)]);
      const kinematics::JointLimits& lim = desc.chain.limits(j);
      char buf[160];
      if (!std::isfinite(q[j]) || !lim.contains(q[j], 1e-6)) {
        std::snprintf(buf, sizeof buf, "joint limit: %s command %.3f deg (cycle %llu)", desc.joint_names[j].c_str(),
                      kinematics::rad2deg(q[j]), static_cast<unsigned long long>(cycles));
        raise(kErrorJointLimit, buf);
        return false;
      }
      const double speed = std::abs(q[j] - command[j]) / cycle_s;
      if (speed > lim.max_speed_rad_s * (1.0 + 1e-6) + 1e-3) {
        std::snprintf(buf, sizeof buf, "speed limit: %s at %.1f deg/s > %.1f deg/s (cycle %llu)",
                      desc.joint_names[j].c_str(), kinematics::rad2deg(speed), kinematics::rad2deg(lim.max_speed_rad_s),
                      static_cast<unsigned long long>(cycles));
        raise(kErrorSpeedLimit, buf);
        return false;
      }
    }
    command = q;
    return true;
  }

  void controllerCycle(Clock::time_point now) {
    ++cycles;
    encoder = command;  // the servo reaches last cycle's command (a one-cycle lag)
    if (!pending) {
      if (mxt_active && tcount < 0xFFFF) ++tcount;
      return;
    }
    const mxt::Packet in = *pending;
    pending.reset();
    if (!mxt_active) return;  // no Mxt program running: nothing answers
    ++processed;
    const auto cmd = static_cast<mxt::Command>(in.command);
    if (cmd == mxt::Command::Move && !accept(in)) return;
    if (cmd == mxt::Command::End) {
      log("Mxt mode ended by END (CCount " + std::to_string(in.ccount) + ")");
      mxt_active = false;
      running.clear();
    } else if (cmd != mxt::Command::Null && cmd != mxt::Command::Move) {
      raise(kErrorBadPacket, "unknown MXT command " + std::to_string(in.command));
      return;
    }
    mxt::Packet out;
    out.command = in.command;
    out.send_type = in.send_type;
    out.recv_type = in.recv_type;
    fill(in.recv_type, out.data);
    out.ccount = in.ccount;
    out.tcount = tcount;
    tcount = 0;
    for (std::size_t k = 0; k < mxt::kMonitorBlocks; ++k) {
      out.monitor[k].type = in.monitor[k].type;
      fill(in.monitor[k].type, out.monitor[k].data);
    }
    queueReply(mxt::encode(out), now);
  }

  void queueReply(const mxt::Bytes& bytes, Clock::time_point now) {
    const SimFaults& f = opt.faults;
    if (silent(now) || chance(f.drop_pct)) return;
    const auto due =
        now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(f.delay_ms));
    Outgoing o{due, std::vector<std::uint8_t>(bytes.begin(), bytes.end()), false};
    if (chance(f.garbage_pct)) {
      const std::size_t len = std::uniform_int_distribution<std::size_t>(1, 400)(rng);
      o.bytes.resize(len);
      for (auto& b : o.bytes) b = static_cast<std::uint8_t>(rng());
      if (len == mxt::kPacketSize) o.bytes[0] = 0x77;  // never a valid command code
    }
    if (chance(f.foreign_pct)) outbox.push_back({due, o.bytes, true});
    const bool dup = chance(f.duplicate_pct);
    if (held) {
      outbox.push_back(o);
      outbox.push_back(*held);
      held.reset();
    } else if (chance(f.reorder_pct)) {
      held = o;
    } else {
      outbox.push_back(o);
    }
    if (dup) outbox.push_back(o);
  }

  void flush(Clock::time_point now) {
    while (!outbox.empty() && outbox.front().due <= now) {
      const Outgoing& o = outbox.front();
      hal::net::sendTo(o.foreign ? foreign_udp.get() : udp.get(), o.bytes, pending_from);
      outbox.pop_front();
    }
  }

  void run(const std::atomic<bool>& stop) {
    auto next_cycle = Clock::now() + cycle;
    while (!stop.load(std::memory_order_relaxed)) {
      std::vector<pollfd> fds = {{listener.get(), POLLIN, 0}, {udp.get(), POLLIN, 0}};
      for (const auto& c : clients) fds.push_back({c.get(), POLLIN, 0});
      auto wake = next_cycle;
      if (!outbox.empty()) wake = std::min(wake, outbox.front().due);
      const auto wait_us = std::chrono::duration_cast<std::chrono::microseconds>(wake - Clock::now()).count();
      const int wait_ms = wait_us <= 0 ? 0 : static_cast<int>(std::min<long long>((wait_us + 999) / 1000, 50));
      ::poll(fds.data(), fds.size(), wait_ms);
      const auto now = Clock::now();
      if (fds[0].revents & POLLIN) {
        const int c = ::accept4(listener.get(), nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (c >= 0) clients.emplace_back(c);
      }
      receiveUdp(now);
      for (std::size_t i = 0; i + 2 < fds.size(); ++i)
        if (fds[i + 2].revents & (POLLIN | POLLHUP | POLLERR)) serveClient(i, now);
      std::erase_if(clients, [](const hal::UniqueFd& c) { return !c.valid(); });
      if (now >= next_cycle) {
        controllerCycle(now);
        next_cycle += cycle;
        if (next_cycle < now) next_cycle = now + cycle;  // fell behind (the process was descheduled)
      }
      flush(now);
    }
    log("stopped: " + std::to_string(received) + " packets received, " + std::to_string(processed) + " used, " +
        std::to_string(dropped_fast) + " dropped (faster than the cycle), " + std::to_string(cycles) + " cycles");
  }
};

SimRobot::SimRobot(model::RobotDescription robot, SimRobotOptions options)
    : impl_(std::make_unique<Impl>(std::move(robot), std::move(options))) {}
SimRobot::~SimRobot() = default;
std::uint16_t SimRobot::tcpPort() const { return hal::net::localPort(impl_->listener.get()); }
std::uint16_t SimRobot::udpPort() const { return hal::net::localPort(impl_->udp.get()); }
void SimRobot::run(const std::atomic<bool>& stop) { impl_->run(stop); }

}  // namespace aramis::sim
