#pragma once
// The recurrent alternative for synchronized motion (thesis 5.7.3, Gebhardt): a small
// Elman network, h_t = tanh(Wx x_t + Wh h_{t-1} + b), y_t = Wy h_t + D x_t + c, mapping
// the partner's (2d primitive's) points to this track's points. Trained in C++ by
// back-propagation through time with Adam; deterministic for a given seed.
#include <Eigen/Dense>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace aramis::skill {

class ElmanNetwork {
 public:
  ElmanNetwork() = default;
  ElmanNetwork(int hidden, std::uint64_t seed);

  // Fits the network to sequences of (input, target) points; returns the final training RMS (mm).
  double train(const std::vector<std::vector<Eigen::Vector3d>>& inputs,
               const std::vector<std::vector<Eigen::Vector3d>>& targets, int epochs, double learning_rate);
  std::vector<Eigen::Vector3d> predict(const std::vector<Eigen::Vector3d>& inputs) const;

  nlohmann::json toJson() const;
  static ElmanNetwork fromJson(const nlohmann::json& j);

 private:
  int hidden_ = 0;
  Eigen::MatrixXd wx_, wh_, wy_, d_;
  Eigen::VectorXd b_, c_;
  Eigen::Vector3d in_mean_ = Eigen::Vector3d::Zero(), out_mean_ = Eigen::Vector3d::Zero();
  double in_scale_ = 1.0, out_scale_ = 1.0;
};

}  // namespace aramis::skill
