// The collision model of a set-up (thesis 3.2, docs/collision.md): the boxes from the description files cover the
// arms, the pair rules, the broad phase loses nothing (against brute force and against an FCL model of the
// same boxes with FCL's own broad phase), and the minimum separation is the exact minimum.
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "aramis/collision/collision_model.hpp"
#include "aramis/kinematics/workspace_sampler.hpp"
#include "aramis/model/config_error.hpp"
#include "obb_reference.hpp"

using namespace aramis;
using namespace aramis::collision;
using aramis::test::Random;

namespace {

constexpr int kConfigurations = 3000;

const model::SetUp& defaultSetup() {
  static const model::SetUp s = model::SetUp::loadNamed("default");
  return s;
}

// Random joints within the limits for every track (robot and instrument), the same generator everywhere.
TrackJoints randomJoints(const model::SetUp& setup, Random& rnd) {
  TrackJoints j{};
  for (const model::Track& t : setup.tracks) {
    kinematics::ArmJoints& a = j[static_cast<std::size_t>(t.id - 1)];
    a.robot = rnd.jointsWithin(t.robot.chain);
    const kinematics::InstrumentGeometry& g = t.instrument.geometry;
    a.instrument = {rnd.uniform(g.yaw.min_rad, g.yaw.max_rad), rnd.uniform(g.pitch.min_rad, g.pitch.max_rad),
                    rnd.uniform(g.roll.min_rad, g.roll.max_rad)};
  }
  return j;
}

using RefPair = std::pair<std::pair<int, int>, std::pair<int, int>>;

RefPair key(PartRef a, PartRef b) {
  auto ka = std::make_pair(a.track == 0 ? 99 : a.track, a.index);
  auto kb = std::make_pair(b.track == 0 ? 99 : b.track, b.index);
  if (kb < ka) std::swap(ka, kb);
  return {ka, kb};
}

std::set<RefPair> reported(const CollisionReport& r) {
  std::set<RefPair> out;
  for (const PartPair& p : r.pairs) out.insert(key(p.a, p.b));
  return out;
}

std::vector<PartRef> allParts(const SetUpCollisionModel& m) {
  std::vector<PartRef> out;
  for (const WorldBox& b : m.worldBoxes()) out.push_back(b.part);
  return out;
}

// Box of a part in the world, straight from the kinematics (independent of the model's update()).
Obb worldBoxOf(const model::Track& t, const PartShape& part, const kinematics::ArmJoints& j) {
  const kinematics::ArmKinematics arm = t.kinematics();
  const kinematics::Transform flange = arm.flangePose(j.robot);
  kinematics::Transform frame;
  if (part.frame <= kinematics::kRobotDof) {
    frame = t.mounting.basisTRobot() * t.robot.chain.linkFrames(j.robot)[static_cast<std::size_t>(part.frame)];
  } else {
    frame = arm.trocar().instrumentFrames(flange, j.instrument)[part.frame == kInstrumentBaseFrame ? 0 : 1];
  }
  return Obb::fromPose(frame * part.frame_T_box, part.half_mm);
}

std::filesystem::path writeJson(const std::string& name, const nlohmann::json& j) {
  const auto path = std::filesystem::temp_directory_path() / (name + "." + std::to_string(getpid()) + ".json");
  std::ofstream(path) << j.dump(2);
  return path;
}

}  // namespace

