// aramis-simamp: a simulated strain-gauge amplifier set (docs/protocols/force.md). It
// listens on a Unix SOCK_SEQPACKET socket and sends each connected client raw struct
// can_frame records, one per packet, as a SocketCAN raw socket would deliver them:
// one measurement frame per instrument every 1/RATE s (docs/protocols/force.md), forces from a
// scripted profile.
//   aramis-simamp --seqpacket PATH [--rate 1220] [--instruments 1,2,3] [--profile sine:1,0.5]
//                 [--seconds S] [--stall-after S --stall-for S] [--bad-every N]
// --bad-every N adds, after every N measurement frames, one frame with a wrong DLC,
// one with an unknown ID and one record that is not a can_frame (fault tests).
// It prints {"seqpacket":PATH,...} on stdout once listening; SIGINT/SIGTERM end it.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aramis/hal/posix_io.hpp"
#include "aramis/io/command_line.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/sim/force_profile.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onStop(int /*signal*/) { g_stop.store(true); }

constexpr const char* kUsage =
    "usage: aramis-simamp --seqpacket PATH [--rate 1220] [--instruments 1,2,3] [--profile SPEC] [--seconds S]\n"
    "                     [--stall-after S --stall-for S] [--bad-every N]\n"
    "  SPEC: constant:FX,FY,FZ | sine:AMP,HZ | step:T,FX,FY,FZ (N, s; default sine:1,0.5)\n";

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "aramis-simamp: " << error << "\n" << kUsage;
  std::exit(2);
}

struct Options {
  std::string path;
  double rate = 1220.0;
  std::vector<int> instruments{1, 2, 3};
  std::string profile = "sine:1,0.5";
  double seconds = 0.0;  // 0: until a signal
  double stall_after = -1.0, stall_for = 0.0;
  long bad_every = 0;
};

std::vector<int> instrumentList(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    double k = 0.0;
    if (!aramis::io::parseFinite(item, k) || k < 1 || k > 4 || k != static_cast<double>(static_cast<int>(k)))
      usage("--instruments: 1..4 only, not '" + item + "'");
    out.push_back(static_cast<int>(k));
  }
  if (out.empty()) usage("--instruments: at least one");
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  try {
    const aramis::io::CommandLine cl(
        aramis::io::CommandLine::arguments(argc, argv),
        {"seqpacket", "rate", "instruments", "profile", "seconds", "stall-after", "stall-for", "bad-every"});
    if (cl.help()) {
      std::cout << kUsage;
      std::exit(0);
    }
    cl.noPositional();
    if (!cl.has("seqpacket")) usage("--seqpacket PATH is required");
    o.path = cl.require("seqpacket");
    o.rate = cl.atLeast("rate", o.rate, 1e-3);
    o.profile = cl.value("profile", o.profile);
    o.seconds = cl.atLeast("seconds", o.seconds, 0.0);
    o.stall_after = cl.atLeast("stall-after", o.stall_after, 0.0);
    o.stall_for = cl.atLeast("stall-for", o.stall_for, 0.0);
    o.bad_every = static_cast<long>(cl.atLeast("bad-every", 0.0, 1.0));
    if (const auto list = cl.get("instruments")) o.instruments = instrumentList(*list);
  } catch (const aramis::io::UsageError& e) {
    usage(e.what());
  }
  return o;
}

class Amplifier {
 public:
  Amplifier(const Options& o, aramis::sim::ForceProfile profile) : o_(o), profile_(std::move(profile)) {}

