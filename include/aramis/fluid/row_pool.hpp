#pragma once
// A fixed pool of worker threads that runs one loop over grid rows at a time (parallel-for). Rows are split
// into contiguous, equal chunks in a fixed order, so every row is computed by the same arithmetic whatever
// the thread count; callers that reduce (sums, maxima) keep one value per row and combine the rows in order,
// which makes results bit-identical for 1 and N threads.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace aramis::fluid {

class RowPool {
 public:
  // threads <= 1 runs everything on the calling thread.
  explicit RowPool(int threads = 1);
  ~RowPool();
  RowPool(const RowPool&) = delete;
  RowPool& operator=(const RowPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // body(row) for every row in [begin, end); returns when all rows are done.
  void forRows(int begin, int end, const std::function<void(int)>& body);

 private:
  void work(int index);
  void runChunk(int index) const;

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  const std::function<void(int)>* body_ = nullptr;  // guarded by mutex_ when published
  int begin_ = 0, end_ = 0;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace aramis::fluid