TEST(RobotCollisionBoxes, AreReadFromTheDescriptionWithErrorsNamingTheKey) {
  const model::RobotDescription melfa = model::RobotDescription::loadNamed("melfa6sl");
  ASSERT_EQ(melfa.collision_boxes.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(melfa.collision_boxes[static_cast<std::size_t>(i)].link, i);  // base .. wrist, no flange box
    EXPECT_TRUE((melfa.collision_boxes[static_cast<std::size_t>(i)].half_mm.array() > 0.0).all());
  }
  EXPECT_EQ(melfa.collision_boxes[2].name, "upper-arm");
  EXPECT_EQ(model::RobotDescription::loadNamed("kr6").collision_boxes.size(), 6u);

  std::ifstream in(model::resolveModel("robots", "melfa6sl"));
  const nlohmann::json good = nlohmann::json::parse(in);
  const auto expectError = [&](const char* what, const std::function<void(nlohmann::json&)>& edit,
                               const std::string& fragment) {
    nlohmann::json j = good;
    edit(j);
    const auto path = writeJson(std::string("robot_") + what, j);
    try {
      model::RobotDescription::load(path);
      ADD_FAILURE() << what << ": accepted";
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << what << ": " << e.what();
    }
    std::filesystem::remove(path);
  };
  expectError(
      "link", [](nlohmann::json& j) { j["collision"][1]["link"] = 7; }, "collision[1].link");
  expectError(
      "fraction", [](nlohmann::json& j) { j["collision"][1]["link"] = 1.5; }, "collision[1].link");
  expectError(
      "half", [](nlohmann::json& j) { j["collision"][2]["half"][1] = -1; }, "collision[2].half");
  expectError(
      "center",
      [](nlohmann::json& j) {
        j["collision"][0]["center"] = {1, 2};
      },
      "collision[0].center");
  expectError(
      "quat",
      [](nlohmann::json& j) {
        j["collision"][0]["quaternion"] = {1, 1, 0, 0};
      },
      "quaternion");
  nlohmann::json none = good;
  none.erase("collision");
  const auto path = writeJson("robot_none", none);
  EXPECT_TRUE(model::RobotDescription::load(path).collision_boxes.empty());
  std::filesystem::remove(path);
}

// The boxes cover the kinematic skeleton the views draw (in frame i: a_i along -x_i, d_i+1 along z_i) with
// at least 25 mm of material around it in every direction, in any posture.
TEST(RobotCollisionBoxes, CoverTheDhSkeletonWith25MmOfMaterial) {
  for (const char* name : {"melfa6sl", "kr6"}) {
    const model::RobotDescription robot = model::RobotDescription::loadNamed(name);
    const auto& rows = robot.chain.standardRows();
    Random rnd(21);
    for (int c = 0; c < 300; ++c) {
      const kinematics::Joints q = rnd.jointsWithin(robot.chain);
      const auto frames = robot.chain.linkFrames(q);
      std::vector<Obb> boxes;
      for (const model::LinkBox& b : robot.collision_boxes)
        boxes.push_back(Obb::fromPose(frames[static_cast<std::size_t>(b.link)] * b.link_T_box, b.half_mm));
      const auto covered = [&](const Vector3& p) {
        return std::any_of(boxes.begin(), boxes.end(), [&](const Obb& b) { return b.contains(p, 1e-9); });
      };
      for (int i = 0; i <= kinematics::kRobotDof; ++i) {
        const kinematics::Transform& f = frames[static_cast<std::size_t>(i)];
        std::vector<Vector3> skeleton;
        const double a = i > 0 ? rows[static_cast<std::size_t>(i - 1)].a_mm : 0.0;
        const double d = i < kinematics::kRobotDof ? rows[static_cast<std::size_t>(i)].d_mm : 0.0;
        for (int k = 0; k <= 20; ++k) {
          skeleton.push_back(f * Vector3(-a * k / 20.0, 0, 0));
          skeleton.push_back(f * Vector3(0, 0, d * k / 20.0));
        }
        for (const Vector3& p : skeleton) {
          ASSERT_TRUE(covered(p)) << name << " frame " << i << " posture " << c;
          for (int axis = 0; axis < 3; ++axis)
            for (const double s : {-25.0, 25.0})
              ASSERT_TRUE(covered(p + s * f.linear().col(axis)))
                  << name << " frame " << i << " axis " << axis << " " << s << " posture " << c;
        }
      }
    }
  }
}

