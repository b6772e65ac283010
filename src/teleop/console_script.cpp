#include "aramis/teleop/console_script.hpp"

#include <fstream>

#include "aramis/io/csv.hpp"

namespace aramis::teleop {

namespace {

const std::vector<std::string> kHeader = {"t", "device", "x", "y", "z", "qw", "qx", "qy", "qz", "button"};

std::string where(const std::filesystem::path& file, int line) {
  return file.string() + ":" + std::to_string(line) + ": ";
}

double number(const std::vector<std::string>& cells, std::size_t c, const std::string& at) {
  double v = 0.0;
  if (!io::parseFinite(cells[c], v))
    throw io::CsvError(at + "column '" + kHeader[c] + "': '" + cells[c] + "' is not a finite number");
  return v;
}

void parsePose(const std::vector<std::string>& cells, const std::string& at, ScriptEvent& e) {
  const kin::Vector3 p(number(cells, 2, at), number(cells, 3, at), number(cells, 4, at));
  const kin::Quaternion q(number(cells, 5, at), number(cells, 6, at), number(cells, 7, at), number(cells, 8, at));
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw io::CsvError(at + "quaternion (qw,qx,qy,qz) has norm " + std::to_string(q.norm()) +
                       ", not a unit quaternion");
  e.phantom_T_stylus = kin::makeTransform(q.normalized().toRotationMatrix(), p);
}

ScriptEvent parseRow(const std::vector<std::string>& cells, const std::string& at) {
  if (cells.size() != kHeader.size())
    throw io::CsvError(at + "expected 10 columns, found " + std::to_string(cells.size()));
  ScriptEvent e;
  e.t_s = number(cells, 0, at);
  e.device = cells[1];
  const double button = number(cells, 9, at);
  if (button != 0.0 && button != 1.0) throw io::CsvError(at + "column 'button': expected 0 or 1");
  e.button = button == 1.0;
  if (e.device.rfind("pedal-", 0) == 0 && e.device.size() > 6) {
    e.is_pedal = true;
    for (std::size_t c = 2; c <= 8; ++c)
      if (!cells[c].empty()) throw io::CsvError(at + "a pedal row leaves the pose columns empty");
  } else if (e.device == "phantom-left" || e.device == "phantom-right") {
    parsePose(cells, at, e);
  } else {
    throw io::CsvError(at + "unknown device '" + e.device + "' (phantom-left, phantom-right or pedal-NAME)");
  }
  return e;
}

}  // namespace

bool ConsoleScript::hasPedal(const std::string& name) const {
  for (const ScriptEvent& e : events)
    if (e.is_pedal && e.device == "pedal-" + name) return true;
  return false;
}

ConsoleScript readConsoleScript(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw io::CsvError(file.string() + ": cannot open file");
  ConsoleScript script;
  std::string line;
  int number_of_line = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const std::vector<std::string> cells = io::splitCsvLine(line);
    const std::string at = where(file, number_of_line);
    if (!header) {
      if (cells != kHeader) throw io::CsvError(at + "header must be 't,device,x,y,z,qw,qx,qy,qz,button'");
      header = true;
      continue;
    }
    ScriptEvent e = parseRow(cells, at);
    e.line = number_of_line;
    if (!script.events.empty() && e.t_s < script.events.back().t_s)
      throw io::CsvError(at + "time " + std::to_string(e.t_s) + " is before the previous row's");
    script.events.push_back(std::move(e));
  }
  if (!header) throw io::CsvError(file.string() + ": empty file, expected the console-script header");
  if (script.events.empty()) throw io::CsvError(file.string() + ": no rows");
  return script;
}

}  // namespace aramis::teleop
