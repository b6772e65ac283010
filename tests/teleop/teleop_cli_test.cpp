// aramis-cli teleop (docs/formats/console-script.md) on the real binary: a scripted console drives
// the instruments, the tips follow the scaled stylus (checked against the script
// and the thesis' mapping, independently of the session code), the stylus button
// closes the gripper, the emergency stop freezes everything, bad scripts are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/storage/store.hpp"
#include "cli_runner.hpp"

using aramis::test::cliStderr;
using aramis::test::runCli;
using Eigen::Vector3d;

namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("aramis_teleop_" + std::to_string(::getpid()) + "_" + name);
}

Vector3d stylus(double t) {
  return {15.0 * std::sin(1.3 * t), 8.0 * std::sin(0.7 * t), 10.0 * std::cos(0.9 * t) - 10.0};
}

// A 100 Hz script: phantom-right moves smoothly, its button pressed from t = 1 s; phantom-left rests.
void writeScript(const std::filesystem::path& file, double seconds, double estop_at = -1.0) {
  std::ofstream out(file);
  out << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-left,0,0,0,1,0,0,0,0\n";
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double t = i / 100.0;
    const Vector3d p = stylus(t);
    out << t << ",phantom-right," << p.x() << "," << p.y() << "," << p.z() << ",1,0,0,0," << (t >= 1.0 ? 1 : 0) << "\n";
    if (estop_at >= 0.0 && std::abs(t - estop_at) < 1e-9) out << t << ",pedal-estop,,,,,,,,1\n";
  }
}

}  // namespace

TEST(TeleopCli, TipsFollowTheScaledStylus) {
  const auto script = temp("follow.csv"), run = temp("follow_run.csv");
  writeScript(script, 6.0);
  const auto r = runCli("teleop --script " + script.string() + " --setup default --out " + run.string());
  ASSERT_EQ(r.code, 0) << cliStderr();
  EXPECT_NE(r.out.find("\"auto_connected\":true"), std::string::npos) << r.out;
  const aramis::io::Recording rec = aramis::io::readTrajectoryCsv(run);
  ASSERT_EQ(rec.tracks.size(), 4U);
  const auto& right = rec.tracks.at(1);
  // Thesis 3.3.3 mapping with the default program: tip displacement = 0.5 * R_P * stylus displacement,
  // R_P = [[0,0,-1],[0,1,0],[1,0,0]]; the script's pose holds between its rows (10 ms).
  // RUN.csv holds the tips of the robots' measured joints, read in the session cycle of time t; they show the
  // command of an earlier cycle, by the known transport delay: up to one robot-thread period (3 ms) until the
  // command leaves, one controller cycle (7.11 ms, models/robots/melfa6sl.json) until the controller takes it
  // and one more until its reply reports the joints reached. At steady state the tip at t is compared with the
  // stylus at t minus that delay (before, it was compared with the stylus at t, so the delay itself, 0.27 mm
  // p99 at the script's speed, used up half the 0.5 mm and a loaded machine the rest).
  const double transport_delay_s = 0.003 + 2.0 * 0.00711;
  Eigen::Matrix3d rp;
  rp << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  const Vector3d tip0 = right.front().position;
  std::vector<double> errors;
  for (const auto& s : right) {
    if (s.t < 0.5) continue;
    const Vector3d held = stylus(std::floor((s.t - transport_delay_s) * 100.0 + 1e-6) / 100.0);
    errors.push_back((s.position - (tip0 + 0.5 * rp * (held - stylus(0.0)))).norm());
    EXPECT_EQ(s.grip, s.t >= 1.0 ? 1.0 : 0.0) << s.t;
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() * 99 / 100], 0.5) << "p99 mm";
  const auto& left = rec.tracks.at(2);
  EXPECT_LT((left.back().position - left.front().position).norm(), 0.05) << "a resting stylus holds its instrument";
}

TEST(TeleopCli, EmergencyStopFreezesEveryInstrument) {
  const auto script = temp("estop.csv"), run = temp("estop_run.csv");
  writeScript(script, 3.0, 1.5);
  const auto r = runCli("teleop --script " + script.string() + " --setup default --out " + run.string());
  ASSERT_EQ(r.code, 0) << cliStderr();
  EXPECT_NE(r.out.find("\"estop_at\":1.5"), std::string::npos) << r.out;
  const aramis::io::Recording rec = aramis::io::readTrajectoryCsv(run);
  // Against the simulated robots: every robot halts within one controller cycle (7.11 ms) of the pedal;
  // from then on the measured tips do not move.
  for (const auto& [track, samples] : rec.tracks) {
    const aramis::io::TrajectorySample* frozen = nullptr;
    for (const auto& s : samples) {
      if (s.t < 1.5 + 0.0072) continue;
      if (!frozen) frozen = &s;
      ASSERT_EQ(s.position, frozen->position) << "track " << track << " t " << s.t;
    }
  }
}

