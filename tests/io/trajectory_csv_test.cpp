// Format 1 (docs/formats/trajectory.md): random recordings survive a write/read round trip to
// 9 significant digits, rows come out sorted by t then track, and each kind of
// malformed input is refused with the file, the line and the problem.
#include "aramis/io/trajectory_csv.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "aramis/io/csv.hpp"
#include "recording_support.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::io;

namespace {

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("aramis_traj_" + std::to_string(::getpid()) + "_" + name);
}

void writeText(const std::filesystem::path& file, const std::string& text) { std::ofstream(file) << text; }

std::string errorOf(const std::string& body) {
  const std::filesystem::path file = tempFile("bad.csv");
  writeText(file, "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n" + body);
  try {
    readTrajectoryCsv(file);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TrajectoryCsv, RandomRecordingsRoundTripTo9Digits) {
  aramis::test::Random rnd(70);
  for (int round = 0; round < 20; ++round) {
    const Recording original = aramis::test::randomRecording(rnd, 50, 4, 0.001);
    const std::filesystem::path file = tempFile("rt.csv");
    writeTrajectoryCsv(file, original);
    const Recording back = readTrajectoryCsv(file);
    ASSERT_EQ(back.rowCount(), original.rowCount());
    for (const auto& [track, samples] : original.tracks) {
      const auto& got = back.tracks.at(track);
      ASSERT_EQ(got.size(), samples.size());
      for (std::size_t i = 0; i < samples.size(); ++i) {
        EXPECT_NEAR(got[i].t, samples[i].t, 1e-8 * std::max(1.0, std::abs(samples[i].t)));
        EXPECT_LT((got[i].position - samples[i].position).norm(), 1e-5);
        EXPECT_LT(got[i].orientation.angularDistance(samples[i].orientation), 1e-7);
        EXPECT_EQ(got[i].grip, samples[i].grip);
        EXPECT_LT((got[i].force - samples[i].force).norm(), 1e-7);
      }
    }
    std::filesystem::remove(file);
  }
}

TEST(TrajectoryCsv, WrittenRowsAreSortedByTimeThenTrack) {
  aramis::test::Random rnd(71);
  const Recording r = aramis::test::randomRecording(rnd, 200, 4, 0.001);
  const std::vector<TrajectoryRow> rows = sortedRows(r);
  ASSERT_EQ(rows.size(), r.rowCount());
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const bool ordered = rows[i - 1].sample->t < rows[i].sample->t ||
                         (rows[i - 1].sample->t == rows[i].sample->t && rows[i - 1].track <= rows[i].track);
    ASSERT_TRUE(ordered) << "row " << i;
  }
}

TEST(TrajectoryCsv, InterleavedTracksKeepFileOrderWithinATrack) {
  const std::filesystem::path file = tempFile("inter.csv");
  writeText(file,
            "# comment\nt,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n"
            "0.0,2,1,2,3,1,0,0,0,0,0,0,0\n0.0,1,4,5,6,1,0,0,0,1,0,0,0\n"
            "# another comment\n0.5,2,7,8,9,1,0,0,0,0,0,0,0\n");
  const Recording r = readTrajectoryCsv(file);
  ASSERT_EQ(r.tracks.size(), 2U);
  ASSERT_EQ(r.tracks.at(2).size(), 2U);
  EXPECT_EQ(r.tracks.at(2)[1].position.x(), 7.0);
  EXPECT_EQ(r.tracks.at(1)[0].grip, 1.0);
  std::filesystem::remove(file);
}

TEST(TrajectoryCsv, MalformedInputNamesLineAndProblem) {
  struct Case {
    std::string body, expect;
  };
  const std::vector<Case> cases = {
      {"0,1,0,0,0,1,0,0,0,0,0,0\n", ":2: expected 13 columns"},
      {"0,1,0,0,0,1,0,0,0,0,0,0,0,0\n", ":2: expected 13 columns"},
      {"0,1,0,abc,0,1,0,0,0,0,0,0,0\n", ":2: column 'y'"},
      {"0,1,0,nan,0,1,0,0,0,0,0,0,0\n", ":2: column 'y'"},
      {"0,1,0,0,inf,1,0,0,0,0,0,0,0\n", ":2: column 'z'"},
      {"0,1,0,0,0,1,0,0,0,0,0,0,0\n0,1,0,0,0,1,0,0,0,0,0,0,0\n", ":3: time 0"},
      {"1,1,0,0,0,1,0,0,0,0,0,0,0\n0.5,1,0,0,0,1,0,0,0,0,0,0,0\n", "does not increase"},
      {"0,1,0,0,0,1.01,0,0,0,0,0,0,0\n", ":2: quaternion"},
      {"0,5,0,0,0,1,0,0,0,0,0,0,0\n", "track number"},
      {"0,1.5,0,0,0,1,0,0,0,0,0,0,0\n", "track number"},
      {"0,1,0,0,0,1,0,0,0,2,0,0,0\n", "column 'grip'"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(c.body);
    EXPECT_NE(message.find(c.expect), std::string::npos) << "body: " << c.body << "message: " << message;
    EXPECT_NE(message.find("aramis_traj_"), std::string::npos) << "names the file: " << message;
  }
}

TEST(TrajectoryCsv, WrongHeaderAndMissingFileAreErrors) {
  const std::filesystem::path file = tempFile("hdr.csv");
  writeText(file, "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy\n");
  EXPECT_THROW(readTrajectoryCsv(file), CsvError);
  EXPECT_THROW(readTrajectoryCsv(tempFile("does_not_exist.csv")), CsvError);
  std::filesystem::remove(file);
}

TEST(TrajectoryCsv, NearlyUnitQuaternionIsNormalized) {
  const std::filesystem::path file = tempFile("norm.csv");
  writeText(file, "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n0,1,0,0,0,1.0005,0,0,0,0,0,0,0\n");
  const Recording r = readTrajectoryCsv(file);
  EXPECT_NEAR(r.tracks.at(1)[0].orientation.norm(), 1.0, 1e-15);
  std::filesystem::remove(file);
}
