#include "aramis/io/csv.hpp"
#include "aramis/io/text.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <functional>
#include <mutex>
#include <random>
#include <sstream>
#include <utility>

namespace aramis::io {

namespace {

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
  while (std::getline(in, cell, ',')) cells.push_back(trimmed(cell));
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

std::ifstream openTextInput(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw CsvError(file.string() + ": is a directory, not a file");
  std::ifstream in(file);
  if (!in)
    throw CsvError(file.string() + (std::filesystem::exists(file, ec) ? ": cannot open file (no permission?)"
                                                                      : ": cannot open file (no such file)"));
  return in;
}

void throwIfReadFailed(const std::istream& in, const std::filesystem::path& file) {
  if (in.bad()) throw CsvError(file.string() + ": read error (the file could not be read to its end)");
}

void forEachNumericCsvRow(const std::filesystem::path& file, const std::vector<std::string>& expected_header,
                          const std::function<void(const CsvRow&)>& row_fn) {
  std::ifstream in = openTextInput(file);
  std::string line;
  int number = 0;
  bool header_seen = false;
  CsvRow row{0, std::vector<double>(expected_header.size())};
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0)
      throw CsvError(where(file, 1) + "starts with a UTF-8 byte-order mark; save the file as plain UTF-8 (no BOM)");
    const std::string t = trimmed(line);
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
    row.line = number;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!parseFinite(cells[c], row.values[c]))
        throw CsvError(where(file, number) + "column '" + expected_header[c] + "': '" + cells[c] +
                       "' is not a finite number");
    }
    row_fn(row);
  }
  throwIfReadFailed(in, file);
  if (!header_seen) throw CsvError(file.string() + ": empty file, expected header '" + joined(expected_header) + "'");
}

std::vector<CsvRow> readNumericCsv(const std::filesystem::path& file, const std::vector<std::string>& expected_header) {
  std::vector<CsvRow> rows;
  forEachNumericCsvRow(file, expected_header, [&rows](const CsvRow& row) { rows.push_back(row); });
  return rows;
}

void appendNumber(std::string& line, double value) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  line.append(buf.data(), ec == std::errc() ? end : buf.data());
}

std::string formatNumber(double value) {
  std::string s;
  appendNumber(s, value);
  return s;
}

std::string formatRange(double value, double lo, double hi) {
  // Shortest round-trip text: every digit that tells two values apart (1e-12 steps stay visible), and 0.1 is 0.1.
  return formatNumber(value) + " is outside the allowed range [" + formatNumber(lo) + ", " + formatNumber(hi) + "]";
}

namespace {

// Inputs that no output may replace: device and inode of the existing ones, and the absolute path of each.
std::mutex g_protected_mutex;
std::vector<std::pair<dev_t, ino_t>> g_protected_ids;
std::vector<std::string> g_protected_paths;

// Temporaries of uncommitted AtomicFiles, read by the signal handler: a slot is owned while `used` is true, and
// its name is complete before `used` is set (release) and read only after it is seen set (acquire).
constexpr int kTempSlots = 32;
struct TempSlot {
  std::atomic<bool> used{false};
  std::array<char, 4096> name{};
};
std::array<TempSlot, kTempSlots> g_temps;
std::atomic_flag g_slot_lock = ATOMIC_FLAG_INIT;

int claimSlot(const std::string& name) {
  if (name.size() >= g_temps[0].name.size()) return -1;
  while (g_slot_lock.test_and_set(std::memory_order_acquire)) {
  }
  int claimed = -1;
  for (int i = 0; i < kTempSlots && claimed < 0; ++i) {
    if (g_temps[i].used.load(std::memory_order_relaxed)) continue;
    std::memcpy(g_temps[i].name.data(), name.c_str(), name.size() + 1);
    g_temps[i].used.store(true, std::memory_order_release);
    claimed = i;
  }
  g_slot_lock.clear(std::memory_order_release);
  return claimed;
}

void releaseSlot(int slot) {
  if (slot >= 0) g_temps[slot].used.store(false, std::memory_order_release);
}

extern "C" void removeTemporariesAndReraise(int sig) {
  for (TempSlot& t : g_temps)
    if (t.used.load(std::memory_order_acquire)) ::unlink(t.name.data());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string absoluteText(const std::filesystem::path& p) {
  std::error_code ec;
  const auto abs = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
  return ec ? p.string() : abs.string();
}

void refuseProtectedTarget(const std::filesystem::path& target) {
  const std::string abs = absoluteText(target);
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  const std::lock_guard<std::mutex> lock(g_protected_mutex);
  bool same = std::find(g_protected_paths.begin(), g_protected_paths.end(), abs) != g_protected_paths.end();
  for (const auto& [dev, ino] : g_protected_ids) same = same || (exists && st.st_dev == dev && st.st_ino == ino);
  if (same) throw OutputError(target.string() + ": is an input of this run (or its store); refusing to write over it");
  if (exists && S_ISDIR(st.st_mode)) throw OutputError(target.string() + ": is a directory");
}

// A name no other writer holds: TARGET.<random>.tmp, created exclusively and not through a symbolic link.
int createTemporary(const std::filesystem::path& target, std::filesystem::path& temp) {
  static std::atomic<unsigned> counter{0};
  std::random_device device;
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, ".%08x%04x.tmp", device(), counter.fetch_add(1) & 0xffffu);
    temp = target;
    temp += suffix;
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

}  // namespace

void protectFromOutput(const std::filesystem::path& input) {
  struct stat st {};
  const std::lock_guard<std::mutex> lock(g_protected_mutex);
  g_protected_paths.push_back(absoluteText(input));
  if (::stat(input.c_str(), &st) == 0) g_protected_ids.emplace_back(st.st_dev, st.st_ino);
}

void removeTemporariesOnSignal() {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, removeTemporariesAndReraise);
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  if (target_.empty()) throw OutputError("output file name is empty");
  refuseProtectedTarget(target_);
  const int fd = createTemporary(target_, temp_);
  if (fd < 0)
    throw OutputError(target_.string() + ": cannot create output file (" + std::strerror(errno) + " for " +
                      temp_.string() + ")");
  slot_ = claimSlot(temp_.string());
  file_ = ::fdopen(fd, "w");
  if (!file_) {
    ::close(fd);
    ::unlink(temp_.c_str());
    releaseSlot(slot_);
    throw OutputError(target_.string() + ": cannot open output stream");
  }
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) ::unlink(temp_.c_str());
  releaseSlot(slot_);
}

void AtomicFile::commit() {
  const bool write_ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const bool sync_ok = write_ok && ::fsync(::fileno(file_)) == 0;
  const int saved = errno;
  const bool close_ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!write_ok || !sync_ok || !close_ok)
    throw OutputError(target_.string() + ": write failed (" + std::strerror(saved) + ")");
  if (::rename(temp_.c_str(), target_.c_str()) != 0)
    throw OutputError(target_.string() + ": cannot rename output into place: " + std::strerror(errno));
  committed_ = true;
  releaseSlot(slot_);
  slot_ = -1;
  const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // the rename itself survives a crash
    ::close(dfd);
  }
}

}  // namespace aramis::io
