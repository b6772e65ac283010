#include "aramis/skill/sync_network.hpp"

#include <cmath>
#include <random>

namespace aramis::skill {

ElmanNetwork::ElmanNetwork(int hidden, std::uint64_t seed) : hidden_(hidden) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto init = [&](Eigen::Index r, Eigen::Index c, double s) {
    Eigen::MatrixXd m(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) m(i, j) = s * n(rng);
    return m;
  };
  wx_ = init(hidden, 3, 0.5);
  wh_ = init(hidden, hidden, 0.3 / std::sqrt(static_cast<double>(hidden)));
  wy_ = init(3, hidden, 0.1);
  d_ = Eigen::MatrixXd::Zero(3, 3);
  b_ = Eigen::VectorXd::Zero(hidden);
  c_ = Eigen::VectorXd::Zero(3);
}

namespace {

struct Adam {
  Eigen::MatrixXd m, v;
  void step(Eigen::MatrixXd& w, const Eigen::MatrixXd& g, double lr, int t) {
    if (m.size() == 0) {
      m = Eigen::MatrixXd::Zero(w.rows(), w.cols());
      v = m;
    }
    m = 0.9 * m + 0.1 * g;
    v = 0.999 * v + 0.001 * g.cwiseProduct(g);
    const double c1 = 1.0 - std::pow(0.9, t), c2 = 1.0 - std::pow(0.999, t);
    w.array() -= lr * (m.array() / c1) / ((v.array() / c2).sqrt() + 1e-8);
  }
};

}  // namespace

double ElmanNetwork::train(const std::vector<std::vector<Eigen::Vector3d>>& inputs,
                           const std::vector<std::vector<Eigen::Vector3d>>& targets, int epochs, double lr) {
  // Normalisation: centre and one isotropic scale per side.
  std::size_t count = 0;
  in_mean_.setZero();
  out_mean_.setZero();
  for (std::size_t s = 0; s < inputs.size(); ++s)
    for (std::size_t i = 0; i < inputs[s].size(); ++i, ++count) {
      in_mean_ += inputs[s][i];
      out_mean_ += targets[s][i];
    }
  if (count == 0) return 0.0;
  in_mean_ /= static_cast<double>(count);
  out_mean_ /= static_cast<double>(count);
  double vin = 0, vout = 0;
  for (std::size_t s = 0; s < inputs.size(); ++s)
    for (std::size_t i = 0; i < inputs[s].size(); ++i) {
      vin += (inputs[s][i] - in_mean_).squaredNorm();
      vout += (targets[s][i] - out_mean_).squaredNorm();
    }
  in_scale_ = std::max(std::sqrt(vin / static_cast<double>(count)), 1e-6);
  out_scale_ = std::max(std::sqrt(vout / static_cast<double>(count)), 1e-6);
  Adam awx, awh, awy, ad, ab, ac;
  double mse = 0.0;
  for (int epoch = 1; epoch <= epochs; ++epoch) {
    Eigen::MatrixXd gwx = Eigen::MatrixXd::Zero(wx_.rows(), wx_.cols()),
                    gwh = Eigen::MatrixXd::Zero(wh_.rows(), wh_.cols());
    Eigen::MatrixXd gwy = Eigen::MatrixXd::Zero(wy_.rows(), wy_.cols()), gd = Eigen::MatrixXd::Zero(3, 3);
    Eigen::MatrixXd gb = Eigen::MatrixXd::Zero(hidden_, 1), gc = Eigen::MatrixXd::Zero(3, 1);
    mse = 0.0;
    for (std::size_t s = 0; s < inputs.size(); ++s) {
      const std::size_t n = inputs[s].size();
      std::vector<Eigen::VectorXd> h(n + 1, Eigen::VectorXd::Zero(hidden_));
      std::vector<Eigen::Vector3d> x(n), dy(n);
      for (std::size_t t = 0; t < n; ++t) {
        x[t] = (inputs[s][t] - in_mean_) / in_scale_;
        h[t + 1] = (wx_ * x[t] + wh_ * h[t] + b_).array().tanh();
        const Eigen::Vector3d y = wy_ * h[t + 1] + d_ * x[t] + c_;
        const Eigen::Vector3d e = y - (targets[s][t] - out_mean_) / out_scale_;
        mse += e.squaredNorm();
        dy[t] = 2.0 * e / static_cast<double>(count);
      }
      Eigen::VectorXd dh_next = Eigen::VectorXd::Zero(hidden_);
      for (std::size_t t = n; t-- > 0;) {
        gwy += dy[t] * h[t + 1].transpose();
        gd += dy[t] * x[t].transpose();
        gc += dy[t];
        const Eigen::VectorXd dh = wy_.transpose() * dy[t] + dh_next;
        const Eigen::VectorXd dz = dh.array() * (1.0 - h[t + 1].array().square());
        gwx += dz * x[t].transpose();
        gwh += dz * h[t].transpose();
        gb += dz;
        dh_next = wh_.transpose() * dz;
      }
    }
    awx.step(wx_, gwx, lr, epoch);
    awh.step(wh_, gwh, lr, epoch);
    awy.step(wy_, gwy, lr, epoch);
    ad.step(d_, gd, lr, epoch);
    Eigen::MatrixXd bm = b_, cm = c_;
    ab.step(bm, gb, lr, epoch);
    ac.step(cm, gc, lr, epoch);
    b_ = bm.col(0);
    c_ = cm.col(0);
  }
  return std::sqrt(mse / static_cast<double>(count)) * out_scale_;
}

