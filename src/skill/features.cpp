#include "aramis/skill/features.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "aramis/skill/sync_network.hpp"

namespace aramis::skill {

namespace {

using Vec = Eigen::Vector3d;

nlohmann::json vec(const Vec& v) { return {v.x(), v.y(), v.z()}; }
Vec vecFrom(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }
nlohmann::json quat(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Eigen::Quaterniond quatFrom(const nlohmann::json& j) {
  return Eigen::Quaterniond(j[0].get<double>(), j[1].get<double>(), j[2].get<double>(), j[3].get<double>());
}

double rmsOf(const std::vector<Vec>& a, const std::vector<Vec>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
  return a.empty() ? 0.0 : std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace

SimilarityFit fitSimilarity(const std::vector<Vec>& from, const std::vector<Vec>& to) {
  SimilarityFit fit;
  const auto n = static_cast<double>(from.size());
  if (from.empty()) return fit;
  Vec mf = Vec::Zero(), mt = Vec::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mf += from[i];
    mt += to[i];
  }
  mf /= n;
  mt /= n;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  double sigma2 = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    c += (to[i] - mt) * (from[i] - mf).transpose();  // eq. 5.16
    sigma2 += (from[i] - mf).squaredNorm();
  }
  c /= n;
  sigma2 /= n;  // eq. 5.18
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) s(2, 2) = -1;  // the sign of s3
  fit.rotation = svd.matrixU() * s * svd.matrixV().transpose();                     // eq. 5.19
  const Vec& sv = svd.singularValues();
  fit.scale = sigma2 > 0 ? (sv(0) + sv(1) + s(2, 2) * sv(2)) / sigma2 : 1.0;  // eq. 5.18
  fit.translation = mt - fit.scale * fit.rotation * mf;                       // eq. 5.20
  std::vector<Vec> mapped;
  mapped.reserve(from.size());
  for (const Vec& p : from) mapped.emplace_back(fit.scale * fit.rotation * p + fit.translation);
  fit.rms = rmsOf(mapped, to);
  return fit;
}

AffineFit fitAffine(const std::vector<Vec>& from, const std::vector<Vec>& to) {
  AffineFit fit;
  const auto n = static_cast<Eigen::Index>(from.size());
  if (n < 4) {
    const SimilarityFit s = fitSimilarity(from, to);
    fit.map.leftCols<3>() = s.scale * s.rotation;
    fit.map.col(3) = s.translation;
    fit.rms = s.rms;
    return fit;
  }
  Eigen::MatrixXd a(n, 4), b(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    a.row(i) << from[static_cast<std::size_t>(i)].transpose(), 1.0;
    b.row(i) = to[static_cast<std::size_t>(i)].transpose();
  }
  // Minimum-norm least squares: planar primitives leave one direction free.
  const Eigen::MatrixXd x = a.completeOrthogonalDecomposition().solve(b);  // 4x3
  fit.map = x.transpose();
  std::vector<Vec> mapped;
  mapped.reserve(from.size());
  for (const Vec& p : from) mapped.push_back(fit.apply(p));
  fit.rms = rmsOf(mapped, to);
  return fit;
}

namespace {

struct Local {
  const Eigen::Isometry3d task_T_basis;
  Vec p(const Vec& basis) const { return task_T_basis * basis; }
  Eigen::Quaterniond q(const Eigen::Quaterniond& basis) const {
    return Eigen::Quaterniond(task_T_basis.linear() * basis.toRotationMatrix()).normalized();
  }
  Vec dir(const Vec& basis) const { return task_T_basis.linear() * basis; }
};

nlohmann::json pose(const Local& l, const Signal& s, double t) {
  const std::size_t i = s.index(t);
  return {{"p", vec(l.p(s.p[i]))}, {"q", quat(l.q(s.q[i]))}};
}

std::vector<double> eventTimes(const Prepared& demo, int track, double t0, double t1) {
  std::vector<double> out;
  for (const Event& e : demo.events.at(track))
    if (e.t > t0 && e.t < t1) out.push_back(e.t);
  return out;
}

std::vector<Vec> localPath(const Local& l, const Prepared& demo, int track, double t0, double t1, int n) {
  std::vector<Vec> pts = smoothPath(demo.signals.at(track), t0, t1, eventTimes(demo, track, t0, t1), n);
  for (Vec& p : pts) p = l.p(p);
  return pts;
}

nlohmann::json similarityJson(const SimilarityFit& s) {
  nlohmann::json r = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r.push_back(s.rotation(i, k));
  return {{"scale", s.scale}, {"rotation", r}, {"translation", vec(s.translation)}, {"rms_mm", s.rms}};
}

nlohmann::json affineJson(const AffineFit& a) {
  nlohmann::json m = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) m.push_back(a.map(i, k));
  return {{"map", m}, {"rms_mm", a.rms}};
}

std::vector<Vec> pointsFrom(const nlohmann::json& j) {
  std::vector<Vec> out;
  for (const auto& p : j) out.push_back(vecFrom(p));
  return out;
}

nlohmann::json pointsJson(const std::vector<Vec>& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec& p : pts) a.push_back(vec(p));
  return a;
}

