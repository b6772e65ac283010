#pragma once
// Strict CSV tables of numbers (formats.md): a fixed header, '#' comment lines,
// every cell a finite number unless the column allows it empty. Errors name the
// file, the line and the problem; a table is read whole or not at all.
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace aramis::io {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CsvRow {
  int line = 0;  // 1-based line number in the file
  std::vector<double> values;
};

// Reads a numeric table whose header must equal `expected_header` exactly
// (comma separated, surrounding spaces ignored). Throws CsvError.
std::vector<CsvRow> readNumericCsv(const std::filesystem::path& file, const std::vector<std::string>& expected_header);

// Splits one CSV line (no quoting: the project's formats have none).
std::vector<std::string> splitCsvLine(const std::string& line);
// Parses a finite double; false on anything else (trailing text, NaN, Inf).
bool parseFinite(const std::string& text, double& out);

// Writes to FILE.tmp and renames on commit(), so that a failed run leaves no
// half-written output. Destruction without commit() removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::FILE* handle() { return file_; }
  void commit();  // throws std::runtime_error on a write or rename failure

 private:
  std::filesystem::path target_, temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

}  // namespace aramis::io
