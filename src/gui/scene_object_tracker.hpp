#pragma once
// The user's scene objects as collision obstacles (collision::SceneObjects, docs/gui.md "Scene browser"):
// the objects under the scene browser's editable group, each as the oriented box around it in the basis frame,
// kept up to date by a Coin node sensor on that group (inserts, moves, rotations, deletes, loads: any change
// below it).
//
// What is one object: every node under the editable group except "pure groups" (a group, not a switch, whose
// children are only groups and transformations: the browser's Group of objects, an imported VRML file's top
// Transform), whose children are objects in turn. An object's box is Coin's SoGetBoundingBoxAction on the
// path from the view's root to it: a box in the object's own frame (SbXfBox3f) mapped by the accumulated
// transform (collision::mappedBox). So a cube's box is the cube; a sphere, cylinder or cone gets the box
// around it, an imported file the box around all its shapes in its frame (where its shapes lie in differently
// turned frames, Coin's box of them holds them all and is larger than each).
#include <functional>

#include "aramis/collision/scene_objects.hpp"

class SoNode;
class SoNodeSensor;
class SoSensor;
class SoSeparator;

namespace aramis::gui {

class SceneObjectTracker {
 public:
  using OnChange = std::function<void(const collision::SceneObjects& objects)>;
  // `root`: the view's root (the basis frame); `editable`: the group of the user's objects below it. Both must
  // outlive the tracker.
  SceneObjectTracker(SoNode* root, SoSeparator* editable);
  ~SceneObjectTracker();
  SceneObjectTracker(const SceneObjectTracker&) = delete;
  SceneObjectTracker& operator=(const SceneObjectTracker&) = delete;

  // Called after every change of the objects (from the sensor: in Coin's delay queue, or from refresh()).
  void setOnChange(OnChange on_change) { on_change_ = std::move(on_change); }
  // Collects the objects now (without waiting for the sensor); true when they changed.
  bool refresh();
  const collision::SceneObjects& objects() const { return objects_; }
  // The objects of the graph as it is now (no state kept).
  std::vector<collision::SceneObject> collect() const;

 private:
  static void changedCB(void* self, SoSensor* sensor);

  SoNode* root_;
  SoSeparator* editable_;
  SoNodeSensor* sensor_;
  collision::SceneObjects objects_;
  OnChange on_change_;
};

}  // namespace aramis::gui
