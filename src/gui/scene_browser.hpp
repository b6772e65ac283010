#pragma once
// The scene browser (thesis 3.5): the Coin scene graph of the 3D view as a tree. The whole graph is shown;
// what lies under the editable group (the user's scene objects) can be edited: insert basic geometries
// (cube, sphere, cylinder, cone) and VRML / Open Inventor files, group, move in the hierarchy, copy and
// paste, delete, and save and load as an Open Inventor (.iv) file. Selection is kept in sync with the 3D
// view's SoSelection both ways; the context menu of the selected item offers these edits plus whatever
// the owner adds for the devices (setItemMenuHook). Below the tree the pose editor (TransformEditor) moves and
// turns the selected object: it edits the object's own SoTransform, the first child of its separator (an object
// without one, a group or an import, gets the identity there when its pose is first edited). docs/gui.md
// "Scene browser".
#include <functional>
#include <string>
#include <vector>

#include <QString>
#include <QWidget>

class QMenu;
class QTreeWidget;
class QTreeWidgetItem;
class SoGroup;
class SoNode;
class SoPath;
class SoSelection;
class SoSeparator;
class SoTransform;

namespace aramis::gui {

class TransformEditor;

class SceneBrowser : public QWidget {
 public:
  enum class Shape { Cube, Sphere, Cylinder, Cone };
  using MenuHook = std::function<void(SoNode* node, QMenu& menu)>;

  // `selection` is the root of the 3D view (drawn and picked); `editable` a group below it. Both must
  // outlive the browser.
  SceneBrowser(SoSelection* selection, SoSeparator* editable, QWidget* parent = nullptr);
  ~SceneBrowser() override;
  SceneBrowser(const SceneBrowser&) = delete;
  SceneBrowser& operator=(const SceneBrowser&) = delete;

  QTreeWidget* tree() const { return tree_; }
  TransformEditor* transformEditor() const { return transform_editor_; }
  SoSeparator* editableRoot() const { return editable_; }
  void setItemMenuHook(MenuHook hook) { menu_hook_ = std::move(hook); }

  // Edits. Each returns the node it made or moved (nullptr when nothing was done; message() says why)
  // and leaves it selected.
  SoNode* insertShape(Shape shape);
  SoNode* importFile(const QString& file);  // VRML 1/2 or Open Inventor
  SoNode* groupSelected();                  // the selected siblings into a new group at the first one's place
  SoNode* moveSelected(int delta);          // up (-1) or down (+1) among its siblings
  SoNode* indentSelected();                 // into the group just above it
  SoNode* outdentSelected();                // out of its group, after it
  // Moves an editable node to `index` in the editable group `parent` (what a drag and drop in the tree
  // does); refused into the node's own subtree.
  SoNode* moveNode(SoNode* node, SoGroup* parent, int index);
  bool copySelected();
  SoNode* paste();
  int deleteSelected();                 // number of nodes removed
  bool saveScene(const QString& file);  // the editable group as Open Inventor ASCII (atomic)
  bool loadScene(const QString& file);  // replaces the editable group's children
  QString message() const { return message_; }

  // Selection: nodes selected in the tree (first: the current one).
  std::vector<SoNode*> selectedNodes() const;
  void selectNode(SoNode* node);  // in the tree and in the 3D view
  QTreeWidgetItem* itemOf(SoNode* node) const;
  void rebuild();  // after outside changes of the graph
  void showContextMenu(const QPoint& global_pos);
  void fillContextMenu(QMenu& menu);
  bool editable(SoNode* node) const;  // below (not equal to) the editable group
  // The object an editable node belongs to: the nearest separator at or above it below the editable group.
  SoSeparator* objectOf(SoNode* node) const;
  // The SoTransform that places an editable node: the node itself when it is one, else the first child of its
  // object when that is a transform (with `create`, an identity transform is inserted there when it is not).
  // nullptr for nodes outside the editable group.
  SoTransform* transformOf(SoNode* node, bool create = false);

 private:
  void addItems(QTreeWidgetItem* parent_item, SoNode* node, bool editable);
  void onTreeSelectionChanged();
  void editSelectedTransform();                     // the pose editor on the current item's object
  void onDrop(QTreeWidgetItem* target, int where);  // where: a DropPlace (scene_browser.cpp)
  void onPicked(SoPath* path);
  void onUnpicked();
  SoGroup* parentOf(SoNode* node) const;  // its group within the editable group, or nullptr
  SoGroup* insertionGroup(int& index) const;
  SoNode* place(SoNode* node);  // inserts at the insertion point, selects it
  std::string uniqueName(const std::string& stem);
  static void selectionCB(void* self, SoPath* path);
  static void deselectionCB(void* self, SoPath* path);

  SoSelection* selection_;
  SoSeparator* editable_;
  QTreeWidget* tree_;
  TransformEditor* transform_editor_;
  SoNode* clipboard_ = nullptr;
  MenuHook menu_hook_;
  QString message_;
  bool syncing_ = false;
  int counter_ = 0;
};

}  // namespace aramis::gui