// Affine map against the recurrent network on held-out data: the last quarter of every
// sequence is held out (with several demonstrations, the last demonstration as a whole).
nlohmann::json syncMapping(const std::vector<std::vector<Vec>>& from, const std::vector<std::vector<Vec>>& to) {
  std::vector<Vec> all_f, all_t;
  for (std::size_t s = 0; s < from.size(); ++s) {
    all_f.insert(all_f.end(), from[s].begin(), from[s].end());
    all_t.insert(all_t.end(), to[s].begin(), to[s].end());
  }
  nlohmann::json out;
  out["similarity"] = similarityJson(fitSimilarity(all_f, all_t));
  const AffineFit affine = fitAffine(all_f, all_t);
  out["affine"] = affineJson(affine);
  std::vector<std::vector<Vec>> train_f, train_t, test_f, test_t;
  if (from.size() > 1) {
    train_f.assign(from.begin(), from.end() - 1);
    train_t.assign(to.begin(), to.end() - 1);
    test_f = {from.back()};
    test_t = {to.back()};
  } else {
    const std::size_t cut = from[0].size() * 3 / 4;
    train_f = {std::vector<Vec>(from[0].begin(), from[0].begin() + static_cast<std::ptrdiff_t>(cut))};
    train_t = {std::vector<Vec>(to[0].begin(), to[0].begin() + static_cast<std::ptrdiff_t>(cut))};
    test_f = {from[0]};
    test_t = {to[0]};
  }
  std::vector<Vec> tf, tt;
  for (std::size_t s = 0; s < train_f.size(); ++s) {
    tf.insert(tf.end(), train_f[s].begin(), train_f[s].end());
    tt.insert(tt.end(), train_t[s].begin(), train_t[s].end());
  }
  const AffineFit held_affine = fitAffine(tf, tt);
  ElmanNetwork net(8, 20261213);
  net.train(train_f, train_t, 300, 0.01);
  // Held-out errors over the points not trained on (the network runs over the whole sequence for its state).
  double e_aff = 0, e_rnn = 0;
  std::size_t count = 0;
  for (std::size_t s = 0; s < test_f.size(); ++s) {
    const std::vector<Vec> pred = net.predict(test_f[s]);
    const std::size_t first = from.size() > 1 ? 0 : from[0].size() * 3 / 4;
    for (std::size_t i = first; i < test_f[s].size(); ++i, ++count) {
      e_aff += (held_affine.apply(test_f[s][i]) - test_t[s][i]).squaredNorm();
      e_rnn += (pred[i] - test_t[s][i]).squaredNorm();
    }
  }
  e_aff = std::sqrt(e_aff / static_cast<double>(std::max<std::size_t>(count, 1)));
  e_rnn = std::sqrt(e_rnn / static_cast<double>(std::max<std::size_t>(count, 1)));
  out["heldout_rms_mm"] = {{"affine", e_aff}, {"rnn", e_rnn}};
  const bool use_rnn = e_rnn < e_aff;
  out["mapping"] = use_rnn ? "rnn" : "affine";
  if (use_rnn) {
    ElmanNetwork full(8, 20261213);
    full.train(from, to, 300, 0.01);
    out["rnn"] = full.toJson();
  }
  return out;
}

}  // namespace

