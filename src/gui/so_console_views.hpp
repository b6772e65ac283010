#pragma once
// Coin3D views the GUI adds to the set-up view (they know no model objects; the main window pushes state
// into them on its timer):
//  * SoPhantomView: a PHANToM of the master console: its base, the arm to the stylus and the stylus pen
//    along z of the stylus frame, placed at basis_T_p.
//  * SoCollisionBoxesView: the oriented boxes of collision::SetUpCollisionModel, drawn as transparent
//    boxes, red where they collided in the last check.
#include <string>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/kinematics/frame.hpp"

class SoMaterial;
class SoSeparator;
class SoSwitch;
class SoTransform;
class SoCube;

namespace aramis::gui {

class SoPhantomView {
 public:
  // The root is named after the device ("phantom-right" -> "phantom_right"), the stylus "<name>_stylus".
  SoPhantomView(const std::string& device_name, const kinematics::Transform& basis_T_p);
  ~SoPhantomView();
  SoPhantomView(const SoPhantomView&) = delete;
  SoPhantomView& operator=(const SoPhantomView&) = delete;

  SoSeparator* root() const { return root_; }
  void setStylus(const kinematics::Transform& p_T_stylus, bool button);
  SoTransform* stylusTransform() const { return stylus_; }

 private:
  SoSeparator* root_;
  SoTransform* stylus_ = nullptr;
  SoTransform* arm_ = nullptr;  // the arm segment, from the base to the stylus
  SoMaterial* tip_material_ = nullptr;
};

class SoCollisionBoxesView {
 public:
  static constexpr float kTransparency = 0.6f;
  SoCollisionBoxesView();
  ~SoCollisionBoxesView();
  SoCollisionBoxesView(const SoCollisionBoxesView&) = delete;
  SoCollisionBoxesView& operator=(const SoCollisionBoxesView&) = delete;

  SoSwitch* root() const { return root_; }
  void setVisible(bool visible);
  bool visible() const;
  // One drawn box per world box (the list grows as needed).
  void setBoxes(const std::vector<collision::WorldBox>& boxes);
  std::size_t boxCount() const { return shown_; }
  // Whether drawn box i is in the colliding colour (for tests and pickers).
  bool highlighted(std::size_t i) const;

 private:
  struct Box {
    SoTransform* place;
    SoCube* cube;
    SoMaterial* material;
    SoSwitch* on;
  };
  SoSwitch* root_;
  SoSeparator* group_;
  std::vector<Box> boxes_;
  std::size_t shown_ = 0;
};

}  // namespace aramis::gui
