#pragma once
// Feature extraction per tasklet type (thesis 5.7.3) and averaging over demonstrations
// (thesis 6.2). All geometry is relative to the task frame of the demonstration.
#include <Eigen/Geometry>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "aramis/skill/decomposition.hpp"

namespace aramis::skill {

// Similarity transform of eq. 5.16-5.20 (Umeyama): to ~ scale * R * from + t.
struct SimilarityFit {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms = 0.0;  // mm
};
SimilarityFit fitSimilarity(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

// Least-squares affine map: to ~ A * [from; 1], A 3x4.
struct AffineFit {
  Eigen::Matrix<double, 3, 4> map = Eigen::Matrix<double, 3, 4>::Zero();
  double rms = 0.0;  // mm
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return map.leftCols<3>() * p + map.col(3); }
};
AffineFit fitAffine(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

// The features of one primitive as JSON (docs/formats/task.md lists the keys per type).
nlohmann::json extractFeatures(const Task& task, const Prepared& demo, const PrimitiveSpan& primitive,
                               const std::vector<PrimitiveSpan>& all);

// One accepted demonstration's features, by tasklet id ("1.3").
using DemoFeatures = std::map<std::string, nlohmann::json>;

// The knowledge of a task from several demonstrations: linear and force start/end poses
// and forces averaged, 2d primitives taken from one demonstration (the best plane fit),
// synchronized motion fitted on the points of all demonstrations (affine, or the
// recurrent network where its held-out error is lower).
nlohmann::json combineKnowledge(const Task& task, const std::vector<DemoFeatures>& demos);

}  // namespace aramis::skill
