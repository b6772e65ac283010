#include "aramis/view/so_setup_view.hpp"

#include <stdexcept>
#include <string>

#include <Inventor/nodes/SoDirectionalLight.h>
#include <Inventor/nodes/SoPerspectiveCamera.h>
#include <Inventor/nodes/SoSeparator.h>

#include "aramis/view/coin_conversions.hpp"

namespace aramis::view {

namespace {

SoDirectionalLight* makeLight(const SbVec3f& direction, float intensity) {
  auto* light = new SoDirectionalLight;
  light->direction = direction;
  light->intensity = intensity;
  return light;
}

}  // namespace

SoSetupView::SoSetupView(const model::SetUp& setup) : root_(new SoSeparator) {
  root_->ref();
  root_->setName(SbName("setup"));
  // Operating-room lights: a strong one from above and in front, a weak fill from behind.
  root_->addChild(makeLight(SbVec3f(0.2f, -1.0f, -0.5f), 0.75f));
  root_->addChild(makeLight(SbVec3f(-0.3f, -0.4f, 1.0f), 0.3f));

  scene_ = std::make_unique<SoSceneView>(setup);
  root_->addChild(scene_->root());
  for (const model::Track& track : setup.tracks) {
    const std::string name = "track" + std::to_string(track.id);
    auto robot = std::make_unique<SoRobotView>(track.robot.chain, track.mounting.basisTRobot(), name);
    auto instrument = std::make_unique<SoInstrumentView>(track.instrument, track.excentricity);
    robot->flangeGroup()->addChild(instrument->root());
    robot->setJoints(track.home);
    root_->addChild(robot->root());
    track_ids_.push_back(track.id);
    robots_.push_back(std::move(robot));
    instruments_.push_back(std::move(instrument));
  }
}

SoSetupView::~SoSetupView() {
  // Release the child views before the root so every node goes with its last reference.
  instruments_.clear();
  robots_.clear();
  scene_.reset();
  root_->unref();
}

std::size_t SoSetupView::index(int track_id) const {
  for (std::size_t i = 0; i < track_ids_.size(); ++i) {
    if (track_ids_[i] == track_id) return i;
  }
  throw std::out_of_range("set-up view has no track " + std::to_string(track_id));
}

void SoSetupView::setJoints(int track_id, const kinematics::Joints& q) { robot(track_id).setJoints(q); }

void SoSetupView::setInstrumentJoints(int track_id, const kinematics::InstrumentJoints& joints, double opening_rad) {
  instrument(track_id).setJoints(joints, opening_rad);
}

SoInstrumentView& SoSetupView::instrument(int track_id) { return *instruments_[index(track_id)]; }

const SoInstrumentView& SoSetupView::instrument(int track_id) const { return *instruments_.at(index(track_id)); }

SoRobotView& SoSetupView::robot(int track_id) { return *robots_[index(track_id)]; }

const SoRobotView& SoSetupView::robot(int track_id) const { return *robots_[index(track_id)]; }

SoPerspectiveCamera* makeOverviewCamera(const model::SetUp& setup, float aspect) {
  auto* camera = new SoPerspectiveCamera;
  const SbVec3f target = toSbVec3f(setup.situs_center_mm) + SbVec3f(0.0f, 350.0f, 0.0f);
  // In front of the table (its foot end, +z), to the right and well above it.
  camera->position = target + SbVec3f(1300.0f, 1500.0f, 3000.0f);
  camera->pointAt(target, SbVec3f(0.0f, 1.0f, 0.0f));
  camera->heightAngle = static_cast<float>(kinematics::deg2rad(40.0));
  camera->aspectRatio = aspect;
  camera->nearDistance = 100.0f;
  camera->farDistance = 20000.0f;
  camera->focalDistance = (camera->position.getValue() - target).length();
  return camera;
}

}  // namespace aramis::view