std::vector<Eigen::Vector3d> ElmanNetwork::predict(const std::vector<Eigen::Vector3d>& inputs) const {
  std::vector<Eigen::Vector3d> out;
  Eigen::VectorXd h = Eigen::VectorXd::Zero(hidden_);
  for (const Eigen::Vector3d& p : inputs) {
    const Eigen::Vector3d x = (p - in_mean_) / in_scale_;
    h = (wx_ * x + wh_ * h + b_).array().tanh();
    out.emplace_back(Eigen::Vector3d(wy_ * h + d_ * x + c_) * out_scale_ + out_mean_);
  }
  return out;
}

namespace {
nlohmann::json matrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}
Eigen::MatrixXd matrixFrom(const nlohmann::json& j) {
  const auto rows = static_cast<Eigen::Index>(j.size());
  const auto cols = rows ? static_cast<Eigen::Index>(j[0].size()) : 0;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index k = 0; k < cols; ++k)
      m(i, k) = j[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)].get<double>();
  return m;
}
}  // namespace

nlohmann::json ElmanNetwork::toJson() const {
  return {{"hidden", hidden_},
          {"wx", matrixJson(wx_)},
          {"wh", matrixJson(wh_)},
          {"wy", matrixJson(wy_)},
          {"d", matrixJson(d_)},
          {"b", matrixJson(b_)},
          {"c", matrixJson(c_)},
          {"in_mean", {in_mean_.x(), in_mean_.y(), in_mean_.z()}},
          {"out_mean", {out_mean_.x(), out_mean_.y(), out_mean_.z()}},
          {"in_scale", in_scale_},
          {"out_scale", out_scale_}};
}

ElmanNetwork ElmanNetwork::fromJson(const nlohmann::json& j) {
  ElmanNetwork n;
  n.hidden_ = j.at("hidden").get<int>();
  n.wx_ = matrixFrom(j.at("wx"));
  n.wh_ = matrixFrom(j.at("wh"));
  n.wy_ = matrixFrom(j.at("wy"));
  n.d_ = matrixFrom(j.at("d"));
  n.b_ = matrixFrom(j.at("b")).col(0);
  n.c_ = matrixFrom(j.at("c")).col(0);
  const auto im = j.at("in_mean").get<std::vector<double>>(), om = j.at("out_mean").get<std::vector<double>>();
  n.in_mean_ = Eigen::Vector3d(im[0], im[1], im[2]);
  n.out_mean_ = Eigen::Vector3d(om[0], om[1], om[2]);
  n.in_scale_ = j.at("in_scale").get<double>();
  n.out_scale_ = j.at("out_scale").get<double>();
  return n;
}

}  // namespace aramis::skill
