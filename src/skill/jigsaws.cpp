#include "aramis/skill/jigsaws.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "aramis/io/csv.hpp"

namespace aramis::skill {

namespace {

// Tolerances of an imported pose: recorded rotations are orthonormal to about 1e-6 (5e-2 still reads as a noisy
// rotation), and a da Vinci tip stays within metres of its base (10 m: any bigger value is a broken row).
constexpr double kMaxRotationError = 5e-2;
constexpr double kMaxPositionM = 10.0;

constexpr std::size_t kColumns = 76;
constexpr std::size_t kSlaveLeft = 38;   // SLAVE_LEFT_POS_X (0-based)
constexpr std::size_t kSlaveRight = 57;  // SLAVE_RIGHT_POS_X
constexpr std::size_t kGripOffset = 18;  // ..._GRIPPER_ANGLE relative to POS_X

// The row is numbers only; a first line of column names is accepted and checked.
bool isHeader(const std::vector<std::string>& cells) {
  return !cells.empty() && cells[0].find("MASTER_LEFT_POS_X") != std::string::npos;
}

struct Row {
  std::vector<double> v;
  std::string where;  // "FILE:LINE: "
};

std::vector<Row> readRows(const std::filesystem::path& file) {
  std::ifstream in = io::openTextInput(file);
  std::vector<Row> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = io::splitCsvLine(line);
    const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
    if (rows.empty() && isHeader(cells)) {
      if (cells.size() != kColumns)
        throw io::CsvError(where + "header has " + std::to_string(cells.size()) + " columns, JIGSAWS has 76");
      if (cells[kSlaveRight].find("SLAVE_RIGHT_POS_X") == std::string::npos)
        throw io::CsvError(where + "column 58 is '" + cells[kSlaveRight] + "', expected SLAVE_RIGHT_POS_X");
      continue;
    }
    if (cells.size() != kColumns)
      throw io::CsvError(where + std::to_string(cells.size()) + " columns, JIGSAWS kinematics rows have 76");
    Row row{std::vector<double>(kColumns), where};
    for (std::size_t i = 0; i < kColumns; ++i)
      if (!io::parseFinite(cells[i], row.v[i]))
        throw io::CsvError(where + "column " + std::to_string(i + 1) + ": '" + cells[i] + "' is not a finite number");
    rows.push_back(std::move(row));
  }
  io::throwIfReadFailed(in, file);
  if (rows.empty()) throw io::CsvError(file.string() + ": no kinematics rows");
  return rows;
}

void checkOptions(const std::filesystem::path& file, const JigsawsOptions& o) {
  if (!(o.rate_hz > 0)) throw io::CsvError(file.string() + ": rate must be positive");
  if (!(o.grip_close_fraction > 0.0 && o.grip_close_fraction <= o.grip_open_fraction && o.grip_open_fraction < 1.0))
    throw io::CsvError(file.string() + ": grip fractions must satisfy 0 < close (" +
                       std::to_string(o.grip_close_fraction) + ") <= open (" + std::to_string(o.grip_open_fraction) +
                       ") < 1");
}

}  // namespace

std::vector<int> jigsawsGrip(const std::vector<double>& angle, const JigsawsOptions& o) {
  std::vector<int> grip(angle.size(), 0);
  if (angle.empty()) return grip;
  if (o.grip_closed_below_rad) {
    for (std::size_t i = 0; i < angle.size(); ++i) grip[i] = angle[i] < *o.grip_closed_below_rad ? 1 : 0;
    return grip;
  }
  const auto [lo, hi] = std::minmax_element(angle.begin(), angle.end());
  const double close_below = *lo + o.grip_close_fraction * (*hi - *lo);
  const double open_above = *lo + o.grip_open_fraction * (*hi - *lo);
  int state = angle.front() < 0.5 * (close_below + open_above) ? 1 : 0;
  for (std::size_t i = 0; i < angle.size(); ++i) {
    if (state == 0 && angle[i] < close_below) state = 1;
    if (state == 1 && angle[i] > open_above) state = 0;
    grip[i] = state;
  }
  return grip;
}

io::Recording importJigsaws(const std::filesystem::path& file, const JigsawsOptions& o) {
  checkOptions(file, o);
  const std::vector<Row> rows = readRows(file);
  std::map<int, std::vector<int>> grips;
  for (const auto& [track, base] : {std::pair{1, kSlaveRight}, std::pair{2, kSlaveLeft}}) {
    std::vector<double> angle;
    angle.reserve(rows.size());
    for (const Row& r : rows) angle.push_back(r.v[base + kGripOffset]);
    grips[track] = jigsawsGrip(angle, o);
  }
  io::Recording rec;
  for (std::size_t frame = 0; frame < rows.size(); ++frame) {
    const std::vector<double>& v = rows[frame].v;
    const std::string& where = rows[frame].where;
    const double t = static_cast<double>(frame) / o.rate_hz;
    for (const auto& [track, base] : {std::pair{1, kSlaveRight}, std::pair{2, kSlaveLeft}}) {
      Eigen::Matrix3d r;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) r(i, k) = v[base + 3 + static_cast<std::size_t>(3 * i + k)];
      // Project onto the nearest rotation (the recorded matrices are orthonormal to ~1e-6); a matrix far from
      // any rotation (all zeros, a scaled one) is an error, not something to guess a rotation for.
      const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (!(off <= kMaxRotationError))
        throw io::CsvError(where + "rotation of track " + std::to_string(track) + " is not a rotation matrix (R^T R " +
                           "differs from I by " + io::formatNumber(off) + ", allowed " +
                           io::formatNumber(kMaxRotationError) + ")");
      const Eigen::Vector3d raw_p(v[base], v[base + 1], v[base + 2]);
      if (!(raw_p.cwiseAbs().maxCoeff() <= kMaxPositionM))
        throw io::CsvError(where + "position of track " + std::to_string(track) + " lies more than " +
                           io::formatNumber(kMaxPositionM) + " m from the origin");
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d rot = svd.matrixU() * svd.matrixV().transpose();
      if (rot.determinant() < 0)
        throw io::CsvError(where + "rotation of track " + std::to_string(track) + " is a reflection");
      rot = o.basis_T_jigsaws.linear() * rot;
      const Eigen::Vector3d p = o.basis_T_jigsaws * (1000.0 * raw_p);
      const Eigen::Quaterniond q(rot);
      const double grip = grips[track][frame];
      io::appendTrajectoryRow(
          rec, {t, static_cast<double>(track), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), grip, 0, 0, 0}, where);
    }
  }
  return rec;
}

}  // namespace aramis::skill
