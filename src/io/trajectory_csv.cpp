#include "aramis/io/trajectory_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "aramis/io/csv.hpp"

namespace aramis::io {

namespace {

enum Column : std::size_t { kT, kTrack, kX, kY, kZ, kQw, kQx, kQy, kQz, kGrip, kFx, kFy, kFz, kColumns };

int trackOf(double value, const std::string& where) {
  if (value != std::floor(value) || value < kMinTrack || value > kMaxTrack)
    throw CsvError(where + "column 'track': " + std::to_string(value) + " is not a track number 1..4");
  return static_cast<int>(value);
}

Eigen::Quaterniond unitQuaternion(const std::vector<double>& v, const std::string& where) {
  const Eigen::Quaterniond q(v[kQw], v[kQx], v[kQy], v[kQz]);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kUnitQuaternionTolerance)
    throw CsvError(where + "quaternion (qw,qx,qy,qz) has norm " + std::to_string(norm) +
                   ", not a unit quaternion (tolerance 1e-3)");
  return q.normalized();
}

double gripOf(double value, const std::string& where) {
  if (value < 0.0 || value > 1.0)
    throw CsvError(where + "column 'grip': " + std::to_string(value) + " is outside 0 (open) .. 1 (closed)");
  return value;
}

bool writeRow(std::FILE* out, int track, const TrajectorySample& s) {
  const Eigen::Quaterniond& q = s.orientation;
  std::string line;
  appendNumber(line, s.t);
  line += "," + std::to_string(track);
  for (const double v : {s.position.x(), s.position.y(), s.position.z(), q.w(), q.x(), q.y(), q.z(), s.grip,
                         s.force.x(), s.force.y(), s.force.z()}) {
    line += ',';
    appendNumber(line, v);
  }
  line += '\n';
  return std::fputs(line.c_str(), out) >= 0;
}

}  // namespace

std::size_t Recording::rowCount() const {
  std::size_t n = 0;
  for (const auto& [track, samples] : tracks) n += samples.size();
  return n;
}

const std::vector<std::string>& trajectoryHeader() {
  static const std::vector<std::string> header = {"t",  "track", "x",    "y",  "z",  "qw", "qx",
                                                  "qy", "qz",    "grip", "fx", "fy", "fz"};
  return header;
}

void appendTrajectoryRow(Recording& into, const std::vector<double>& v, const std::string& where) {
  if (v.size() != kColumns)
    throw CsvError(where + "expected " + std::to_string(kColumns) + " columns, found " + std::to_string(v.size()));
  const int track = trackOf(v[kTrack], where);
  TrajectorySample s;
  s.t = v[kT];
  s.position = Eigen::Vector3d(v[kX], v[kY], v[kZ]);
  s.orientation = unitQuaternion(v, where);
  s.grip = gripOf(v[kGrip], where);
  s.force = Eigen::Vector3d(v[kFx], v[kFy], v[kFz]);
  std::vector<TrajectorySample>& samples = into.tracks[track];
  if (!samples.empty() && !(s.t > samples.back().t))
    throw CsvError(where + "time " + formatNumber(s.t) + " of track " + std::to_string(track) +
                   " does not increase (previous " + formatNumber(samples.back().t) + ")");
  samples.push_back(s);
}

Recording readTrajectoryCsv(const std::filesystem::path& file) {
  Recording recording;
  const std::string name = file.string();
  forEachNumericCsvRow(file, trajectoryHeader(), [&](const CsvRow& row) {
    appendTrajectoryRow(recording, row.values, name + ":" + std::to_string(row.line) + ": ");
  });
  return recording;
}

std::vector<TrajectoryRow> sortedRows(const Recording& recording) {
  std::vector<TrajectoryRow> rows;
  rows.reserve(recording.rowCount());
  for (const auto& [track, samples] : recording.tracks)
    for (const TrajectorySample& s : samples) rows.push_back({track, &s});
  std::stable_sort(rows.begin(), rows.end(), [](const TrajectoryRow& a, const TrajectoryRow& b) {
    return a.sample->t < b.sample->t || (a.sample->t == b.sample->t && a.track < b.track);
  });
  return rows;
}

bool writeTrajectoryCsv(std::FILE* out, const Recording& recording) {
  const std::vector<std::string>& header = trajectoryHeader();
  for (std::size_t i = 0; i < header.size(); ++i)
    if (std::fprintf(out, "%s%s", i ? "," : "", header[i].c_str()) < 0) return false;
  if (std::fputc('\n', out) == EOF) return false;
  for (const TrajectoryRow& row : sortedRows(recording))
    if (!writeRow(out, row.track, *row.sample)) return false;
  return true;
}

void writeTrajectoryCsv(const std::filesystem::path& file, const Recording& recording) {
  AtomicFile out(file);
  if (!writeTrajectoryCsv(out.handle(), recording)) throw std::runtime_error(file.string() + ": write failed");
  out.commit();
}

}  // namespace aramis::io
