#include "aramis/study/measures.hpp"

#include <algorithm>
#include <map>
#include <utility>

#include "aramis/io/csv.hpp"
#include "aramis/io/utf8.hpp"
#include "aramis/study/statistics.hpp"

namespace aramis::study {

namespace {

const std::vector<std::string> kHeader = {"subject", "condition", "measure", "value"};

// Index of `name` in `list`, appended when new.
std::size_t indexOf(std::vector<std::string>& list, const std::string& name) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i] == name) return i;
  list.push_back(name);
  return list.size() - 1;
}

struct Cell {
  double value = 0.0;
  int line = 0;
};

// One measure while reading: cells[subject][condition].
struct Collecting {
  std::vector<std::string> subjects;
  std::map<std::pair<std::size_t, std::size_t>, Cell> cells;
};

class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : file_(file) {}

  MeasureTable read() {
    std::ifstream in = io::openTextInput(file_);
    std::string line;
    int number = 0;
    bool header = false;
    while (std::getline(in, line)) {
      ++number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        checkHeader(line, number);
        header = true;
        continue;
      }
      row(line, number);
    }
    io::throwIfReadFailed(in, file_);
    if (!header) fail(number, "empty file: expected the header 'subject,condition,measure,value'");
    if (measures_.empty()) fail(number, "no data rows");
    return table();
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw io::CsvError(file_.string() + ":" + std::to_string(line) + ": " + what);
  }

  void checkHeader(const std::string& line, int number) const {
    const std::string text = line.rfind("\xEF\xBB\xBF", 0) == 0 ? line.substr(3) : line;
    if (io::splitCsvLine(text) != kHeader)
      fail(number, "header must be 'subject,condition,measure,value', found '" + line + "'");
  }

  std::string name(const std::string& cell, const char* what, int line) const {
    if (cell.empty()) fail(line, std::string("empty ") + what);
    if (!io::validUtf8(cell)) fail(line, std::string(what) + " is not valid UTF-8");
    return cell;
  }

  void row(const std::string& text, int line) {
    const std::vector<std::string> cells = io::splitCsvLine(text);
    if (cells.size() != kHeader.size())
      fail(line, "expected 4 cells (subject,condition,measure,value), found " + std::to_string(cells.size()));
    const std::string subject = name(cells[0], "subject", line);
    const std::string condition = name(cells[1], "condition", line);
    const std::string measure = name(cells[2], "measure", line);
    double value = 0.0;
    if (!io::parseFinite(cells[3], value)) fail(line, "value '" + cells[3] + "' is not a finite number");
    const std::size_t m = indexOf(measure_names_, measure);
    if (m == measures_.size()) measures_.emplace_back();
    Collecting& c = measures_[m];
    const std::size_t s = indexOf(c.subjects, subject);
    const std::size_t k = indexOf(conditions_, condition);
    const auto [it, fresh] = c.cells.try_emplace({s, k}, Cell{value, line});
    if (!fresh)
      fail(line, "subject '" + subject + "', condition '" + condition + "', measure '" + measure +
                     "' given twice (first on line " + std::to_string(it->second.line) + ")");
  }

  MeasureTable table() const {
    MeasureTable t;
    t.conditions = conditions_;
    for (std::size_t m = 0; m < measures_.size(); ++m) {
      const Collecting& c = measures_[m];
      Measure out{measure_names_[m], c.subjects, {}};
      for (std::size_t s = 0; s < c.subjects.size(); ++s) {
        std::vector<double> block;
        for (std::size_t k = 0; k < conditions_.size(); ++k) {
          const auto it = c.cells.find({s, k});
          if (it == c.cells.end())
            throw io::CsvError(file_.string() + ": subject '" + c.subjects[s] + "' has no value for condition '" +
                               conditions_[k] + "' in measure '" + measure_names_[m] +
                               "' (incomplete block: every subject needs every condition)");
          block.push_back(it->second.value);
        }
        out.values.push_back(std::move(block));
      }
      t.measures.push_back(std::move(out));
    }
    if (t.conditions.size() < 2)
      throw io::CsvError(file_.string() + ": only one condition ('" + t.conditions.front() +
                         "'): the tests compare at least two");
    return t;
  }

  std::filesystem::path file_;
  std::vector<std::string> conditions_, measure_names_;
  std::vector<Collecting> measures_;
};

nlohmann::ordered_json measureStats(const Measure& m, const std::vector<std::string>& conditions) {
  const FriedmanResult f = friedman(m.values);
  nlohmann::ordered_json out;
  out["friedman"] = {{"statistic", f.statistic}, {"p", f.p}, {"n", f.n}, {"k", f.k}};
  std::vector<WilcoxonResult> pairs;
  std::vector<std::pair<std::size_t, std::size_t>> names;
  for (std::size_t a = 0; a < conditions.size(); ++a)
    for (std::size_t b = a + 1; b < conditions.size(); ++b) {
      std::vector<double> x, y;
      for (const std::vector<double>& block : m.values) {
        x.push_back(block[a]);
        y.push_back(block[b]);
      }
      pairs.push_back(wilcoxonSignedRank(x, y));
      names.emplace_back(a, b);
    }
  std::vector<double> p(pairs.size());
  std::transform(pairs.begin(), pairs.end(), p.begin(), [](const WilcoxonResult& w) { return w.p; });
  const std::vector<double> adjusted = holm(p);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < pairs.size(); ++i)
    list.push_back({{"a", conditions[names[i].first]},
                    {"b", conditions[names[i].second]},
                    {"statistic", pairs[i].statistic},
                    {"p", pairs[i].p},
                    {"p_holm", adjusted[i]},
                    {"effect_size", pairs[i].effect_size},
                    {"n", pairs[i].n},
                    {"method", toString(pairs[i].method)}});
  out["wilcoxon"] = std::move(list);
  return out;
}

}  // namespace

MeasureTable readMeasuresCsv(const std::filesystem::path& file) { return Reader(file).read(); }

nlohmann::ordered_json studyStats(const MeasureTable& table) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const Measure& m : table.measures) out[m.name] = measureStats(m, table.conditions);
  return out;
}

}  // namespace aramis::study
