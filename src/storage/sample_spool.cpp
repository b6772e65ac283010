#include "sample_spool.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <type_traits>

namespace aramis::storage {

namespace {

static_assert(std::is_trivially_copyable_v<SampleRow>, "spool records are raw SampleRow bytes");
constexpr std::size_t kRecord = sizeof(SampleRow);

[[noreturn]] void ioError(const std::filesystem::path& path, const std::string& what, int err) {
  throw StoreError(StoreError::Kind::kIo,
                   "recorder spool " + path.string() + ": " + what + ": " + std::strerror(err) +
                       (err == ENOSPC || err == EFBIG || err == EDQUOT ? " (the disk for the spool is full)" : ""));
}

}  // namespace

SampleSpool::~SampleSpool() {
  if (fd_ >= 0) ::close(fd_);
}

void SampleSpool::open() {
  if (fd_ >= 0) return;
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd_ < 0) ioError(path_, "cannot open", errno);
  // A spool left by an earlier recorder of the same path is not ours: start empty.
  if (::ftruncate(fd_, 0) != 0 && errno != EINVAL) ioError(path_, "cannot empty", errno);
  count_ = 0;
}

void SampleSpool::append(const SampleRow* rows, std::size_t count) {
  if (count == 0) return;
  open();
  const auto bytes = reinterpret_cast<const char*>(rows);
  const std::size_t total = count * kRecord;
  const auto offset = static_cast<off_t>(count_ * kRecord);
  std::size_t done = 0;
  int err = 0;
  while (done < total) {
    const ssize_t n = ::pwrite(fd_, bytes + done, total - done, offset + static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (err == 0 && ::fsync(fd_) != 0 && errno != EINVAL) err = errno;
  if (err != 0) {
    [[maybe_unused]] const int cut = ::ftruncate(fd_, offset);  // back to the last whole record
    ioError(path_, "cannot append " + std::to_string(count) + " samples", err);
  }
  count_ += count;
}

std::vector<SampleRow> SampleSpool::read(std::size_t first, std::size_t max) {
  std::vector<SampleRow> out;
  if (first >= count_) return out;
  const std::size_t n = std::min(max, count_ - first);
  out.resize(n);
  const auto bytes = reinterpret_cast<char*>(out.data());
  const std::size_t total = n * kRecord;
  std::size_t done = 0;
  while (done < total) {
    const ssize_t r = ::pread(fd_, bytes + done, total - done, static_cast<off_t>(first * kRecord + done));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) ioError(path_, "cannot read back", r < 0 ? errno : EIO);
    done += static_cast<std::size_t>(r);
  }
  return out;
}

void SampleSpool::clear() {
  if (fd_ < 0) return;
  if (::ftruncate(fd_, 0) != 0 && errno != EINVAL) ioError(path_, "cannot empty", errno);
  if (::fsync(fd_) != 0 && errno != EINVAL) ioError(path_, "cannot sync", errno);
  count_ = 0;
}

void SampleSpool::removeIfEmpty() {
  if (fd_ < 0 || count_ != 0) return;
  ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  if (std::filesystem::is_regular_file(path_, ec)) std::filesystem::remove(path_, ec);
}

}  // namespace aramis::storage