TEST(TeleopCli, BadScriptsAreRefusedNamingTheLine) {
  const auto script = temp("bad.csv"), run = temp("bad_run.csv");
  std::ofstream(script)
      << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-right,0,0,0,1,0,0,0,0\n0.1,joystick,0,0,0,1,0,0,0,0\n";
  auto r = runCli("teleop --script " + script.string() + " --setup default --out " + run.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(cliStderr().find(":3: column 'device': 'joystick'"), std::string::npos) << cliStderr();
  EXPECT_FALSE(std::filesystem::exists(run));
  std::ofstream(script) << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-right,0,0,0,2,0,0,0,0\n";
  r = runCli("teleop --script " + script.string() + " --setup default --out " + run.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(cliStderr().find(":2: quaternion"), std::string::npos) << cliStderr();
  std::ofstream(script) << "t,device,x,y,z,qw,qx,qy,qz,button\n0,pedal-jump,,,,,,,,1\n";
  r = runCli("teleop --script " + script.string() + " --setup default --out " + run.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(cliStderr().find("pedal 'jump'"), std::string::npos) << cliStderr();
  EXPECT_FALSE(std::filesystem::exists(run));
}

TEST(TeleopCli, KinematicModelModeFollowsExactly) {
  const auto script = temp("model.csv"), run = temp("model_run.csv");
  writeScript(script, 2.0);
  const auto r = runCli("teleop --robots model --script " + script.string() + " --setup default --out " + run.string());
  ASSERT_EQ(r.code, 0) << cliStderr();
  const aramis::io::Recording rec = aramis::io::readTrajectoryCsv(run);
  Eigen::Matrix3d rp;
  rp << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  const auto& right = rec.tracks.at(1);
  double worst = 0.0;
  for (const auto& s : right) {
    if (s.t < 0.5) continue;
    const Vector3d held = stylus(std::floor(s.t * 100.0 + 1e-6) / 100.0);
    worst = std::max(worst, (s.position - (right.front().position + 0.5 * rp * (held - stylus(0.0)))).norm());
  }
  EXPECT_LT(worst, 0.05) << "without robots in the loop only the tremor canceller's residue remains (mm)";
}

long long summaryNumber(const std::string& out, const std::string& key) {
  const auto at = out.find("\"" + key + "\":");
  if (at == std::string::npos) return -1;
  return std::stoll(out.substr(at + key.size() + 3));
}

// With the simulated robots the recording comes from the unit's robot threads (ControlUnit::attachRecorder):
// every tick of every track, measured joints and the tip from them, the activity annotation; nothing lost.
TEST(TeleopCli, EveryRobotTickOfEveryTrackIsRecorded) {
  const auto script = temp("rec.csv"), run = temp("rec_run.csv"), db = temp("rec.db");
  std::filesystem::remove(db);
  writeScript(script, 2.0);
  {
    std::ofstream out(script, std::ios::app);
    out << "0,activity,,,,,,,,1\n1.0,activity,,,,,,,,3\n";
  }
  const auto r = runCli("teleop --script " + script.string() + " --setup default --out " + run.string() +
                        " --db sqlite:" + db.string() + " --name scripted-run");
  ASSERT_EQ(r.code, 0) << cliStderr();
  const long long generated = summaryNumber(r.out, "generated");
  EXPECT_EQ(summaryNumber(r.out, "lost"), 0) << r.out;
  EXPECT_EQ(summaryNumber(r.out, "stored"), generated) << r.out;
  const auto store = aramis::storage::openStore("sqlite:" + db.string());
  const auto sessions = store->listSessions();
  ASSERT_EQ(sessions.size(), 1U);
  EXPECT_EQ(sessions[0].name, "scripted-run");
  EXPECT_TRUE(sessions[0].ended.has_value());
  EXPECT_EQ(store->countSamples(sessions[0].id), generated) << "every generated sample is in the store";
  const aramis::io::Recording rec = aramis::io::readTrajectoryCsv(run);
  long long rows = 0;
  for (int track = 1; track <= 4; ++track) {
    const auto samples = store->loadSamples(sessions[0].id, track);
    rows += static_cast<long long>(samples.size());
    // The robot threads tick every 3 ms (7.11 ms controller): the 2 s script and the 2 s move-in at least.
    EXPECT_GT(samples.size(), 4.0 / 0.0036) << "track " << track;
    std::set<int> activities;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      ASSERT_EQ(samples[i].seq, static_cast<std::int64_t>(i)) << "track " << track << ": no gap in the sequence";
      ASSERT_TRUE(samples[i].has_joints);
      if (i > 0) {
        ASSERT_GE(samples[i].t, samples[i - 1].t);
      }
      activities.insert(samples[i].activity);
    }
    EXPECT_TRUE(activities.count(1) && activities.count(3)) << "track " << track << ": the activity is recorded";
    // The last sample is the robot at rest after the script: the tip RUN.csv ends with (both from measured joints).
    EXPECT_NEAR(samples.back().pose[0], rec.tracks.at(track).back().position.x(), 0.5) << "track " << track;
    // The grip the session commanded is recorded with the robot's samples: track 1's stylus button closes it from
    // t = 1 s of the script, so its recording starts open and ends as closed as RUN.csv ends.
    if (track == 1) {
      EXPECT_NEAR(samples.front().grip, rec.tracks.at(track).front().grip, 1e-6);
      EXPECT_NEAR(samples.back().grip, rec.tracks.at(track).back().grip, 1e-6);
      EXPECT_GT(rec.tracks.at(track).back().grip, rec.tracks.at(track).front().grip) << "the script closes it";
    }
  }
  EXPECT_EQ(rows, generated);
}

// The current-activity annotation (fig. 3.19): `activity` rows of the script (docs/formats/console-script.md, the
// number in `button`) are recorded with every sample, holding until the next activity row.
TEST(TeleopCli, ActivityAnnotationIsRecordedWithEverySample) {
  const auto script = temp("act.csv"), run = temp("act_run.csv"), db = temp("act.db");
  std::filesystem::remove(db);
  writeScript(script, 2.0);
  {
    std::ofstream out(script, std::ios::app);  // rows need not be in time order across devices
    out << "0,activity,,,,,,,,1\n0.75,activity,,,,,,,,3\n1.5,activity,,,,,,,,0\n";
  }
  const auto r = runCli("teleop --robots model --script " + script.string() + " --setup default --out " + run.string() +
                        " --db sqlite:" + db.string());
  ASSERT_EQ(r.code, 0) << cliStderr();
  const auto store = aramis::storage::openStore("sqlite:" + db.string());
  const auto sessions = store->listSessions();
  ASSERT_EQ(sessions.size(), 1U);
  for (int track = 1; track <= 4; ++track) {
    const auto samples = store->loadSamples(sessions[0].id, track);
    ASSERT_EQ(samples.size(), 2001U);
    for (const auto& s : samples) {
      const int expected = s.t < 0.75 - 1e-9 ? 1 : (s.t < 1.5 - 1e-9 ? 3 : 0);
      ASSERT_EQ(s.activity, expected) << "track " << track << " t " << s.t;
    }
  }
  // A code the program does not define, and a number that is no activity, are refused naming the line.
  std::ofstream(script) << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-right,0,0,0,1,0,0,0,0\n0,activity,,,,,,,,9\n";
  auto bad = runCli("teleop --robots model --script " + script.string() + " --setup default --out " + run.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(cliStderr().find("activity 9"), std::string::npos) << cliStderr();
  std::ofstream(script)
      << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-right,0,0,0,1,0,0,0,0\n0,activity,,,,,,,,1.5\n";
  bad = runCli("teleop --robots model --script " + script.string() + " --setup default --out " + run.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(cliStderr().find(":3: column 'button'"), std::string::npos) << cliStderr();
}

// --measure-forces: RUN.csv carries each instrument's measured force as format 1 has it (basis frame), the same
// force the store's samples hold (gauge frame, times the feedback gain): a constant simulated contact force of
// (1, 2, 3) N reaches RUN.csv with its magnitude once the feedback gain has faded in (250 ms), on the three
// instruments with gauges (simulators.instruments [1, 2, 3]) and not on the camera; without the flag RUN.csv
// has no force.
TEST(TeleopCli, MeasuredForcesReachRunCsvInTheBasisFrame) {
  const auto script = temp("force.csv"), run = temp("force_run.csv"), db = temp("force.db");
  std::filesystem::remove(db);
  writeScript(script, 1.5);
  const auto r = runCli("teleop --script " + script.string() + " --setup default --out " + run.string() +
                        " --measure-forces --force-profile constant:1,2,3 --db sqlite:" + db.string());
  ASSERT_EQ(r.code, 0) << cliStderr();
  const double magnitude = std::sqrt(1.0 + 4.0 + 9.0);
  const aramis::io::Recording rec = aramis::io::readTrajectoryCsv(run);
  const auto store = aramis::storage::openStore("sqlite:" + db.string());
  const auto session = store->listSessions().at(0).id;
  for (int track = 1; track <= 4; ++track) {
    const auto& rows = rec.tracks.at(track);
    const auto samples = store->loadSamples(session, track);
    ASSERT_FALSE(samples.empty());
    const auto& last = samples.back();
    const double stored =
        std::sqrt(last.force[0] * last.force[0] + last.force[1] * last.force[1] + last.force[2] * last.force[2]);
    const double written = rows.back().force.norm();
    if (track == 4) {
      EXPECT_EQ(written, 0.0) << "the camera has no gauge";
      continue;
    }
    EXPECT_NEAR(written, magnitude, 0.01) << "track " << track;  // the amplifier's 16-bit steps
    EXPECT_NEAR(written, stored, 0.01) << "track " << track << ": RUN.csv and the store agree";
    // The basis frame, not the gauge frame: the instruments stand at angles, so the components differ from (1,2,3).
    EXPECT_GT((rows.back().force - Eigen::Vector3d(1, 2, 3)).norm(), 0.1) << "track " << track;
  }
  const auto plain = runCli("teleop --script " + script.string() + " --setup default --out " + run.string());
  ASSERT_EQ(plain.code, 0) << cliStderr();
  for (const auto& [track, rows] : aramis::io::readTrajectoryCsv(run).tracks)
    for (const auto& s : rows) ASSERT_EQ(s.force.norm(), 0.0) << "track " << track;
}

// db export --session: a recorded session comes out in format 1 with every sample (forces included) and its
// annotations as comment lines; `db import` of that file stores the same rows, exported again equal to the digit.
TEST(TeleopCli, ARecordedSessionExportsInFormatOneAndReimportsEqual) {
  const auto script = temp("exp.csv"), run = temp("exp_run.csv"), db = temp("exp.db"), out = temp("exp_out.csv"),
             again = temp("exp_again.csv");
  std::filesystem::remove(db);
  writeScript(script, 1.0);
  {
    std::ofstream s(script, std::ios::app);
    s << "0,activity,,,,,,,,1\n0.5,activity,,,,,,,,3\n";
  }
  ASSERT_EQ(runCli("teleop --robots model --script " + script.string() + " --setup default --out " + run.string() +
                   " --db sqlite:" + db.string() + " --name exported")
                .code,
            0)
      << cliStderr();
  const auto store = aramis::storage::openStore("sqlite:" + db.string());
  const auto session = store->listSessions().at(0).id;
  const auto exported = runCli("db export --db sqlite:" + db.string() + " --session " + std::to_string(session) +
                               " --out " + out.string());
  ASSERT_EQ(exported.code, 0) << cliStderr();
  const aramis::io::Recording rec = aramis::io::readTrajectoryCsv(out);
  for (int track = 1; track <= 4; ++track) {
    const auto samples = store->loadSamples(session, track);
    const auto& rows = rec.tracks.at(track);
    ASSERT_EQ(rows.size(), samples.size()) << "track " << track;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].t, samples[i].t);
      ASSERT_EQ(rows[i].position.x(), samples[i].pose[0]);
      ASSERT_EQ(rows[i].position.z(), samples[i].pose[2]);
      ASSERT_EQ(rows[i].grip, samples[i].grip);
      ASSERT_EQ(rows[i].force.y(), samples[i].force[1]);
    }
  }
  // The annotations: the session line and every change of the activity (1, then 3 from 0.5 s) on each track.
  std::ifstream text(out);
  std::string line, comments;
  while (std::getline(text, line))
    if (!line.empty() && line[0] == '#') comments += line + "\n";
  EXPECT_NE(comments.find("# aramis session " + std::to_string(session) + ": {\"name\":\"exported\""),
            std::string::npos)
      << comments;
  for (int track = 1; track <= 4; ++track) {
    EXPECT_NE(comments.find("# activity track=" + std::to_string(track) + " t=0 value=1"), std::string::npos)
        << comments;
    EXPECT_NE(comments.find("# activity track=" + std::to_string(track) + " t=0.5 value=3"), std::string::npos)
        << comments;
  }
  // Re-imported and exported again: the same rows, to the digit.
  const auto imported = runCli("db import --db sqlite:" + db.string() + " " + out.string());
  ASSERT_EQ(imported.code, 0) << cliStderr();
  const auto trajectory = store->findTrajectory(out.stem().string());
  ASSERT_TRUE(trajectory.has_value());
  ASSERT_EQ(runCli("db export --db sqlite:" + db.string() + " --trajectory " + std::to_string(*trajectory) + " --out " +
                   again.string())
                .code,
            0)
      << cliStderr();
  const aramis::io::Recording back = aramis::io::readTrajectoryCsv(again);
  for (const auto& [track, rows] : rec.tracks) {
    ASSERT_EQ(back.tracks.at(track).size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(back.tracks.at(track)[i].t, rows[i].t);
      ASSERT_EQ(back.tracks.at(track)[i].position, rows[i].position);
      ASSERT_EQ(back.tracks.at(track)[i].force, rows[i].force);
    }
  }
  // A session that is not there, or both selectors: exit 2, nothing written.
  std::filesystem::remove(again);
  EXPECT_EQ(runCli("db export --db sqlite:" + db.string() + " --session 99 --out " + again.string()).code, 2);
  EXPECT_EQ(runCli("db export --db sqlite:" + db.string() + " --session 1 --trajectory 1 --out " + again.string()).code,
            2);
  EXPECT_FALSE(std::filesystem::exists(again));
}

// aramis-cli console: the live console on the set-up's devices (every robot simulated), connected when the
// instruments are in; the JSON reports the latency over driving cycles, the run holds the operating phase of every
// track (the simulated masters rest, so the driven tips rest where the move-in left them).
TEST(ConsoleCli, RunsTheLiveConsoleAndReportsItsLatency) {
  const auto run = temp("console_run.csv");
  const auto r = runCli("console --seconds 1 --robots sim --connect --out " + run.string());
  ASSERT_EQ(r.code, 0) << cliStderr();
  EXPECT_NE(r.out.find("\"final_phase\":\"operating\""), std::string::npos) << r.out;
  const auto at = r.out.find("\"latency_ms\":{");
  ASSERT_NE(at, std::string::npos) << r.out;
  const auto count = r.out.find("\"count\":", at);
  ASSERT_NE(count, std::string::npos);
  EXPECT_GT(std::stoll(r.out.substr(count + 8)), 100) << "latency measured over the driving cycles: " << r.out;
  const aramis::io::Recording rec = aramis::io::readTrajectoryCsv(run);
  ASSERT_EQ(rec.tracks.size(), 4U);
  for (const auto& [track, rows] : rec.tracks) {
    ASSERT_GT(rows.size(), 50U) << "track " << track << ": about 100 rows per second of operation";
    for (const auto& row : rows) ASSERT_LT((row.position - rows.front().position).norm(), 0.5) << "track " << track;
  }
  std::filesystem::remove(run);
}

TEST(ConsoleCli, BadArgumentsExit2) {
  EXPECT_EQ(runCli("console --seconds 0").code, 2);
  EXPECT_EQ(runCli("console --seconds 1 --robots maybe").code, 2);
  EXPECT_EQ(runCli("console --seconds 1 --program /nonexistent/program.json").code, 2);
  // --db: a store without demonstrations of the program's skill task, a program without a skill, a bad URL.
  const auto db = temp("console_empty.sqlite");
  std::filesystem::remove(db);
  const auto empty = runCli("console --seconds 1 --robots sim --db sqlite:" + db.string());
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(cliStderr().find("no demonstrations of task 'knot-tying'"), std::string::npos) << cliStderr();
  EXPECT_EQ(runCli("console --seconds 1 --program two-arms-camera-follow --db sqlite:" + db.string()).code, 2);
  EXPECT_NE(cliStderr().find("names no skill"), std::string::npos) << cliStderr();
  EXPECT_EQ(runCli("console --seconds 1 --db nosuchscheme:x").code, 2);
  std::filesystem::remove(db);
}
