// Seqlock: a reader never sees a torn value (every field of a published value
// carries the same stamp), sees stamps that never go backwards, and eventually
// sees the last value. Run under ThreadSanitizer by the test command.
#include "aramis/concurrency/seqlock.hpp"

#include <gtest/gtest.h>

#include <thread>

using aramis::concurrency::Seqlock;

namespace {

struct Stamped {
  std::uint64_t stamp = 0;
  double values[9] = {};
  std::uint32_t tail = 0;
};

Stamped make(std::uint64_t stamp) {
  Stamped s;
  s.stamp = stamp;
  for (double& v : s.values) v = static_cast<double>(stamp) * 0.5;
  s.tail = static_cast<std::uint32_t>(stamp * 3);
  return s;
}

bool consistent(const Stamped& s) {
  for (double v : s.values)
    if (v != static_cast<double>(s.stamp) * 0.5) return false;
  return s.tail == static_cast<std::uint32_t>(s.stamp * 3);
}

}  // namespace

TEST(Seqlock, SingleThreadReadsWhatWasStored) {
  Seqlock<Stamped> lock;
  EXPECT_EQ(lock.load().stamp, 0U);
  for (std::uint64_t i = 1; i < 100; ++i) {
    lock.store(make(i));
    const Stamped got = lock.load();
    EXPECT_EQ(got.stamp, i);
    EXPECT_TRUE(consistent(got));
  }
}

TEST(Seqlock, ConcurrentReadersNeverSeeTornOrOlderValues) {
  constexpr std::uint64_t kWrites = 200000;
  Seqlock<Stamped> lock;
  std::atomic<bool> done{false};
  std::atomic<int> torn{0}, backwards{0};
  auto reader = [&] {
    std::uint64_t last = 0;
    while (!done.load(std::memory_order_acquire)) {
      const Stamped s = lock.load();
      if (!consistent(s)) torn.fetch_add(1);
      if (s.stamp < last) backwards.fetch_add(1);
      last = s.stamp;
    }
  };
  std::thread r1(reader), r2(reader);
  for (std::uint64_t i = 1; i <= kWrites; ++i) lock.store(make(i));
  done.store(true, std::memory_order_release);
  r1.join();
  r2.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(backwards.load(), 0);
  EXPECT_EQ(lock.load().stamp, kWrites);
}