TEST(SetUpCollisionModel, PartsFromTheDescriptionsAndTheScene) {
  const aramis::model::SetUp& setup = defaultSetup();
  SetUpCollisionModel model(setup);
  const model::Track& right = setup.track(1);
  const auto parts = armParts(right.robot, right.instrument);
  ASSERT_EQ(parts.size(), right.robot.collision_boxes.size() + 2);  // + shaft and wrist
  EXPECT_EQ(parts[6].name, "shaft");
  EXPECT_EQ(parts[7].name, "wrist");
  EXPECT_EQ(armParts(setup.track(4).robot, setup.track(4).instrument).size(), 7u);  // the endoscope has no wrist
  EXPECT_EQ(model.worldBoxes().size(), 4 * 8 - 1 + setup.scene.size());
  EXPECT_EQ(model.partName({1, 2}), "right.upper-arm");
  EXPECT_EQ(model.partName({0, 2}), "scene.patient");
  EXPECT_THROW(model.partName({5, 0}), std::out_of_range);
  EXPECT_THROW(model.partName({1, 8}), std::out_of_range);

  // World boxes equal the boxes placed directly from the kinematics, for random joints.
  Random rnd(22);
  for (int c = 0; c < 200; ++c) {
    const TrackJoints j = randomJoints(setup, rnd);
    model.update(j);
    for (const model::Track& t : setup.tracks) {
      const auto shapes = armParts(t.robot, t.instrument);
      for (std::size_t i = 0; i < shapes.size(); ++i) {
        const Obb expect = worldBoxOf(t, shapes[i], j[static_cast<std::size_t>(t.id - 1)]);
        const Obb& got = model.worldBox({t.id, static_cast<int>(i)}).box;
        ASSERT_LT((got.center - expect.center).norm(), 1e-9);
        ASSERT_LT((got.axes - expect.axes).norm(), 1e-12);
        ASSERT_EQ(got.half, expect.half);
      }
    }
  }
  // The same with calibrated excentricities (the instrument frame I tilted against the flange, thesis 3.3.6)
  // and a box turned in its link frame.
  aramis::model::SetUp tilted = setup;
  tilted.tracks[0].excentricity = {1.5, -2.0};
  tilted.tracks[3].excentricity = {-0.7, 0.4};
  tilted.tracks[1].robot.collision_boxes[2].link_T_box.linear() =
      kinematics::rotZ(0.3) * kinematics::rotX(-0.2);  // a turned box
  SetUpCollisionModel tilted_model(tilted);
  for (int c = 0; c < 50; ++c) {
    const TrackJoints j = randomJoints(tilted, rnd);
    tilted_model.update(j);
    for (const model::Track& t : tilted.tracks) {
      const auto shapes = armParts(t.robot, t.instrument);
      for (std::size_t i = 0; i < shapes.size(); ++i) {
        const Obb expect = worldBoxOf(t, shapes[i], j[static_cast<std::size_t>(t.id - 1)]);
        const Obb& got = tilted_model.worldBox({t.id, static_cast<int>(i)}).box;
        ASSERT_LT((got.center - expect.center).norm(), 1e-9) << t.name << " " << shapes[i].name;
        ASSERT_LT((got.axes - expect.axes).norm(), 1e-12) << t.name << " " << shapes[i].name;
      }
    }
  }
  // The shaft box runs from the flange to the wrist joint L, the wrist box from L to beyond the tip V.
  const kinematics::ArmJoints home{right.home, {}};
  const kinematics::ArmKinematics arm = right.kinematics();
  const auto inst = arm.trocar().instrumentFrames(arm.flangePose(home.robot), home.instrument);
  model.update(model.homeJoints());
  const Obb& shaft = model.worldBox({1, 6}).box;
  const Obb& wrist = model.worldBox({1, 7}).box;
  EXPECT_TRUE(shaft.contains(inst[0].translation(), 1e-9));
  EXPECT_TRUE(shaft.contains(inst[1].translation(), 1e-9));
  EXPECT_TRUE(wrist.contains(inst[1].translation(), 1e-9));
  EXPECT_TRUE(wrist.contains(inst[2].translation(), 1e-9));
  // The enlarged wrist box of link 5 covers the flange (thesis fig. 3.7: no flange box).
  EXPECT_TRUE(model.worldBox({1, 5}).box.contains(inst[0].translation(), -25.0));
}

