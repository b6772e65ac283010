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

class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : file_(file) {}

  std::vector<MeasureRow> read() {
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
    return std::move(rows_);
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
    MeasureRow r{name(cells[0], "subject", line), name(cells[1], "condition", line), name(cells[2], "measure", line),
                 0.0, line};
    if (!io::parseFinite(cells[3], r.value)) fail(line, "value '" + cells[3] + "' is not a finite number");
    const auto [it, fresh] = seen_.try_emplace(r.subject + '\n' + r.condition + '\n' + r.measure, line);
    if (!fresh)
      fail(line, "subject '" + r.subject + "', condition '" + r.condition + "', measure '" + r.measure +
                     "' given twice (first on line " + std::to_string(it->second) + ")");
    rows_.push_back(std::move(r));
  }

  std::filesystem::path file_;
  std::vector<MeasureRow> rows_;
  std::map<std::string, int> seen_;  // subject, condition, measure -> line
};

// The table of complete blocks: conditions, measures and subjects in order of first appearance.
MeasureTable tableOf(const std::vector<MeasureRow>& rows, const std::filesystem::path& file) {
  if (rows.empty()) throw io::CsvError(file.string() + ": no data rows");
  MeasureTable t;
  std::vector<std::string> measure_names;
  std::vector<std::map<std::pair<std::size_t, std::size_t>, double>> cells;
  for (const MeasureRow& r : rows) {
    const std::size_t m = indexOf(measure_names, r.measure);
    if (m == t.measures.size()) {
      t.measures.push_back(Measure{r.measure, {}, {}});
      cells.emplace_back();
    }
    const std::size_t s = indexOf(t.measures[m].subjects, r.subject);
    cells[m][{s, indexOf(t.conditions, r.condition)}] = r.value;
  }
  if (t.conditions.size() < 2)
    throw io::CsvError(file.string() + ": only one condition ('" + t.conditions.front() +
                       "'): the tests compare at least two");
  for (std::size_t m = 0; m < t.measures.size(); ++m)
    for (std::size_t s = 0; s < t.measures[m].subjects.size(); ++s) {
      std::vector<double> block;
      for (std::size_t k = 0; k < t.conditions.size(); ++k) {
        const auto it = cells[m].find({s, k});
        if (it == cells[m].end())
          throw io::CsvError(file.string() + ": subject '" + t.measures[m].subjects[s] +
                             "' has no value for condition '" + t.conditions[k] + "' in measure '" +
                             t.measures[m].name + "' (incomplete block: every subject needs every condition)");
        block.push_back(it->second);
      }
      t.measures[m].values.push_back(std::move(block));
    }
  return t;
}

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

bool csvSafeName(const std::string& v) {
  return !v.empty() && v.find_first_of(",\r\n") == std::string::npos && v.front() != '#' && io::validUtf8(v) &&
         io::splitCsvLine(v).front() == v;
}

std::vector<MeasureRow> readMeasureRows(const std::filesystem::path& file) { return Reader(file).read(); }

MeasureTable readMeasuresCsv(const std::filesystem::path& file) { return tableOf(readMeasureRows(file), file); }

bool writeMeasureRows(std::FILE* out, const std::vector<MeasureRow>& rows) {
  std::string text = "subject,condition,measure,value\n";
  for (const MeasureRow& r : rows) {
    for (const std::string* cell : {&r.subject, &r.condition, &r.measure}) {
      text += *cell;
      text += ',';
    }
    io::appendNumber(text, r.value);
    text += "\n";
  }
  return std::fwrite(text.data(), 1, text.size(), out) == text.size();
}

nlohmann::ordered_json studyStats(const MeasureTable& table) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const Measure& m : table.measures) out[m.name] = measureStats(m, table.conditions);
  return out;
}

}  // namespace aramis::study