  // Sends every frame due at `elapsed` seconds to `client`; false when the client is gone.
  bool sendDue(int client, double elapsed) {
    const auto due = static_cast<long>(elapsed * o_.rate);
    for (; period_ < due; ++period_) {
      const double t = static_cast<double>(period_) / o_.rate;
      for (int k : o_.instruments) {
        aramis::hal::AmplifierChannelSet set;
        set.instrument = k;
        set.can_id = 0x600U + 0x10U * static_cast<std::uint32_t>(k);
        const can_frame f = aramis::sim::measurementFrame(set, profile_.at(t, k));
        if (!send(client, &f, sizeof f)) return false;
        ++sent_;
        if (o_.bad_every > 0 && sent_ % o_.bad_every == 0 && !sendBad(client, set)) return false;
      }
    }
    return true;
  }
  void skipTo(double elapsed) { period_ = static_cast<long>(elapsed * o_.rate); }
  long sent() const { return sent_; }
  long overruns() const { return overruns_; }

 private:
  bool sendBad(int client, const aramis::hal::AmplifierChannelSet& set) {
    can_frame wrong_dlc = aramis::sim::measurementFrame(set, {0, 0, 0});
    wrong_dlc.len = 6;
    can_frame unknown = aramis::sim::measurementFrame(set, {0, 0, 0});
    unknown.can_id = 0x7E0;
    const unsigned char short_record[5] = {1, 2, 3, 4, 5};
    return send(client, &wrong_dlc, sizeof wrong_dlc) && send(client, &unknown, sizeof unknown) &&
           send(client, short_record, sizeof short_record);
  }
  bool send(int client, const void* data, std::size_t size) {
    if (::send(client, data, size, MSG_DONTWAIT | MSG_NOSIGNAL) >= 0) return true;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      ++overruns_;  // the reader is behind: a CAN controller would lose the frame too
      return true;
    }
    return false;
  }
  const Options& o_;
  aramis::sim::ForceProfile profile_;
  long period_ = 0;
  long sent_ = 0;
  long overruns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  aramis::sim::ForceProfile profile;
  try {
    profile = aramis::sim::ForceProfile::parse(o.profile);
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
  std::signal(SIGINT, onStop);
  std::signal(SIGTERM, onStop);
  std::signal(SIGPIPE, SIG_IGN);

  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (o.path.size() >= sizeof addr.sun_path) usage("--seqpacket: path too long");
  std::memcpy(addr.sun_path, o.path.c_str(), o.path.size() + 1);
  ::unlink(o.path.c_str());
  aramis::hal::UniqueFd listener(::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0));
  if (!listener.valid() || ::bind(listener.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0 ||
      ::listen(listener.get(), 4) < 0) {
    std::cerr << "aramis-simamp: cannot listen on " << o.path << ": " << aramis::hal::errnoText(errno) << "\n";
    return 5;
  }
  std::cout << "{\"seqpacket\":\"" << o.path << "\",\"rate\":" << o.rate << ",\"profile\":\"" << o.profile << "\"}"
            << std::endl;

  Amplifier amp(o, profile);
  aramis::hal::UniqueFd client;
  const auto start = std::chrono::steady_clock::now();
  bool stalled = false;
  while (!g_stop.load()) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.seconds > 0 && elapsed >= o.seconds) break;
    if (!client.valid()) {
      if (aramis::hal::waitReadable(listener.get(), std::chrono::milliseconds(20))) {
        client.reset(::accept4(listener.get(), nullptr, nullptr, SOCK_CLOEXEC));
        amp.skipTo(elapsed);
        if (client.valid()) aramis::hal::logLine("aramis-simamp", "client connected");
      }
      continue;
    }
    const bool in_stall = o.stall_after >= 0 && elapsed >= o.stall_after && elapsed < o.stall_after + o.stall_for;
    if (in_stall != stalled) {
      aramis::hal::logLine("aramis-simamp", in_stall ? "stalling (scripted)" : "resuming after the scripted stall");
      stalled = in_stall;
    }
    if (in_stall) {
      amp.skipTo(elapsed);
    } else if (!amp.sendDue(client.get(), elapsed)) {
      aramis::hal::logLine("aramis-simamp", "client gone");
      client.reset();
      continue;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ::unlink(o.path.c_str());
  std::cout << "{\"sent\":" << amp.sent() << ",\"overruns\":" << amp.overruns() << "}" << std::endl;
  return 0;
}
