#pragma once
// Timing of the real-time loops (docs/control.md): an absolute-deadline periodic
// timer, a loop-period histogram that never allocates after construction, and the
// scheduling request (SCHED_FIFO where permitted, SCHED_OTHER where not).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace aramis::control {

struct PeriodSummary {
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
  std::uint64_t count = 0;
};

// Loop periods in 1 microsecond bins up to `range` (longer ones share the last bin; the maximum is exact).
class PeriodHistogram {
 public:
  explicit PeriodHistogram(std::chrono::microseconds range = std::chrono::microseconds(100000));
  void add(std::chrono::nanoseconds period);
  PeriodSummary summary() const;
  std::uint64_t count() const { return count_; }
  void merge(const PeriodHistogram& other);  // same range

 private:
  double percentileMs(double p) const;
  std::vector<std::uint32_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

// Sleeps to absolute deadlines on CLOCK_MONOTONIC; wait() returns the time since the previous wake-up. When the
// loop fell more than one period behind, it resynchronises instead of bursting.
class PeriodicTimer {
 public:
  explicit PeriodicTimer(std::chrono::nanoseconds period);
  std::chrono::nanoseconds wait();
  std::chrono::nanoseconds period() const { return period_; }

 private:
  std::chrono::nanoseconds period_;
  std::int64_t next_ns_ = 0;
  std::int64_t last_ns_ = 0;
};

std::int64_t monotonicNs();

// The robot-thread period for a controller cycle: 3 ms for a 7.11 ms controller (thesis: every 3 ms for a
// 6.8-7.1 ms controller), i.e. at least two ticks per controller cycle, never below 0.5 ms.
std::chrono::nanoseconds robotThreadPeriod(std::chrono::nanoseconds controller_cycle);

// Asks for SCHED_FIFO at `priority` for the calling thread; false (and one log line) where not permitted.
bool requestFifo(int priority, const std::string& thread_name, const std::function<void(const std::string&)>& log);
// mlockall(MCL_CURRENT | MCL_FUTURE); false (and one log line) where not permitted.
bool lockMemory(const std::function<void(const std::string&)>& log);

}  // namespace aramis::control
