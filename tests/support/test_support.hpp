#pragma once
// Shared helpers for property tests: a seeded generator (ARAMIS_TEST_SEED
// overrides the default so a failure can be replayed) and random samples.
#include <cstdlib>
#include <random>

#include "aramis/kinematics/dh_chain.hpp"

namespace aramis::test {

inline std::uint64_t testSeed() {
  const char* s = std::getenv("ARAMIS_TEST_SEED");
  return s ? std::strtoull(s, nullptr, 10) : 20261213ULL;
}

class Random {
 public:
  explicit Random(std::uint64_t salt = 0) : gen_(testSeed() ^ (salt * 0x9E3779B97F4A7C15ULL)) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  kinematics::Vector3 unitVector() {
    std::normal_distribution<double> n(0.0, 1.0);
    kinematics::Vector3 v(n(gen_), n(gen_), n(gen_));
    return v.normalized();
  }
  kinematics::Quaternion rotation() {
    std::normal_distribution<double> n(0.0, 1.0);
    kinematics::Quaternion q(n(gen_), n(gen_), n(gen_), n(gen_));
    return q.normalized();
  }
  kinematics::Joints jointsWithin(const kinematics::DhChain& chain, double margin_rad = 0.0) {
    kinematics::Joints q;
    for (int i = 0; i < kinematics::kRobotDof; ++i)
      q[i] = uniform(chain.limits(i).min_rad + margin_rad, chain.limits(i).max_rad - margin_rad);
    return q;
  }
  std::mt19937_64& engine() { return gen_; }

 private:
  std::mt19937_64 gen_;
};

inline constexpr int kPropertyCases = 10000;
inline constexpr double kPositionTolMm = 1e-6;
inline constexpr double kAngleTolRad = 1e-8;

}  // namespace aramis::test
