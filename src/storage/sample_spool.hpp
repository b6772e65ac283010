#pragma once
// Internal: the recorder's local spool, an append-only file of fixed-size
// sample records that keeps every batch the store could not take. Each append
// is written whole and fsync'd before it counts as kept; a failed append is cut
// back to the previous length so that the file never holds a torn record.
// Private to one running recorder (native byte order, not an exchange format).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/storage/store.hpp"

namespace aramis::storage {

class SampleSpool {
 public:
  explicit SampleSpool(std::filesystem::path path) : path_(std::move(path)) {}
  ~SampleSpool();
  SampleSpool(const SampleSpool&) = delete;
  SampleSpool& operator=(const SampleSpool&) = delete;

  // Appends and fsyncs; throws StoreError(kIo) naming the file and the reason (nothing kept then).
  void append(const SampleRow* rows, std::size_t count);
  // Reads records [first, first + max) (fewer at the end).
  std::vector<SampleRow> read(std::size_t first, std::size_t max);
  // Empties the file (after its contents are stored); throws StoreError(kIo).
  void clear();
  std::size_t count() const { return count_; }
  const std::filesystem::path& path() const { return path_; }
  // Removes the file when it is empty.
  void removeIfEmpty();

 private:
  void open();
  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t count_ = 0;
};

}  // namespace aramis::storage