nlohmann::json extractFeatures(const Task& task, const Prepared& demo, const PrimitiveSpan& prim,
                               const std::vector<PrimitiveSpan>& all) {
  const Local l{demo.basis_T_task.inverse()};
  const Signal& s = demo.signals.at(prim.id.track);
  const int n = task.thresholds.resample_points;
  nlohmann::json f;
  f["tasklet"] = prim.id.str();
  f["type"] = toString(prim.type);
  f["t0"] = prim.t0;
  f["t1"] = prim.t1;
  f["motion_t0"] = prim.motion_t0;
  f["duration_s"] = prim.t1 - prim.motion_t0;
  f["start"] = pose(l, s, prim.motion_t0);
  f["end"] = pose(l, s, prim.t1);
  f["grip_start"] = s.grip[s.index(prim.motion_t0)];
  switch (prim.type) {
    case TaskletType::kForce: {
      Vec peak = Vec::Zero();
      for (std::size_t i = s.index(prim.motion_t0); i <= s.index(prim.t1); ++i)
        if (s.f[i].norm() > peak.norm()) peak = s.f[i];
      // The force just before the gripper opened.
      const Vec at_open = s.f[s.index(prim.t1 - 2 * s.dt)];
      f["peak_force"] = vec(l.dir(peak));
      f["peak_force_n"] = peak.norm();
      f["force_at_open"] = vec(l.dir(at_open));
      break;
    }
    case TaskletType::k2d: {
      const std::vector<Vec> pts = localPath(l, demo, prim.id.track, prim.motion_t0, prim.t1, n);
      std::vector<Vec> raw;
      for (std::size_t i = s.index(prim.motion_t0); i <= s.index(prim.t1); ++i) raw.push_back(l.p(s.p[i]));
      const PlaneFit plane = fitPlane(raw);
      const Vec u = (pts.back() - pts.front()).norm() > 1e-6
                        ? Vec((pts.back() - pts.front()) - (pts.back() - pts.front()).dot(plane.normal) * plane.normal)
                        : plane.normal.unitOrthogonal();
      const Vec ux = u.norm() > 1e-9 ? u.normalized() : plane.normal.unitOrthogonal();
      const Vec vy = plane.normal.cross(ux);
      nlohmann::json path = nlohmann::json::array(), speed = nlohmann::json::array();
      const double dt = (prim.t1 - prim.motion_t0) / (n - 1);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Vec d = pts[i] - plane.centroid;
        path.push_back({d.dot(ux), d.dot(vy)});
        const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, pts.size() - 1);
        speed.push_back((pts[b] - pts[a]).norm() / (static_cast<double>(b - a) * dt));
      }
      f["plane"] = {{"centroid", vec(plane.centroid)},
                    {"normal", vec(plane.normal)},
                    {"u", vec(ux)},
                    {"v", vec(vy)},
                    {"rms_mm", plane.rms}};
      f["path2d"] = path;
      f["speed_mm_s"] = speed;
      f["points"] = pointsJson(pts);
      break;
    }
    case TaskletType::kSync: {
      const PrimitiveSpan* partner = nullptr;
      for (const PrimitiveSpan& p : all)
        if (prim.id.track != p.id.track && task.taskletAt(prim.id).partner == p.id) partner = &p;
      if (!partner) break;
      // Both resampled over the same interval with the same number of points (eq. 5.15).
      const double t0 = partner->motion_t0, t1 = prim.t1;
      const std::vector<Vec> from = localPath(l, demo, partner->id.track, t0, t1, n);
      const std::vector<Vec> to = localPath(l, demo, prim.id.track, t0, t1, n);
      f["partner"] = partner->id.str();
      f["partner_points"] = pointsJson(from);
      f["points"] = pointsJson(to);
      f.update(syncMapping({from}, {to}));
      break;
    }
    case TaskletType::kLinear:
    case TaskletType::kRelease: break;
  }
  return f;
}

