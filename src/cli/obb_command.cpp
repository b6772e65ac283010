// aramis-cli obb (docs/cli.md "obb"): the exact closed-box test on pairs of oriented boxes, CSV in, CSV out.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "aramis/collision/obb.hpp"
#include "aramis/io/csv.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

const std::vector<std::string> kPairHeader = {"ax", "ay", "az", "aqw", "aqx", "aqy", "aqz", "ahx", "ahy", "ahz",
                                              "bx", "by", "bz", "bqw", "bqx", "bqy", "bqz", "bhx", "bhy", "bhz"};

// One box from 10 columns starting at `first`: centre, unit quaternion (w, x, y, z), half extents.
collision::Obb parseBox(const std::string& file, const io::CsvRow& row, std::size_t first) {
  const std::vector<double>& v = row.values;
  const std::string where = file + ":" + std::to_string(row.line) + ": ";
  const std::string box = first == 0 ? "A" : "B";
  const kinematics::Quaternion q(v[first + 3], v[first + 4], v[first + 5], v[first + 6]);
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw UsageError(where + "quaternion of box " + box + " has norm " + std::to_string(q.norm()) +
                     ", not 1 (tolerance 1e-3)");
  collision::Obb b;
  b.center = kinematics::Vector3(v[first], v[first + 1], v[first + 2]);
  b.axes = q.normalized().toRotationMatrix();
  b.half = kinematics::Vector3(v[first + 7], v[first + 8], v[first + 9]);
  // 1e9 mm (1000 km): beyond it the separating-axis products overflow double precision near 1e308 and a
  // test on such boxes would report nonsense.
  for (std::size_t i = 0; i < 10; ++i)
    if (!(std::abs(v[first + i]) <= 1e9) && i != 3 && i != 4 && i != 5 && i != 6)
      throw UsageError(where + "column '" + kPairHeader[first + i] + "': " + io::formatNumber(v[first + i]) +
                       " mm is beyond the +-1e9 mm a box may span");
  for (std::size_t i = 0; i < 3; ++i)
    if (b.half[static_cast<Eigen::Index>(i)] < 0.0)
      throw UsageError(where + "column '" + kPairHeader[first + 7 + i] + "': half extent " +
                       std::to_string(b.half[static_cast<Eigen::Index>(i)]) + " is negative");
  return b;
}

std::vector<std::pair<collision::Obb, collision::Obb>> readPairs(const std::string& file) {
  std::vector<io::CsvRow> rows;
  try {
    rows = io::readNumericCsv(file, kPairHeader);
  } catch (const io::CsvError& e) {
    throw UsageError(e.what());
  }
  std::vector<std::pair<collision::Obb, collision::Obb>> pairs;
  pairs.reserve(rows.size());
  for (const io::CsvRow& r : rows) pairs.emplace_back(parseBox(file, r, 0), parseBox(file, r, 10));
  return pairs;
}

int runObb(const Args& args) {
  const double tolerance = args.number("tolerance", collision::kTouchToleranceMm);
  if (!(tolerance >= 0.0 && tolerance <= 1.0)) throw UsageError("--tolerance must be between 0 and 1 mm");
  const auto pairs = readPairs(args.require("in"));  // everything is validated before anything is written
  io::AtomicFile out(args.require("out"));
  std::fprintf(out.handle(), "hit\n");
  std::size_t hits = 0;
  for (const auto& [a, b] : pairs) {
    const bool hit = collision::intersects(a, b, tolerance);
    hits += hit;
    std::fputs(hit ? "1\n" : "0\n", out.handle());
  }
  out.commit();
  std::printf("{\"pairs\":%zu,\"hits\":%zu}\n", pairs.size(), hits);
  return kExitOk;
}

}  // namespace

Command obbCommand() {
  return {"obb",
          "exact test of oriented box pairs (CSV in, CSV out)",
          "usage: aramis-cli obb --in PAIRS.csv --out HITS.csv [--tolerance MM]\n\n"
          "PAIRS.csv header ax,ay,az,aqw,aqx,aqy,aqz,ahx,ahy,ahz,bx,by,bz,bqw,bqx,bqy,bqz,bhx,bhy,bhz: centre (mm),\n"
          "orientation (unit quaternion w,x,y,z within 1e-3) and half extents (mm, >= 0; zero gives flat boxes,\n"
          "needles and points) of box A, then of box B. '#' lines are comments.\n"
          "HITS.csv header hit: one line per pair, 1 where the closed boxes intersect (touching counts), else 0.\n"
          "The test is the complete 15-axis separating-axis test (docs/collision.md): exact, not conservative;\n"
          "boxes closer than the tolerance (default 1e-6 mm) count as touching.\n"
          "Prints {\"pairs\":N,\"hits\":K} on stdout. Exit 2 on bad arguments or malformed input (header, column\n"
          "count, non-number, NaN, non-unit quaternion, negative half extent), naming file and line; nothing is\n"
          "written then.\n",
          {"in", "out", "tolerance"},
          {},
          runObb};
}

}  // namespace aramis::cli
