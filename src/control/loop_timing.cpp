#include "aramis/control/loop_timing.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <ctime>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace aramis::control {

PeriodHistogram::PeriodHistogram(std::chrono::microseconds range)
    : bins_(static_cast<std::size_t>(std::max<std::int64_t>(range.count(), 1)), 0U) {}

void PeriodHistogram::add(std::chrono::nanoseconds period) {
  const std::int64_t ns = std::max<std::int64_t>(period.count(), 0);
  const auto bin = std::min(static_cast<std::size_t>(ns / 1000), bins_.size() - 1);
  ++bins_[bin];
  ++count_;
  max_ns_ = std::max(max_ns_, ns);
}

void PeriodHistogram::merge(const PeriodHistogram& other) {
  const std::size_t n = std::min(bins_.size(), other.bins_.size());
  for (std::size_t i = 0; i < n; ++i) bins_[i] += other.bins_[i];
  count_ += other.count_;
  max_ns_ = std::max(max_ns_, other.max_ns_);
}

double PeriodHistogram::percentileMs(double p) const {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return (static_cast<double>(i) + 0.5) * 1e-3;
  }
  return static_cast<double>(max_ns_) * 1e-6;
}

PeriodSummary PeriodHistogram::summary() const {
  return {percentileMs(0.50), percentileMs(0.99), static_cast<double>(max_ns_) * 1e-6, count_};
}

std::int64_t monotonicNs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

PeriodicTimer::PeriodicTimer(std::chrono::nanoseconds period) : period_(period) {
  last_ns_ = monotonicNs();
  next_ns_ = last_ns_ + period_.count();
}

std::chrono::nanoseconds PeriodicTimer::wait() {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(next_ns_ / 1000000000LL);
  ts.tv_nsec = static_cast<long>(next_ns_ % 1000000000LL);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  const std::int64_t now = monotonicNs();
  const std::chrono::nanoseconds elapsed(now - last_ns_);
  last_ns_ = now;
  next_ns_ += period_.count();
  if (now - next_ns_ > period_.count()) next_ns_ = now + period_.count();
  return elapsed;
}

std::chrono::nanoseconds robotThreadPeriod(std::chrono::nanoseconds controller_cycle) {
  // Rounded to 0.1 ms.
  const long long tenths = std::llround(static_cast<double>(controller_cycle.count()) * 3.0 / 7.11 / 1e5);
  const auto p = std::chrono::nanoseconds(tenths * 100000LL);
  return std::max(p, std::chrono::nanoseconds(500000));
}

bool requestFifo(int priority, const std::string& thread_name, const std::function<void(const std::string&)>& log) {
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp);
  if (rc == 0) return true;
  if (log)
    log("thread " + thread_name + ": SCHED_FIFO priority " + std::to_string(priority) + " not permitted (" +
        std::strerror(rc) + "); running SCHED_OTHER");
  return false;
}

bool lockMemory(const std::function<void(const std::string&)>& log) {
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
  // The sanitizers' shadow memory spans terabytes of reserved address space: never lock it.
  if (log) log("mlockall skipped in a sanitizer build; memory stays pageable");
  return false;
#endif
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
  if (log) log(std::string("mlockall not permitted (") + std::strerror(errno) + "); memory stays pageable");
  return false;
}

}  // namespace aramis::control
