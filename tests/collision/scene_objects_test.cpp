// The user's scene objects as collision obstacles (collision/scene_objects.hpp, docs/collision.md "Scene
// objects"): the OBB of a turned, scaled and moved box is that box (its corners against the 8 corners mapped
// independently), a sheared map's OBB holds every mapped corner, touching boxes collide in the set-up model,
// the objects join the set-up's scene for every check built from it, and as skill obstacles they contain what
// their boxes contain.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <limits>

#include "aramis/collision/collision_model.hpp"
#include "aramis/collision/scene_objects.hpp"
#include "test_support.hpp"

namespace aramis::collision {
namespace {

constexpr double kTolMm = 1e-9;
constexpr int kPoses = 2000;

// The 8 corners of [lo, hi] mapped by `a`: the reference, written without Obb.
std::array<Vector3, 8> mappedCorners(const Eigen::Affine3d& a, const Vector3& lo, const Vector3& hi) {
  std::array<Vector3, 8> out;
  for (int k = 0; k < 8; ++k) {
    const Vector3 local((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
    out[static_cast<std::size_t>(k)] = a * local;
  }
  return out;
}

double nearest(const std::array<Vector3, 8>& points, const Vector3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vector3& q : points) best = std::min(best, (q - p).norm());
  return best;
}

Eigen::Affine3d randomPose(test::Random& rnd) {
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  a.linear() = rnd.rotation().toRotationMatrix();
  a.translation() = rnd.unitVector() * rnd.uniform(0.0, 2000.0);
  return a;
}

TEST(SceneObjects, TheBoxOfATurnedScaledMovedCubeIsTheCube) {
  test::Random rnd(7);
  for (int i = 0; i < kPoses; ++i) {
    Eigen::Affine3d a = randomPose(rnd);
    a.linear() = a.linear() *
                 Eigen::DiagonalMatrix<double, 3>(rnd.uniform(0.1, 3.0), rnd.uniform(0.1, 3.0), rnd.uniform(0.1, 3.0));
    const Vector3 lo(rnd.uniform(-100.0, 0.0), rnd.uniform(-100.0, 0.0), rnd.uniform(-100.0, 0.0));
    const Vector3 hi = lo + Vector3(rnd.uniform(1.0, 200.0), rnd.uniform(1.0, 200.0), rnd.uniform(1.0, 200.0));
    const Obb box = mappedBox(a, lo, hi);
    ASSERT_LT((box.axes.transpose() * box.axes - Matrix3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_GT(box.axes.determinant(), 0.0);
    const std::array<Vector3, 8> reference = mappedCorners(a, lo, hi);
    // The same 8 points both ways: every corner of the box is a mapped corner and every mapped corner is one of
    // the box's.
    for (const Vector3& c : box.corners()) ASSERT_LT(nearest(reference, c), kTolMm) << "pose " << i;
    for (const Vector3& c : reference) ASSERT_LT(nearest(box.corners(), c), kTolMm) << "pose " << i;
  }
}

TEST(SceneObjects, TheBoxOfAShearedMapHoldsEveryMappedCorner) {
  test::Random rnd(8);
  for (int i = 0; i < kPoses; ++i) {
    Eigen::Affine3d a = randomPose(rnd);
    Matrix3 shear = Matrix3::Identity();
    shear(0, 1) = rnd.uniform(-1.0, 1.0);
    shear(1, 2) = rnd.uniform(-1.0, 1.0);
    shear(0, 2) = rnd.uniform(-1.0, 1.0);
    a.linear() = a.linear() * shear;
    const Vector3 lo = -Vector3(rnd.uniform(1.0, 50.0), rnd.uniform(1.0, 50.0), rnd.uniform(1.0, 50.0));
    const Vector3 hi = -lo;
    const Obb box = mappedBox(a, lo, hi);
    for (const Vector3& c : mappedCorners(a, lo, hi)) ASSERT_TRUE(box.contains(c, kTolMm)) << "pose " << i;
  }
}

// A robot link's world box at home and an object touching its face from outside, `gap` mm away.
SceneObject touching(const Obb& link, int axis, double gap, double half) {
  Obb o;
  o.axes = link.axes;
  o.half = Vector3::Constant(half);
  o.center = link.center + link.axes.col(axis) * (link.half[axis] + half + gap);
  return {"cube_1", o};
}

TEST(SceneObjects, AnObjectTouchingARobotLinkCollidesAndOneMillimetreAwayDoesNot) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  SetUpCollisionModel bare(setup);
  const TrackJoints home = bare.homeJoints();
  ASSERT_FALSE(bare.collides(home));
  bare.update(home);
  // Every robot link of track 1 (not the instrument: its shaft hangs into the patient), each face.
  int tried = 0;
  for (const WorldBox& w : bare.worldBoxes()) {
    if (w.part.track != 1 || bare.instrumentPart(w.part)) continue;
    for (int axis = 0; axis < 3; ++axis) {
      for (const double gap : {0.0, 1.0}) {
        const SceneObject object = touching(w.box, axis, gap, 10.0);
        SetUpCollisionModel with(withSceneObjects(setup, {object}));
        const CollisionReport report = with.check(home);
        const auto ours = std::find_if(report.pairs.begin(), report.pairs.end(), [&](const PartPair& p) {
          return (p.a == w.part && with.partName(p.b) == "scene.cube_1") ||
                 (p.b == w.part && with.partName(p.a) == "scene.cube_1");
        });
        if (gap == 0.0) {
          EXPECT_NE(ours, report.pairs.end()) << bare.partName(w.part) << " axis " << axis << ": touching";
        } else {
          EXPECT_EQ(ours, report.pairs.end()) << bare.partName(w.part) << " axis " << axis << ": 1 mm away";
        }
        ++tried;
      }
    }
  }
  EXPECT_GT(tried, 0);
}

TEST(SceneObjects, TheyJoinTheSetUpsSceneByName) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  test::Random rnd(9);
  std::vector<SceneObject> objects;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Affine3d a = randomPose(rnd);
    objects.push_back({"object_" + std::to_string(i), mappedBox(a, -Vector3::Constant(20), Vector3::Constant(20))});
  }
  const aramis::model::SetUp with = withSceneObjects(setup, objects);
  ASSERT_EQ(with.scene.size(), setup.scene.size() + objects.size());
  SetUpCollisionModel model(with);
  model.update(model.homeJoints());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const PartRef ref{0, static_cast<int>(setup.scene.size() + i)};
    EXPECT_EQ(model.partName(ref), "scene." + objects[i].name);
    const Obb& box = model.worldBox(ref).box;
    for (const Vector3& c : objects[i].box.corners()) EXPECT_LT(nearest(box.corners(), c), kTolMm);
  }
}

TEST(SceneObjects, AsSkillObstaclesTheyContainWhatTheirBoxesContain) {
  test::Random rnd(10);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Affine3d a = randomPose(rnd);
    const SceneObject o{"o", mappedBox(a, -Vector3(30, 10, 5), Vector3(30, 10, 5))};
    const model::SceneObstacle obstacle = sceneObstacles({o}).front();
    for (int k = 0; k < 50; ++k) {
      const Vector3 p = o.box.center + rnd.unitVector() * rnd.uniform(0.0, 40.0);
      // Away from the surface (rounding decides there): both say the same.
      const Vector3 local = o.box.axes.transpose() * (p - o.box.center);
      if (((local.cwiseAbs() - o.box.half).cwiseAbs().array() < 1e-6).any()) continue;
      EXPECT_EQ(obstacle.contains(p), o.box.contains(p)) << "object " << i;
    }
  }
}

TEST(SceneObjects, TheRevisionGrowsOnlyWithAChange) {
  SceneObjects objects;
  EXPECT_EQ(objects.revision(), 0U);
  EXPECT_FALSE(objects.assign({}));
  const SceneObject a{"a", mappedBox(Eigen::Affine3d::Identity(), -Vector3::Ones(), Vector3::Ones())};
  EXPECT_TRUE(objects.assign({a}));
  EXPECT_EQ(objects.revision(), 1U);
  EXPECT_FALSE(objects.assign({a}));
  SceneObject moved = a;
  moved.box.center.x() += 1e-3;
  EXPECT_TRUE(objects.assign({moved}));
  EXPECT_EQ(objects.revision(), 2U);
  EXPECT_EQ(objects.objects().front().box.center.x(), moved.box.center.x());
}

}  // namespace
}  // namespace aramis::collision