TEST(SetUpCollisionModel, PairRules) {
  const aramis::model::SetUp& setup = defaultSetup();
  const SetUpCollisionModel model(setup);
  const int base = 0, shoulder = 1, upper = 2, elbow = 3, forearm = 4, wrist5 = 5, shaft = 6, wrist = 7;
  const int table = 0, patient = 2, beam = 3;
  // Adjacent parts of one arm are always in contact: never tested; non-adjacent ones are.
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{base, shoulder},
                                                             {shoulder, upper},
                                                             {upper, elbow},
                                                             {elbow, forearm},
                                                             {forearm, wrist5},
                                                             {wrist5, shaft},
                                                             {shaft, wrist}})
    EXPECT_FALSE(model.tested({1, a}, {1, b})) << a << "-" << b;
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{base, upper},
                                                             {base, wrist5},
                                                             {shoulder, forearm},
                                                             {upper, forearm},
                                                             {elbow, wrist5},
                                                             {forearm, shaft},
                                                             {upper, wrist},
                                                             {base, shaft}})
    EXPECT_TRUE(model.tested({1, a}, {1, b})) << a << "-" << b;
  EXPECT_FALSE(model.tested({1, upper}, {1, upper}));
  // Arm against arm: everything, instruments included.
  EXPECT_TRUE(model.tested({1, shaft}, {2, shaft}));
  EXPECT_TRUE(model.tested({2, wrist}, {3, base}));
  EXPECT_TRUE(model.tested({4, shaft}, {3, wrist}));
  // Robots against every scene object, the patient included; instruments against all but the patient.
  EXPECT_TRUE(model.tested({1, elbow}, {0, patient}));
  EXPECT_TRUE(model.tested({1, wrist5}, {0, table}));
  EXPECT_FALSE(model.tested({1, shaft}, {0, patient}));
  EXPECT_FALSE(model.tested({0, patient}, {2, wrist}));
  EXPECT_TRUE(model.tested({1, shaft}, {0, table}));
  EXPECT_TRUE(model.tested({4, shaft}, {0, beam}));
  EXPECT_FALSE(model.tested({0, table}, {0, patient}));  // fixed objects
  // tested() is symmetric and pairCount() counts exactly the selected pairs.
  const auto parts = allParts(model);
  std::size_t selected = 0;
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (std::size_t j = 0; j < parts.size(); ++j) {
      EXPECT_EQ(model.tested(parts[i], parts[j]), model.tested(parts[j], parts[i]));
      selected += j > i && model.tested(parts[i], parts[j]);
    }
  EXPECT_EQ(selected, model.pairCount());

  CollisionRules rules;
  rules.self_collision = false;
  rules.instrument_vs_instrument = false;
  rules.body_names = {"patient", "table"};
  const SetUpCollisionModel custom(setup, rules);
  EXPECT_FALSE(custom.tested({1, base}, {1, upper}));
  EXPECT_FALSE(custom.tested({1, shaft}, {2, wrist}));
  EXPECT_TRUE(custom.tested({1, shaft}, {2, forearm}));
  EXPECT_FALSE(custom.tested({1, shaft}, {0, table}));
  EXPECT_TRUE(custom.tested({1, forearm}, {0, table}));
}

// The broad phase loses nothing: the report equals the brute-force list of selected pairs whose world boxes
// intersect, collides() agrees, and the view flags mark exactly the boxes of colliding pairs.
TEST(SetUpCollisionModel, ReportEqualsBruteForceOverRandomPostures) {
  const aramis::model::SetUp& setup = defaultSetup();
  SetUpCollisionModel model(setup);
  const auto parts = allParts(model);
  Random rnd(23);
  CollisionReport report;
  int colliding = 0;
  for (int c = 0; c < kConfigurations / 3; ++c) {
    const TrackJoints j = randomJoints(setup, rnd);
    model.check(j, report);
    std::set<RefPair> brute;
    for (std::size_t a = 0; a < parts.size(); ++a)
      for (std::size_t b = a + 1; b < parts.size(); ++b)
        if (model.tested(parts[a], parts[b]) && intersects(model.worldBox(parts[a]).box, model.worldBox(parts[b]).box))
          brute.insert(key(parts[a], parts[b]));
    ASSERT_EQ(reported(report), brute) << "posture " << c;
    ASSERT_EQ(report.pairs.size(), brute.size()) << "no pair twice";
    EXPECT_LE(report.tested_pairs, static_cast<int>(model.pairCount()));
    for (const WorldBox& b : model.worldBoxes()) {
      const bool in_pair = std::any_of(report.pairs.begin(), report.pairs.end(),
                                       [&](const PartPair& p) { return p.a == b.part || p.b == b.part; });
      ASSERT_EQ(b.colliding, in_pair);
    }
    colliding += report.collision();
    ASSERT_EQ(model.collides(j), report.collision()) << "posture " << c;
  }
  EXPECT_GT(colliding, kConfigurations / 30);
  EXPECT_LT(colliding, kConfigurations / 3);
}

