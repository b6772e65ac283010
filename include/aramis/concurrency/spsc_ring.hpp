#pragma once
// Bounded single-producer single-consumer ring (wait-free on both ends). One
// thread calls tryPush, one other thread calls tryPop/drain; neither ever
// blocks or allocates after construction, so a real-time loop can hand data to
// a slower consumer (thesis 3.4.1: recording never disturbs the control loop).
//
// Memory model: the producer owns head_, the consumer owns tail_. The producer
// writes the slot, then publishes it with a release store of head_; the
// consumer's acquire load of head_ makes the slot contents visible. Symmetric
// for freeing a slot through tail_. Each index lives on its own cache line, and
// each side keeps a cached copy of the other's index to avoid sharing traffic.
#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <type_traits>

namespace aramis::concurrency {

template <class T>
class SpscRing {
  static_assert(std::is_nothrow_copy_assignable_v<T> || std::is_nothrow_move_assignable_v<T>,
                "SpscRing elements must be nothrow assignable");

 public:
  // Holds up to `capacity` elements (rounded up to a power of two).
  explicit SpscRing(std::size_t capacity) : mask_(roundUp(capacity) - 1), slots_(new T[mask_ + 1]) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const { return mask_ + 1; }

  // Producer side. False (and nothing stored) when the ring is full.
  bool tryPush(const T& value) noexcept {
    const std::size_t head = head_.value.load(std::memory_order_relaxed);
    if (head - cached_tail_ > mask_) {
      cached_tail_ = tail_.value.load(std::memory_order_acquire);
      if (head - cached_tail_ > mask_) return false;
    }
    slots_[head & mask_] = value;
    head_.value.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. Empty optional when nothing is queued.
  std::optional<T> tryPop() noexcept {
    const std::size_t tail = tail_.value.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.value.load(std::memory_order_acquire);
      if (tail == cached_head_) return std::nullopt;
    }
    std::optional<T> out(std::move(slots_[tail & mask_]));
    tail_.value.store(tail + 1, std::memory_order_release);
    return out;
  }

  // Consumer side: passes up to `max` queued elements to sink(const T&) in
  // order, frees their slots in one release store, returns how many.
  template <class Sink>
  std::size_t drain(Sink&& sink, std::size_t max) {
    const std::size_t tail = tail_.value.load(std::memory_order_relaxed);
    cached_head_ = head_.value.load(std::memory_order_acquire);
    std::size_t n = cached_head_ - tail;
    if (n > max) n = max;
    for (std::size_t i = 0; i < n; ++i) sink(slots_[(tail + i) & mask_]);
    tail_.value.store(tail + n, std::memory_order_release);
    return n;
  }

  // Approximate fill level, callable from either side (exact when called by
  // one side while the other is idle).
  std::size_t size() const noexcept {
    const std::size_t tail = tail_.value.load(std::memory_order_acquire);
    const std::size_t head = head_.value.load(std::memory_order_acquire);
    return head - tail;
  }

 private:
  static std::size_t roundUp(std::size_t n) {
    if (n < 2) n = 2;
    if (n > (std::size_t{1} << 40)) throw std::invalid_argument("SpscRing capacity too large");
    std::size_t p = 1;
    while (p < n) p <<= 1U;
    return p;
  }

  static constexpr std::size_t kLine = 64;
  struct alignas(kLine) Index {
    std::atomic<std::size_t> value{0};
  };

  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  Index head_;                                  // written by the producer
  Index tail_;                                  // written by the consumer
  alignas(kLine) std::size_t cached_tail_ = 0;  // producer's copy of tail_
  alignas(kLine) std::size_t cached_head_ = 0;  // consumer's copy of head_
};

}  // namespace aramis::concurrency
