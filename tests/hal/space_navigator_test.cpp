// hal::SpaceNavigator against a fake spacenavd: a real AF_UNIX stream socket in a temp folder that speaks the wire
// format of docs/protocols/spacenav.md (32-byte events of eight native ints), written here from that document.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "aramis/hal/space_navigator.hpp"

namespace aramis::test {
namespace {

std::string spnavBytes(std::int32_t type, std::array<std::int32_t, 7> data) {
  const std::int32_t words[8] = {type, data[0], data[1], data[2], data[3], data[4], data[5], data[6]};
  return std::string(reinterpret_cast<const char*>(words), sizeof words);
}
std::string spnavMotion(std::array<std::int32_t, 6> v) {
  return spnavBytes(0, {v[0], v[1], v[2], v[3], v[4], v[5], 16});
}
std::string spnavButton(bool press, int button) { return spnavBytes(press ? 1 : 2, {button, 0, 0, 0, 0, 0, 0}); }

// The daemon's side: listens on <temp>/spnav.sock, accepts one client at a time, writes raw bytes.
class FakeSpacenavd {
 public:
  FakeSpacenavd() {
    static int counter = 0;
    dir_ = std::filesystem::temp_directory_path() /
           ("aramis_spnav_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(dir_);
    listen_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::string p = path();
    std::memcpy(addr.sun_path, p.c_str(), p.size() + 1);
    if (::bind(listen_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listen_, 4) != 0)
      ADD_FAILURE() << "cannot listen on " << p;
  }
  ~FakeSpacenavd() {
    hangUp();
    ::close(listen_);
    std::filesystem::remove_all(dir_);
  }
  FakeSpacenavd(const FakeSpacenavd&) = delete;
  FakeSpacenavd& operator=(const FakeSpacenavd&) = delete;

  std::string path() const { return (dir_ / "spnav.sock").string(); }
  // After the client connected (a Unix connect completes in the backlog): take it.
  void accept() { client_ = ::accept(listen_, nullptr, nullptr); }
  void send(const std::string& bytes) const {
    ASSERT_EQ(::write(client_, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  void hangUp() {
    if (client_ >= 0) ::close(client_);
    client_ = -1;
  }

 private:
  std::filesystem::path dir_;
  int listen_ = -1;
  int client_ = -1;
};

hal::SpaceNavigatorConfig spnavConfigFor(const FakeSpacenavd& d) {
  hal::SpaceNavigatorConfig c;
  c.socket_path = d.path();
  return c;
}

TEST(SpaceNavigator, WithoutADaemonOpenSaysWhyAndNothingThrows) {
  const std::string missing =
      (std::filesystem::temp_directory_path() / ("aramis_no_spnav_" + std::to_string(::getpid()) + ".sock")).string();
  hal::SpaceNavigatorConfig c;
  c.socket_path = missing;
  hal::SpaceNavigator nav(c);
  EXPECT_FALSE(nav.open());
  EXPECT_FALSE(nav.connected());
  EXPECT_NE(nav.fault().find(missing), std::string::npos) << nav.fault();
  EXPECT_NE(nav.fault().find("is spacenavd running?"), std::string::npos) << nav.fault();
  hal::HandStylus hand;
  EXPECT_EQ(nav.poll(hand, 0.05), 0);
  EXPECT_TRUE(hand.sample().pose.isApprox(kinematics::Transform::Identity()));
  EXPECT_EQ(hal::SpaceNavigatorConfig{}.socket_path, "/var/run/spnav.sock");
}

TEST(SpaceNavigator, ADeflectionMovesTheStylusAtTheDocumentedSpeedUntilThePuckIsLetGo) {
  FakeSpacenavd daemon;
  hal::SpaceNavigator nav(spnavConfigFor(daemon));
  ASSERT_TRUE(nav.open()) << nav.fault();
  daemon.accept();
  hal::HandStylus hand;
  daemon.send(spnavMotion({100, 0, -50, 0, 0, 0}));
  EXPECT_EQ(nav.poll(hand, 0.05), 1);
  // device x (right) -> -y_P, device z (away) -> x_P; 0.2 mm/s per unit for 0.05 s.
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(-0.5, -1.0, 0.0), 1e-12))
      << hand.sample().pose.translation().transpose();
  EXPECT_EQ(nav.poll(hand, 0.05), 0) << "no new event";
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(-1.0, -2.0, 0.0), 1e-12))
      << "the deflection holds";
  daemon.send(spnavMotion({0, 0, 0, 0, 0, 0}));
  nav.poll(hand, 0.05);
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(-1.0, -2.0, 0.0), 1e-12))
      << "let go: it stops";
  daemon.send(spnavMotion({15, -15, 15, 0, 0, 0}));
  nav.poll(hand, 0.05);
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(-1.0, -2.0, 0.0), 1e-12))
      << "in the dead band";
  daemon.send(spnavMotion({0, 200, 0, 0, 0, 0}));
  nav.poll(hand, 5.0);
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(-1.0, -2.0, 4.0), 1e-12))
      << "a long pause counts as 0.1 s";
}

