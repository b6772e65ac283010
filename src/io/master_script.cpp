#include "aramis/io/master_script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "aramis/io/csv.hpp"

namespace aramis::io {

namespace {

// A console script of an hour at most: the session is played every millisecond, and a row at 1e6 s would ask for
// a billion cycles.
constexpr double kMaxScriptSpanS = 3600.0;

// Joins message parts without temporaries (these messages are built inside the line loop).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out += ... += parts);
  return out;
}

constexpr const char* kHeader = "t,device,x,y,z,qw,qx,qy,qz,button";

bool validDevice(const std::string& d) {
  if (d == "phantom-left" || d == "phantom-right" || d == "activity") return true;
  if (d.rfind("pedal-", 0) != 0 || d.size() == 6) return false;
  for (char c : d.substr(6))
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')) return false;
  return true;
}

}  // namespace

std::vector<MasterScriptRow> readMasterScript(const std::filesystem::path& file) {
  std::ifstream in = openTextInput(file);
  std::vector<MasterScriptRow> rows;
  std::map<std::string, double> last_t;
  std::string text;
  bool header = false;
  for (int number = 1; std::getline(in, text); ++number) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty() || text[0] == '#') continue;
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    auto cells = splitCsvLine(text);
    if (!header) {
      std::string joined;
      for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
      if (joined != kHeader) throw CsvError(cat(where, "header must be '", kHeader, "', found '", text, "'"));
      header = true;
      continue;
    }
    if (cells.size() != 10) throw CsvError(where + "expected 10 columns, found " + std::to_string(cells.size()));
    MasterScriptRow row;
    row.line = number;
    if (!parseFinite(cells[0], row.t_s)) throw CsvError(where + "column 't': '" + cells[0] + "' is not a number");
    row.device = cells[1];
    if (!validDevice(row.device))
      throw CsvError(where + "column 'device': '" + row.device +
                     "' is not phantom-left, phantom-right, pedal-NAME or activity");
    row.is_pedal = row.device.rfind("pedal-", 0) == 0;
    row.is_activity = row.device == "activity";
    const bool pedal = row.is_pedal || row.is_activity;
    double v[7] = {};
    static const char* names[] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
    for (int i = 0; i < 7; ++i) {
      const std::string& cell = cells[2 + static_cast<std::size_t>(i)];
      if (pedal) {
        if (!cell.empty())
          throw CsvError(cat(where, "column '", names[i], "' must be empty for ",
                             row.is_activity ? "an activity row" : "a pedal"));
      } else if (!parseFinite(cell, v[i])) {
        throw CsvError(cat(where, "column '", names[i], "': '", cell, "' is not a number"));
      }
    }
    if (row.is_activity) {
      double code = -1.0;
      if (!parseFinite(cells[9], code) || code < 0.0 || code > 1e9 || code != std::floor(code))
        throw CsvError(where + "column 'button': '" + cells[9] + "' is not an activity number (a whole number >= 0)");
      row.activity = static_cast<int>(code);
    } else if (cells[9] != "0" && cells[9] != "1") {
      throw CsvError(where + "column 'button': '" + cells[9] + "' is not 0 or 1");
    }
    row.button = cells[9] == "1";
    if (!pedal) {
      const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
      if (std::abs(norm - 1.0) > 1e-3)
        throw CsvError(where + "quaternion (qw,qx,qy,qz) has norm " + std::to_string(norm) + ", expected 1");
      row.has_pose = true;
      row.pose.position_mm = kinematics::Vector3(v[0], v[1], v[2]);
      row.pose.orientation = kinematics::Quaternion(v[3], v[4], v[5], v[6]).normalized();
    }
    if (auto it = last_t.find(row.device); it != last_t.end() && !(row.t_s > it->second))
      throw CsvError(where + "time " + formatNumber(row.t_s) + " of " + row.device + " does not increase (previous " +
                     formatNumber(last_t[row.device]) + ")");
    if (!rows.empty() && std::abs(row.t_s - rows.front().t_s) > kMaxScriptSpanS)
      throw CsvError(where + "time " + formatNumber(row.t_s) + " s is more than " + formatNumber(kMaxScriptSpanS) +
                     " s from the first row's " + formatNumber(rows.front().t_s) + " s (a console script lasts at " +
                     "most an hour)");
    last_t[row.device] = row.t_s;
    rows.push_back(std::move(row));
  }
  throwIfReadFailed(in, file);
  if (!header) throw CsvError(file.string() + ": empty file, expected header '" + kHeader + "'");
  return rows;
}

std::vector<MasterScriptRow> timeOrdered(std::vector<MasterScriptRow> rows) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const MasterScriptRow& a, const MasterScriptRow& b) { return a.t_s < b.t_s; });
  return rows;
}

std::vector<MasterScriptRow> rowsOf(const std::vector<MasterScriptRow>& rows, const std::string& device) {
  std::vector<MasterScriptRow> out;
  for (const auto& r : rows)
    if (r.device == device || r.device == "pedal-" + device) out.push_back(r);
  return out;
}

}  // namespace aramis::io
