#include "aramis/skill/jigsaws.hpp"

#include <cmath>
#include <fstream>

#include "aramis/io/csv.hpp"

namespace aramis::skill {

namespace {

constexpr std::size_t kColumns = 76;
constexpr std::size_t kSlaveLeft = 38;   // SLAVE_LEFT_POS_X (0-based)
constexpr std::size_t kSlaveRight = 57;  // SLAVE_RIGHT_POS_X
constexpr std::size_t kGripOffset = 18;  // ..._GRIPPER_ANGLE relative to POS_X

// The row is numbers only; a first line of column names is accepted and checked.
bool isHeader(const std::vector<std::string>& cells) {
  return !cells.empty() && cells[0].find("MASTER_LEFT_POS_X") != std::string::npos;
}

}  // namespace

io::Recording importJigsaws(const std::filesystem::path& file, const JigsawsOptions& o) {
  std::ifstream in(file);
  if (!in) throw io::CsvError(file.string() + ": cannot open file");
  if (!(o.rate_hz > 0)) throw io::CsvError(file.string() + ": rate must be positive");
  io::Recording rec;
  std::string line;
  int line_no = 0;
  std::size_t frame = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = io::splitCsvLine(line);
    const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
    if (frame == 0 && isHeader(cells)) {
      if (cells.size() != kColumns)
        throw io::CsvError(where + "header has " + std::to_string(cells.size()) + " columns, JIGSAWS has 76");
      if (cells[kSlaveRight].find("SLAVE_RIGHT_POS_X") == std::string::npos)
        throw io::CsvError(where + "column 58 is '" + cells[kSlaveRight] + "', expected SLAVE_RIGHT_POS_X");
      continue;
    }
    if (cells.size() != kColumns)
      throw io::CsvError(where + std::to_string(cells.size()) + " columns, JIGSAWS kinematics rows have 76");
    std::vector<double> v(kColumns);
    for (std::size_t i = 0; i < kColumns; ++i)
      if (!io::parseFinite(cells[i], v[i]))
        throw io::CsvError(where + "column " + std::to_string(i + 1) + ": '" + cells[i] + "' is not a finite number");
    const double t = static_cast<double>(frame++) / o.rate_hz;
    for (const auto& [track, base] : {std::pair{1, kSlaveRight}, std::pair{2, kSlaveLeft}}) {
      Eigen::Matrix3d r;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) r(i, k) = v[base + 3 + static_cast<std::size_t>(3 * i + k)];
      // Project onto the nearest rotation (the recorded matrices are orthonormal to ~1e-6).
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d rot = svd.matrixU() * svd.matrixV().transpose();
      if (rot.determinant() < 0)
        throw io::CsvError(where + "rotation of track " + std::to_string(track) + " is a reflection");
      rot = o.basis_T_jigsaws.linear() * rot;
      const Eigen::Vector3d p = o.basis_T_jigsaws * (1000.0 * Eigen::Vector3d(v[base], v[base + 1], v[base + 2]));
      const Eigen::Quaterniond q(rot);
      const double grip = v[base + kGripOffset] < o.grip_closed_below_rad ? 1.0 : 0.0;
      io::appendTrajectoryRow(
          rec, {t, static_cast<double>(track), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), grip, 0, 0, 0}, where);
    }
  }
  if (rec.empty()) throw io::CsvError(file.string() + ": no kinematics rows");
  return rec;
}

}  // namespace aramis::skill
