// aramis-cli robot (docs/cli.md "robot") and rt-bench (docs/cli.md "rt-bench") on the real binaries.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {
namespace {

std::string ports(const Sim& sim) {
  return "--tcp " + std::to_string(sim.tcp()) + " --udp " + std::to_string(sim.udp());
}

TEST(CliRobot, StreamsASineAndReportsCycles) {
  Sim sim;
  const CliRun r = runCli("robot --model melfa6sl --host 127.0.0.1 " + ports(sim) +
                          " --motion sine --seconds 1.5 --max-lost 100 --reply-timeout-ms 3000");
  ASSERT_EQ(r.code, 0) << cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  // 1.5 s of 7.11 ms controller cycles: about 211 (fewer when replies are lost on a loaded machine, never more).
  const int cycles = j.at("cycles").get<int>();
  EXPECT_GT(cycles, 100);
  EXPECT_LT(cycles, 230);
  EXPECT_LE(j.at("lost").get<int>(), cycles / 10);
  EXPECT_GE(j.at("late").get<int>(), 0);
  EXPECT_GT(j.at("p99_period_ms").get<double>(), 5.0);
  const std::string log = sim.stopAndLog();
  EXPECT_NE(log.find("END packet received"), std::string::npos);
  EXPECT_NE(log.find("servos off (SRVOFF)"), std::string::npos);
}

TEST(CliRobot, SilentControllerEndsWithExit5AndServosOffAttempted) {
  Sim sim({"--silent-after", "0.5"});
  const CliRun r = runCli("robot --model melfa6sl --host 127.0.0.1 " + ports(sim) +
                          " --motion sine --seconds 10 --reply-timeout-ms 3000");
  EXPECT_EQ(r.code, 5) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j.at("cycles").get<int>(), 20);
  EXPECT_NE(j.at("error").get<std::string>().find("stopped answering"), std::string::npos);
  EXPECT_NE(cliStderr().find("servos-off attempted"), std::string::npos) << cliStderr();
}

TEST(CliRobot, BadArgumentsExit2) {
  EXPECT_EQ(runCli("robot --model kr6 --host 127.0.0.1 --tcp 1 --udp 2 --motion sine --seconds 1").code, 2);
  EXPECT_EQ(runCli("robot --host 127.0.0.1 --tcp 1 --udp 2 --motion square --seconds 1").code, 2);
  EXPECT_EQ(runCli("robot --host 127.0.0.1 --tcp 0 --udp 2 --motion sine --seconds 1").code, 2);
  EXPECT_EQ(runCli("robot --host 127.0.0.1 --tcp 1 --udp 2 --motion sine --seconds -1").code, 2);
  EXPECT_EQ(runCli("rt-bench --seconds 0").code, 2);
}

TEST(CliRtBench, RunsTheDefaultSimulatedSetUp) {
  const CliRun r = runCli("rt-bench --seconds 1.5 --max-lost 100 --reply-timeout-ms 3000");
  ASSERT_EQ(r.code, 0) << r.out << cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"robot_period_ms", "phantom_period_ms"})
    for (const char* p : {"p50", "p99", "max"}) EXPECT_TRUE(j.at(k).contains(p)) << k << "." << p;
  // Generous bounds around 3 ms and 1 ms (medians only; never the maximum).
  EXPECT_GT(j["robot_period_ms"]["p50"].get<double>(), 2.0);
  EXPECT_LT(j["robot_period_ms"]["p50"].get<double>(), 4.5);
  EXPECT_GT(j["phantom_period_ms"]["p50"].get<double>(), 0.5);
  EXPECT_LT(j["phantom_period_ms"]["p50"].get<double>(), 2.0);
  const std::string sched = j.at("sched").get<std::string>();
  EXPECT_TRUE(sched == "fifo" || sched == "other") << sched;
}

}  // namespace
}  // namespace aramis::test
