// SpscRing: FIFO order and capacity against a std::deque reference on random
// push/pop sequences, and a two-thread stress test (run under TSan too) in
// which every pushed value arrives exactly once and in order.
#include "aramis/concurrency/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <thread>

#include "test_support.hpp"

using aramis::concurrency::SpscRing;

TEST(SpscRing, CapacityIsRoundedUpToAPowerOfTwo) {
  EXPECT_EQ(SpscRing<int>(1).capacity(), 2U);
  EXPECT_EQ(SpscRing<int>(5).capacity(), 8U);
  EXPECT_EQ(SpscRing<int>(1024).capacity(), 1024U);
}

TEST(SpscRing, MatchesADequeOnRandomOperations) {
  aramis::test::Random rnd(31);
  for (int round = 0; round < 200; ++round) {
    SpscRing<long> ring(static_cast<std::size_t>(rnd.uniform(1, 70)));
    std::deque<long> ref;
    long next = 0;
    for (int op = 0; op < 2000; ++op) {
      const double u = rnd.uniform(0.0, 1.0);
      if (u < 0.5) {
        const bool pushed = ring.tryPush(next);
        ASSERT_EQ(pushed, ref.size() < ring.capacity());
        if (pushed) ref.push_back(next);
        ++next;
      } else if (u < 0.8) {
        const auto v = ring.tryPop();
        ASSERT_EQ(v.has_value(), !ref.empty());
        if (v) {
          ASSERT_EQ(*v, ref.front());
          ref.pop_front();
        }
      } else {
        const auto max = static_cast<std::size_t>(rnd.uniform(0, 20));
        std::vector<long> got;
        const std::size_t n = ring.drain([&](const long& x) { got.push_back(x); }, max);
        ASSERT_EQ(n, std::min(max, ref.size()));
        for (long x : got) {
          ASSERT_EQ(x, ref.front());
          ref.pop_front();
        }
      }
      ASSERT_EQ(ring.size(), ref.size());
    }
  }
}

TEST(SpscRing, TwoThreadsHandOverEveryValueOnceAndInOrder) {
  struct Item {
    std::uint64_t seq;
    std::uint64_t check;  // a second word written by the producer, checked by the consumer
  };
  constexpr std::uint64_t kCount = 300'000;
  SpscRing<Item> ring(1024);
  std::uint64_t full = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount;) {
      if (ring.tryPush({i, i * 2654435761ULL})) {
        ++i;
      } else {
        ++full;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0, bad = 0;
  while (expected < kCount) {
    ring.drain(
        [&](const Item& it) {
          if (it.seq != expected || it.check != it.seq * 2654435761ULL) ++bad;
          ++expected;
        },
        1U + (expected % 97));
    if (auto one = ring.tryPop()) {
      if (one->seq != expected || one->check != one->seq * 2654435761ULL) ++bad;
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_EQ(expected, kCount);
  EXPECT_FALSE(ring.tryPop().has_value());
  RecordProperty("producer_found_full", std::to_string(full));
}
