#pragma once
// Strict CSV tables of numbers (docs/formats/trajectory.md, docs/formats/console-script.md): a fixed header, '#'
// comment lines, every cell a finite number unless the column allows it empty. Errors name the file, the line and the
// problem; a table is read whole or not at all.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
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
// The same, streamed: `row_fn` sees each data row as it is read (the row is reused; copy what you keep), so a
// reader that builds its own structure holds no second copy of the table.
void forEachNumericCsvRow(const std::filesystem::path& file, const std::vector<std::string>& expected_header,
                          const std::function<void(const CsvRow&)>& row_fn);

// Opens a text input: CsvError naming the file when it is missing, a directory or unreadable.
std::ifstream openTextInput(const std::filesystem::path& file);
// After a reader's getline loop: CsvError when the loop ended on a read error rather than at the end of file.
void throwIfReadFailed(const std::istream& in, const std::filesystem::path& file);

// Splits one CSV line (no quoting: the project's formats have none).
std::vector<std::string> splitCsvLine(const std::string& line);
// Parses a finite double; false on anything else (trailing text, NaN, Inf).
bool parseFinite(const std::string& text, double& out);

// Appends the shortest decimal text that reads back as exactly `value` (std::to_chars): every digit a reader
// needs and no more, so a unix-time stamp at 1 kHz keeps its milliseconds.
void appendNumber(std::string& line, double value);
std::string formatNumber(double value);
// "VALUE is outside the allowed range [LO, HI]" with every digit of each.
std::string formatRange(double value, double lo, double hi);

// An output that cannot be written: the target is an input of this run, its folder is missing or not
// writable, or the disk filled up. The message names the file (aramis-cli: exit 2).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Marks a file this process reads (an input, the SQLite store): AtomicFile refuses to write over it.
void protectFromOutput(const std::filesystem::path& input);
// SIGINT, SIGTERM and SIGHUP remove the temporaries of AtomicFiles not yet committed, then end the process as
// the signal would have (aramis-cli installs this; the GUI handles its own shutdown).
void removeTemporariesOnSignal();

// Writes to a fresh temporary beside the target (TARGET.XXXXXX.tmp, created with O_EXCL, never through a
// link), fsyncs it and renames it over the target on commit(), so that a failed or interrupted run leaves no
// half-written output and two writers never mix their rows. Destruction without commit() removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);  // throws OutputError
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::FILE* handle() { return file_; }
  void commit();  // throws OutputError on a write, sync or rename failure
  const std::filesystem::path& temporary() const { return temp_; }

 private:
  std::filesystem::path target_, temp_;
  std::FILE* file_ = nullptr;
  int slot_ = -1;  // in the signal handler's table of live temporaries
  bool committed_ = false;
};

}  // namespace aramis::io
