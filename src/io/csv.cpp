#include "aramis/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace aramis::io {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string where(const std::filesystem::path& file, int line) {
  return file.string() + ":" + std::to_string(line) + ": ";
}

std::string joined(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
  return out;
}

}  // namespace

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool parseFinite(const std::string& text, double& out) {
  if (text.empty()) return false;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (*begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

std::vector<CsvRow> readNumericCsv(const std::filesystem::path& file, const std::vector<std::string>& expected_header) {
  std::ifstream in(file);
  if (!in) throw CsvError(file.string() + ": cannot open file");
  std::vector<CsvRow> rows;
  std::string line;
  int number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<std::string> cells = splitCsvLine(t);
    if (!header_seen) {
      if (cells != expected_header)
        throw CsvError(where(file, number) + "header must be '" + joined(expected_header) + "', found '" + t + "'");
      header_seen = true;
      continue;
    }
    if (cells.size() != expected_header.size())
      throw CsvError(where(file, number) + "expected " + std::to_string(expected_header.size()) + " columns, found " +
                     std::to_string(cells.size()));
    CsvRow row{number, std::vector<double>(cells.size())};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!parseFinite(cells[c], row.values[c]))
        throw CsvError(where(file, number) + "column '" + expected_header[c] + "': '" + cells[c] +
                       "' is not a finite number");
    }
    rows.push_back(std::move(row));
  }
  if (!header_seen) throw CsvError(file.string() + ": empty file, expected header '" + joined(expected_header) + "'");
  return rows;
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  temp_ = target_;
  temp_ += ".tmp";
  file_ = std::fopen(temp_.c_str(), "w");
  if (!file_) throw std::runtime_error(target_.string() + ": cannot create output file");
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  const bool write_ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const bool close_ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!write_ok || !close_ok) throw std::runtime_error(target_.string() + ": write failed (disk full?)");
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) throw std::runtime_error(target_.string() + ": cannot rename output: " + ec.message());
  committed_ = true;
}

}  // namespace aramis::io
