#pragma once
// Waiting for a condition that another thread or process makes true, without a fixed sleep.
#include <chrono>
#include <thread>

namespace aramis::test {

// Polls pred every 2 ms until it holds or the timeout passes; returns its last value.
template <class Pred>
bool waitFor(Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return pred();
}

}  // namespace aramis::test
