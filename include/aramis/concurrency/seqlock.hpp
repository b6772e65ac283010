#pragma once
// Single-writer seqlock for small trivially copyable values (docs/architecture.md
// "Threads"): one thread publishes, any number read the latest
// complete value without locks or allocation. The payload is kept in
// atomic words framed by the sequence counter (after H.-J. Boehm, "Can seqlocks
// get along with programming language memory models?", 2012), with release
// stores and acquire loads of the words instead of fences (free on x86; GCC's
// ThreadSanitizer does not support atomic_thread_fence), so there is no data
// race under the C++ memory model and ThreadSanitizer sees none.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace aramis::concurrency {

template <class T>
requires std::is_trivially_copyable_v<T> && std::is_default_constructible_v<T>
class Seqlock {
 public:
  Seqlock() { store(T{}); }
  explicit Seqlock(const T& initial) { store(initial); }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  // Writer side: exactly one thread may call store().
  void store(const T& value) {
    Words words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: write in progress
    // Release on every word: a reader that sees any new word also sees the odd count stored before it.
    for (std::size_t i = 0; i < kWords; ++i) data_[i].store(words[i], std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);
  }

  // Reader side: returns the latest complete value (retries while a store overlaps).
  T load() const {
    Words words{};
    for (;;) {
      const std::uint64_t before = seq_.load(std::memory_order_acquire);
      if (before & 1U) continue;
      // Acquire on every word keeps the second count load after them (and synchronises with the writer's word).
      for (std::size_t i = 0; i < kWords; ++i) words[i] = data_[i].load(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == before) break;
    }
    T value;
    std::memcpy(static_cast<void*>(&value), words.data(), sizeof(T));
    return value;
  }

  // Bounded reader for real-time threads: at most `attempts` tries; false (and `value` untouched) while a store
  // overlaps each of them. A high-priority reader must not spin on a preempted lower-priority writer.
  bool tryLoad(T& value, int attempts = 4) const {
    Words words{};
    for (int a = 0; a < attempts; ++a) {
      const std::uint64_t before = seq_.load(std::memory_order_acquire);
      if (before & 1U) continue;
      for (std::size_t i = 0; i < kWords; ++i) words[i] = data_[i].load(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) != before) continue;
      std::memcpy(static_cast<void*>(&value), words.data(), sizeof(T));
      return true;
    }
    return false;
  }

  // Completed stores, the initial value included.
  std::uint64_t version() const { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  using Words = std::array<std::uint64_t, kWords>;

  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> data_{};
};

}  // namespace aramis::concurrency
