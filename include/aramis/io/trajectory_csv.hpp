#pragma once
// Trajectory / demonstration CSV, docs/formats/trajectory.md: all tracks of one recording in
// one file, header `t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz`. Reading is all or
// nothing: any malformed row throws CsvError naming the file, the line and the
// problem. Writing emits rows sorted by t, then track, with 9 significant digits.
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace aramis::io {

// Track numbers of docs/formats/trajectory.md.
enum TrackId : int { kTrackRight = 1, kTrackLeft = 2, kTrackAssistant = 3, kTrackCamera = 4 };
inline constexpr int kMinTrack = 1;
inline constexpr int kMaxTrack = 4;

// One row: the virtual instrument frame V of a track at time t.
struct TrajectorySample {
  double t = 0.0;                                                   // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // mm, basis frame 0
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // unit, x_V along the closed jaws
  double grip = 0.0;                                // 0 open, 1 closed (values in between: partly closed)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, basis frame 0
};

// A recording: per track, the samples in file order (strictly increasing t).
struct Recording {
  std::map<int, std::vector<TrajectorySample>> tracks;
  std::size_t rowCount() const;
  bool empty() const { return tracks.empty(); }
};

// The header line, without a newline.
const std::vector<std::string>& trajectoryHeader();

// Tolerance on |q| - 1 before a quaternion is an error (docs/formats/trajectory.md); accepted
// quaternions are normalized.
inline constexpr double kUnitQuaternionTolerance = 1e-3;

// Reads and validates a whole file. Throws CsvError.
Recording readTrajectoryCsv(const std::filesystem::path& file);

// Validates one parsed row (13 values) and appends it to `into`; `where` is the
// "file:line: " prefix of error messages. Throws CsvError. Used by the reader and
// by importers that build recordings from other sources.
void appendTrajectoryRow(Recording& into, const std::vector<double>& values, const std::string& where);

// Rows sorted by t, then track (ties keep file order), for writers and exporters.
struct TrajectoryRow {
  int track = 0;
  const TrajectorySample* sample = nullptr;
};
std::vector<TrajectoryRow> sortedRows(const Recording& recording);

// Writes atomically (FILE.tmp, then rename): a failure leaves no partial file.
// Throws std::runtime_error on an I/O failure.
void writeTrajectoryCsv(const std::filesystem::path& file, const Recording& recording);

// The same text on a stream-like FILE* (stdout, pipes); returns false on a write error.
bool writeTrajectoryCsv(std::FILE* out, const Recording& recording);

}  // namespace aramis::io