// Issue 3 acceptance: robot-robot checks over random joint configurations of the default set-up agree with an
// FCL model of the same boxes, through FCL's own broad phase (dynamic AABB tree) and narrow phase.
TEST(SetUpCollisionModel, AgreesWithAnFclModelOfTheSameBoxes) {
  const aramis::model::SetUp& setup = defaultSetup();
  SetUpCollisionModel model(setup);
  const auto parts = allParts(model);
  std::vector<std::shared_ptr<fcl::Boxd>> shapes;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Obb& b = model.worldBox(parts[i]).box;
    shapes.push_back(std::make_shared<fcl::Boxd>(2.0 * b.half));
    objects.push_back(std::make_unique<fcl::CollisionObjectd>(shapes.back()));
    objects.back()->setUserData(reinterpret_cast<void*>(i));  // NOLINT: index as user data
  }
  struct Hits {
    const std::vector<PartRef>* parts;
    const SetUpCollisionModel* model;
    std::set<RefPair> pairs;
  };
  const auto callback = [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* hits = static_cast<Hits*>(data);
    const auto i = reinterpret_cast<std::size_t>(o1->getUserData());  // NOLINT
    const auto j = reinterpret_cast<std::size_t>(o2->getUserData());  // NOLINT
    const PartRef a = (*hits->parts)[i], b = (*hits->parts)[j];
    if (!hits->model->tested(a, b)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(o1, o2, request, result) > 0) hits->pairs.insert(key(a, b));
    return false;
  };
  Random rnd(24);
  CollisionReport report;
  int robot_robot = 0, mismatches = 0;
  for (int c = 0; c < kConfigurations; ++c) {
    const TrackJoints j = randomJoints(setup, rnd);
    model.check(j, report);
    fcl::DynamicAABBTreeCollisionManagerd manager;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      objects[i]->setTransform(test::fclPose(model.worldBox(parts[i]).box));
      objects[i]->computeAABB();
      manager.registerObject(objects[i].get());
    }
    manager.setup();
    Hits hits{&parts, &model, {}};
    manager.collide(&hits, callback);
    const std::set<RefPair> ours = reported(report);
    for (const RefPair& p : ours) robot_robot += p.first.first != p.second.first && p.second.first != 99;
    if (ours == hits.pairs) continue;
    // A difference must be a touching contact (within the tolerance band of obb.hpp).
    std::vector<RefPair> diff;
    std::set_symmetric_difference(ours.begin(), ours.end(), hits.pairs.begin(), hits.pairs.end(),
                                  std::back_inserter(diff));
    for (const RefPair& p : diff) {
      const Obb& a = model.worldBox({p.first.first % 99, p.first.second}).box;
      const Obb& b = model.worldBox({p.second.first % 99, p.second.second}).box;
      const bool band = intersects(a, b, kTouchToleranceMm) && !intersects(a, b, -kTouchToleranceMm);
      if (!band) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(robot_robot, kConfigurations / 10) << "the sample must exercise arm-against-arm contacts";
}