TEST(SpaceNavigator, ARotationTurnsTheStylusAboutTheMappedAxisOfP) {
  FakeSpacenavd daemon;
  hal::SpaceNavigator nav(spnavConfigFor(daemon));
  ASSERT_TRUE(nav.open()) << nav.fault();
  daemon.accept();
  hal::HandStylus hand;
  daemon.send(spnavMotion({0, 0, 0, 0, 250, 0}));  // about the device's y (up) = z_P
  nav.poll(hand, 0.1);
  const Eigen::AngleAxisd turned(hand.sample().pose.linear());
  EXPECT_NEAR(turned.angle(), 250 * 0.002 * 0.1, 1e-12);
  EXPECT_TRUE(turned.axis().isApprox(kinematics::Vector3::UnitZ(), 1e-9)) << turned.axis().transpose();
  EXPECT_TRUE(hand.sample().pose.translation().isZero()) << "a pure rotation does not move the stylus";
}

TEST(SpaceNavigator, ButtonZeroIsTheStylusButtonOthersAreOnlyCounted) {
  FakeSpacenavd daemon;
  hal::SpaceNavigator nav(spnavConfigFor(daemon));
  ASSERT_TRUE(nav.open()) << nav.fault();
  daemon.accept();
  hal::HandStylus hand;
  daemon.send(spnavButton(true, 1));
  nav.poll(hand, 0.01);
  EXPECT_TRUE(nav.button(1));
  EXPECT_FALSE(hand.sample().button);
  daemon.send(spnavButton(true, 0));
  nav.poll(hand, 0.01);
  EXPECT_TRUE(hand.sample().button);
  daemon.send(spnavButton(false, 0) + spnavBytes(3, {0, 1, 2, 3, 4, 0, 0}) + spnavButton(false, 1));
  EXPECT_EQ(nav.poll(hand, 0.01), 3) << "every pending event in one poll";
  EXPECT_FALSE(hand.sample().button);
  EXPECT_FALSE(nav.button(1));
  EXPECT_EQ(nav.skipped(), 1U) << "a device event (protocol 1 only) is skipped";
}

TEST(SpaceNavigator, AnEventSplitAcrossReadsIsTakenWhenItsRestArrives) {
  FakeSpacenavd daemon;
  hal::SpaceNavigator nav(spnavConfigFor(daemon));
  ASSERT_TRUE(nav.open()) << nav.fault();
  daemon.accept();
  hal::HandStylus hand;
  const std::string motion = spnavMotion({0, 0, 300, 0, 0, 0});
  daemon.send(spnavButton(true, 0) + motion.substr(0, 13));
  EXPECT_EQ(nav.poll(hand, 0.01), 1);
  EXPECT_TRUE(hand.sample().button);
  EXPECT_TRUE(hand.sample().pose.translation().isZero()) << "half a motion event does nothing";
  daemon.send(motion.substr(13, 7));
  EXPECT_EQ(nav.poll(hand, 0.01), 0);
  daemon.send(motion.substr(20));
  EXPECT_EQ(nav.poll(hand, 0.01), 1);
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(kinematics::Vector3(300 * 0.2 * 0.01, 0.0, 0.0), 1e-12));
}

TEST(SpaceNavigator, ADisconnectMidStreamStopsTheStylusReleasesItsButtonAndAllowsAReconnect) {
  FakeSpacenavd daemon;
  hal::SpaceNavigator nav(spnavConfigFor(daemon));
  ASSERT_TRUE(nav.open()) << nav.fault();
  daemon.accept();
  hal::HandStylus hand;
  daemon.send(spnavMotion({100, 0, 0, 0, 0, 0}));
  nav.poll(hand, 0.01);
  daemon.send(spnavButton(true, 0) + spnavMotion({0, 0, 0, 0, 0, 0}).substr(0, 9));
  daemon.hangUp();
  const kinematics::Vector3 before = hand.sample().pose.translation();
  EXPECT_EQ(nav.poll(hand, 0.05), 1) << "the press before the cut is taken, the partial event dropped";
  EXPECT_FALSE(nav.connected());
  EXPECT_NE(nav.fault().find("closed the connection"), std::string::npos) << nav.fault();
  EXPECT_FALSE(hand.sample().button) << "a button this device pressed is released";
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(before, 1e-12)) << "no motion after the cut";
  EXPECT_EQ(nav.poll(hand, 0.05), 0);
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(before, 1e-12));
  ASSERT_TRUE(nav.open()) << nav.fault();
  daemon.accept();
  daemon.send(spnavMotion({0, 100, 0, 0, 0, 0}));
  EXPECT_EQ(nav.poll(hand, 0.01), 1);
  EXPECT_TRUE(hand.sample().pose.translation().isApprox(before + kinematics::Vector3(0.0, 0.0, 0.2), 1e-12));
}

}  // namespace
}  // namespace aramis::test