nlohmann::json combineKnowledge(const Task& task, const std::vector<DemoFeatures>& demos) {
  nlohmann::json out;
  out["schema"] = "aramis.knowledge/1";
  out["task"] = task.name;
  out["demonstrations"] = demos.size();
  nlohmann::json tasklets = nlohmann::json::object();
  for (const TrackDef& t : task.tracks) {
    if (!t.learned) continue;
    for (const TaskletDef& d : t.tasklets) {
      std::vector<const nlohmann::json*> fs;
      for (const DemoFeatures& demo : demos)
        if (const auto it = demo.find(d.id.str()); it != demo.end()) fs.push_back(&it->second);
      if (fs.empty()) continue;
      nlohmann::json k;
      k["type"] = toString(d.type);
      k["from_demonstrations"] = fs.size();
      if (d.type == TaskletType::k2d) {
        // One demonstration (thesis 6.2): averaging would break the dependencies between 2d primitives.
        const nlohmann::json* best =
            *std::min_element(fs.begin(), fs.end(), [](const nlohmann::json* a, const nlohmann::json* b) {
              return a->at("plane").at("rms_mm").get<double>() < b->at("plane").at("rms_mm").get<double>();
            });
        k.update(*best);
      } else if (d.type == TaskletType::kSync) {
        std::vector<std::vector<Vec>> from, to;
        for (const auto* f : fs)
          if (f->contains("points") && f->contains("partner_points")) {
            from.push_back(pointsFrom(f->at("partner_points")));
            to.push_back(pointsFrom(f->at("points")));
          }
        const nlohmann::json& first = *fs.front();
        k["partner"] = first.contains("partner") ? first.at("partner") : nlohmann::json("");
        if (!from.empty()) k.update(syncMapping(from, to));
      } else {
        for (const char* which : {"start", "end"}) {
          Vec p = Vec::Zero();
          Eigen::Vector4d q = Eigen::Vector4d::Zero();
          const Eigen::Quaterniond ref = quatFrom(fs.front()->at(which).at("q"));
          for (const auto* f : fs) {
            p += vecFrom(f->at(which).at("p"));
            Eigen::Quaterniond qi = quatFrom(f->at(which).at("q"));
            if (qi.dot(ref) < 0) qi.coeffs() *= -1;  // same hemisphere before averaging
            q += Eigen::Vector4d(qi.w(), qi.x(), qi.y(), qi.z());
          }
          p /= static_cast<double>(fs.size());
          q.normalize();
          k[which] = {{"p", vec(p)}, {"q", {q[0], q[1], q[2], q[3]}}};
        }
        double duration = 0;
        for (const auto* f : fs) duration += f->at("duration_s").get<double>();
        k["duration_s"] = duration / static_cast<double>(fs.size());
        if (d.type == TaskletType::kForce) {
          Vec peak = Vec::Zero(), open = Vec::Zero();
          double mag = 0;
          for (const auto* f : fs) {
            peak += vecFrom(f->at("peak_force"));
            open += vecFrom(f->at("force_at_open"));
            mag += f->at("peak_force_n").get<double>();
          }
          const auto m = static_cast<double>(fs.size());
          k["peak_force"] = vec(peak / m);
          k["force_at_open"] = vec(open / m);
          k["peak_force_n"] = mag / m;
        }
      }
      tasklets[d.id.str()] = k;
    }
  }
  out["tasklets"] = tasklets;
  return out;
}

}  // namespace aramis::skill