// The minimum separation is the brute-force minimum of the exact distances over the selected pairs.
TEST(SetUpCollisionModel, MinimumSeparationIsTheExactMinimum) {
  const aramis::model::SetUp& setup = defaultSetup();
  SetUpCollisionModel model(setup);
  const auto parts = allParts(model);
  Random rnd(25);
  CollisionReport report;
  int free = 0;
  for (int c = 0; c < kConfigurations / 10; ++c) {
    const TrackJoints j = randomJoints(setup, rnd);
    model.check(j, report, true);
    double brute = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < parts.size(); ++a)
      for (std::size_t b = a + 1; b < parts.size(); ++b)
        if (model.tested(parts[a], parts[b]))
          brute = std::min(brute, separation(model.worldBox(parts[a]).box, model.worldBox(parts[b]).box));
    if (report.collision()) {
      EXPECT_EQ(report.min_separation_mm, 0.0);
      continue;
    }
    ++free;
    ASSERT_NEAR(report.min_separation_mm, brute, 1e-9) << "posture " << c;
    EXPECT_GT(report.min_separation_mm, 0.0);
    EXPECT_NEAR(separation(model.worldBox(report.closest.a).box, model.worldBox(report.closest.b).box),
                report.min_separation_mm, 1e-12);
    EXPECT_TRUE(model.tested(report.closest.a, report.closest.b));
  }
  EXPECT_GT(free, kConfigurations / 100);
}

TEST(SetUpCollisionModel, HomeAndWorkspacePosturesKeepTheRobotsClear) {
  const aramis::model::SetUp& setup = defaultSetup();
  SetUpCollisionModel model(setup);
  // The home postures of the default set-up are collision free, with a margin.
  const CollisionReport home = model.check(model.homeJoints(), true);
  for (const PartPair& p : home.pairs) ADD_FAILURE() << model.partName(p.a) << " - " << model.partName(p.b);
  EXPECT_GT(home.min_separation_mm, 10.0);
  // Each track alone over its required workspace (tips within 60 mm of the situs centre, jaw within 40 deg
  // of the port line): never against itself or the scene.
  for (const model::Track& t : setup.tracks) {
    const kinematics::ArmKinematics arm = t.kinematics();
    kinematics::WorkspaceSampler sampler(
        kinematics::WorkspaceSpec{setup.situs_center_mm, 60.0, kinematics::deg2rad(40.0)}, t.port_mm,
        static_cast<std::uint64_t>(40 + t.id));
    const auto id = static_cast<std::size_t>(t.id - 1);
    int solved = 0;
    for (int k = 0; k < kConfigurations / 6; ++k) {
      TrackJoints j = model.homeJoints();
      const kinematics::ArmSolution s = arm.solve(sampler.next(t.instrument.has_wrist), j[id]);
      if (!s.ok) continue;
      ++solved;
      j[id] = s.joints;
      const CollisionReport r = model.check(j);
      for (const PartPair& p : r.pairs) {
        const bool mine = p.a.track == t.id || p.b.track == t.id;
        EXPECT_FALSE(mine && (p.a.track == p.b.track || p.b.scene()))
            << model.partName(p.a) << " - " << model.partName(p.b) << " sample " << k;
      }
    }
    EXPECT_GT(solved, kConfigurations / 7) << t.name;
  }
}

TEST(SetUpCollisionModel, InsertedObstacles) {
  const aramis::model::SetUp& setup = defaultSetup();
  SetUpCollisionModel model(setup);
  const std::size_t before = model.pairCount();
  model.update(model.homeJoints());
  // A small box at the right robot's elbow: hits it; marked as a body it is still tested against robots.
  const Obb& elbow = model.worldBox({1, 3}).box;
  const PartRef ref = model.addSceneObject("lamp", {elbow.center, Matrix3::Identity(), Vector3(5, 5, 5)});
  EXPECT_EQ(model.partName(ref), "scene.lamp");
  EXPECT_GT(model.pairCount(), before);
  const CollisionReport r = model.check(model.homeJoints());
  EXPECT_TRUE(std::any_of(r.pairs.begin(), r.pairs.end(), [&](const PartPair& p) {
    return (p.a == PartRef{1, 3} && p.b == ref) || (p.b == PartRef{1, 3} && p.a == ref);
  }));
  EXPECT_TRUE(model.worldBox(ref).colliding);
  const PartRef body = model.addSceneObject("drape", {elbow.center, Matrix3::Identity(), Vector3(1, 1, 1)}, true);
  EXPECT_TRUE(model.tested({1, 3}, body));
  EXPECT_FALSE(model.tested({1, 6}, body));
}
