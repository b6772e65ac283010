#include "aramis/fluid/row_pool.hpp"

namespace aramis::fluid {

RowPool::RowPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
}

RowPool::~RowPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void RowPool::runChunk(int index) const {
  const int n = threads();
  const int rows = end_ - begin_;
  const int lo = begin_ + rows * index / n;
  const int hi = begin_ + rows * (index + 1) / n;
  for (int r = lo; r < hi; ++r) (*body_)(r);
}

void RowPool::forRows(int begin, int end, const std::function<void(int)>& body) {
  if (workers_.empty()) {
    for (int r = begin; r < end; ++r) body(r);
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    begin_ = begin;
    end_ = end;
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  runChunk(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  body_ = nullptr;
}

void RowPool::work(int index) {
  std::uint64_t seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    runChunk(index);  // body_, begin_, end_ were published under the mutex before generation_ changed
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      --pending_;
    }
    done_.notify_one();
  }
}

}  // namespace aramis::fluid
