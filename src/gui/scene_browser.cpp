#include "scene_browser.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include <Inventor/SoDB.h>
#include <Inventor/SoInput.h>
#include <Inventor/SoOutput.h>
#include <Inventor/SoPath.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/actions/SoWriteAction.h>
#include <Inventor/nodes/SoCone.h>
#include <Inventor/nodes/SoCube.h>
#include <Inventor/nodes/SoCylinder.h>
#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSelection.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoSphere.h>
#include <Inventor/nodes/SoTransform.h>
#include <QDropEvent>
#include <QMenu>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "aramis/io/csv.hpp"
#include "transform_editor.hpp"

namespace aramis::gui {

namespace {

constexpr int kNodeRole = Qt::UserRole;
constexpr int kEditableRole = Qt::UserRole + 1;
constexpr float kShapeSizeMm = 100.0f;

SoNode* nodeOf(const QTreeWidgetItem* item) {
  return item == nullptr ? nullptr : reinterpret_cast<SoNode*>(item->data(0, kNodeRole).value<quintptr>());
}

QString labelOf(SoNode* node) {
  QString label = QString::fromLatin1(node->getTypeId().getName().getString());
  const SbName name = node->getName();
  if (name.getLength() > 0) label += QString(" \"%1\"").arg(QString::fromLatin1(name.getString()));
  return label;
}

// The path from `root` to the first occurrence of `node`; nullptr when it is not below root. Ref'd.
SoPath* pathTo(SoNode* root, SoNode* node) {
  SoSearchAction search;
  search.setNode(node);
  search.setInterest(SoSearchAction::FIRST);
  search.setSearchingAll(TRUE);  // switches that hide their children included
  search.apply(root);
  SoPath* path = search.getPath();
  if (path != nullptr) path->ref();
  return path;
}

// A name Coin accepts (letters, digits, underscores; not starting with a digit).
std::string identifier(const std::string& text) {
  std::string out;
  for (const char c : text) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out.insert(out.begin(), 'n');
  return out;
}

SoNode* makeShape(SceneBrowser::Shape shape) {
  switch (shape) {
    case SceneBrowser::Shape::Cube: {
      auto* cube = new SoCube;
      cube->width = cube->height = cube->depth = kShapeSizeMm;
      return cube;
    }
    case SceneBrowser::Shape::Sphere: {
      auto* sphere = new SoSphere;
      sphere->radius = 0.5f * kShapeSizeMm;
      return sphere;
    }
    case SceneBrowser::Shape::Cylinder: {
      auto* cylinder = new SoCylinder;
      cylinder->radius = 0.5f * kShapeSizeMm;
      cylinder->height = kShapeSizeMm;
      return cylinder;
    }
    case SceneBrowser::Shape::Cone: {
      auto* cone = new SoCone;
      cone->bottomRadius = 0.5f * kShapeSizeMm;
      cone->height = kShapeSizeMm;
      return cone;
    }
  }
  return nullptr;
}

const char* stemOf(SceneBrowser::Shape shape) {
  switch (shape) {
    case SceneBrowser::Shape::Cube: return "cube";
    case SceneBrowser::Shape::Sphere: return "sphere";
    case SceneBrowser::Shape::Cylinder: return "cylinder";
    case SceneBrowser::Shape::Cone: return "cone";
  }
  return "shape";
}

// Where a drop puts the dragged node, relative to the item under the mouse.
enum DropPlace { kDropInto, kDropBefore, kDropAfter, kDropEnd };

// The tree of the browser: drops move the Coin nodes (the browser rebuilds the items), Qt's own item move
// is never applied.
class SceneTree : public QTreeWidget {
 public:
  using OnDrop = std::function<void(QTreeWidgetItem* target, int where)>;
  SceneTree(QWidget* parent, OnDrop on_drop) : QTreeWidget(parent), on_drop_(std::move(on_drop)) {
    setDragDropMode(QAbstractItemView::InternalMove);
    setDragEnabled(true);
    setAcceptDrops(true);
    setDropIndicatorShown(true);
  }

 protected:
  void dropEvent(QDropEvent* event) override {
    QTreeWidgetItem* target = itemAt(event->pos());
    int where = kDropEnd;
    switch (dropIndicatorPosition()) {
      case OnItem: where = kDropInto; break;
      case AboveItem: where = kDropBefore; break;
      case BelowItem: where = kDropAfter; break;
      case OnViewport: where = kDropEnd; break;
    }
    event->setDropAction(Qt::IgnoreAction);
    event->accept();
    on_drop_(target, where);
  }

 private:
  OnDrop on_drop_;
};

}  // namespace

SceneBrowser::SceneBrowser(SoSelection* selection, SoSeparator* editable, QWidget* parent)
    : QWidget(parent),
      selection_(selection),
      editable_(editable),
      tree_(new SceneTree(this, [this](QTreeWidgetItem* target, int where) { onDrop(target, where); })),
      transform_editor_(new TransformEditor(this)) {
  setObjectName("scene_browser");
  selection_->ref();
  editable_->ref();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  tree_->setObjectName("scene_tree");
  tree_->setHeaderLabel(tr("Scene graph"));
  tree_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);
  layout->addWidget(tree_);
  layout->addWidget(transform_editor_);
  connect(tree_, &QTreeWidget::itemSelectionChanged, this, [this] { onTreeSelectionChanged(); });
  connect(tree_, &QTreeWidget::customContextMenuRequested, this,
          [this](const QPoint& at) { showContextMenu(tree_->viewport()->mapToGlobal(at)); });
  selection_->addSelectionCallback(&SceneBrowser::selectionCB, this);
  selection_->addDeselectionCallback(&SceneBrowser::deselectionCB, this);
  rebuild();
}

SceneBrowser::~SceneBrowser() {
  transform_editor_->setTarget(nullptr);
  selection_->removeSelectionCallback(&SceneBrowser::selectionCB, this);
  selection_->removeDeselectionCallback(&SceneBrowser::deselectionCB, this);
  if (clipboard_ != nullptr) clipboard_->unref();
  editable_->unref();
  selection_->unref();
}

void SceneBrowser::selectionCB(void* self, SoPath* path) { static_cast<SceneBrowser*>(self)->onPicked(path); }
void SceneBrowser::deselectionCB(void* self, SoPath* /*path*/) { static_cast<SceneBrowser*>(self)->onUnpicked(); }

// ---- tree -------------------------------------------------------------------------------------------------

void SceneBrowser::addItems(QTreeWidgetItem* parent_item, SoNode* node, bool is_editable) {
  auto* item = parent_item == nullptr ? new QTreeWidgetItem(tree_) : new QTreeWidgetItem(parent_item);
  item->setText(0, labelOf(node));
  item->setData(0, kNodeRole, QVariant::fromValue(reinterpret_cast<quintptr>(node)));
  const bool child_editable = is_editable || node == editable_;
  item->setData(0, kEditableRole, is_editable);
  if (!is_editable && node != editable_) item->setForeground(0, QBrush(Qt::darkGray));
  if (node->isOfType(SoGroup::getClassTypeId())) {
    auto* group = static_cast<SoGroup*>(node);
    for (int i = 0; i < group->getNumChildren(); ++i) addItems(item, group->getChild(i), child_editable);
  }
}

void SceneBrowser::rebuild() {
  const std::vector<SoNode*> selected = selectedNodes();
  syncing_ = true;
  tree_->clear();
  addItems(nullptr, selection_, false);
  tree_->expandToDepth(0);
  if (QTreeWidgetItem* item = itemOf(editable_)) {
    for (QTreeWidgetItem* p = item; p != nullptr; p = p->parent()) p->setExpanded(true);
  }
  for (SoNode* n : selected)
    if (QTreeWidgetItem* item = itemOf(n)) item->setSelected(true);
  syncing_ = false;
}

QTreeWidgetItem* SceneBrowser::itemOf(SoNode* node) const {
  if (node == nullptr) return nullptr;
  const QVariant key = QVariant::fromValue(reinterpret_cast<quintptr>(node));
  QTreeWidgetItemIterator it(tree_);
  for (; *it != nullptr; ++it)
    if ((*it)->data(0, kNodeRole) == key) return *it;
  return nullptr;
}

std::vector<SoNode*> SceneBrowser::selectedNodes() const {
  std::vector<SoNode*> nodes;
  if (SoNode* current = tree_->currentItem() != nullptr && tree_->currentItem()->isSelected()
                            ? nodeOf(tree_->currentItem())
                            : nullptr)
    nodes.push_back(current);
  for (QTreeWidgetItem* item : tree_->selectedItems())
    if (SoNode* n = nodeOf(item); std::find(nodes.begin(), nodes.end(), n) == nodes.end()) nodes.push_back(n);
  return nodes;
}

bool SceneBrowser::editable(SoNode* node) const {
  const QTreeWidgetItem* item = itemOf(node);
  return item != nullptr && item->data(0, kEditableRole).toBool();
}

// ---- selection ------------------------------------------------------------------------------------------

void SceneBrowser::selectNode(SoNode* node) {
  QTreeWidgetItem* item = itemOf(node);
  if (item == nullptr) return;
  tree_->clearSelection();
  for (QTreeWidgetItem* p = item->parent(); p != nullptr; p = p->parent()) p->setExpanded(true);
  tree_->setCurrentItem(item);  // selects it; onTreeSelectionChanged updates the 3D view
  item->setSelected(true);
  tree_->scrollToItem(item);
}

void SceneBrowser::onTreeSelectionChanged() {
  editSelectedTransform();
  if (syncing_) return;
  syncing_ = true;
  selection_->deselectAll();
  for (SoNode* node : selectedNodes()) {
    if (node == selection_) continue;
    if (SoPath* path = pathTo(selection_, node)) {
      selection_->select(path);
      path->unref();
    }
  }
  syncing_ = false;
}

void SceneBrowser::onPicked(SoPath* path) {
  if (syncing_ || path == nullptr) return;
  // The object picked: the deepest named separator on the path (the browser's own objects and the views'
  // parts are named), else the picked node itself.
  SoNode* target = path->getTail();
  for (int i = path->getLength() - 1; i >= 0; --i) {
    SoNode* n = path->getNode(i);
    if (n->isOfType(SoSeparator::getClassTypeId()) && n->getName().getLength() > 0) {
      target = n;
      break;
    }
  }
  syncing_ = true;
  if (QTreeWidgetItem* item = itemOf(target)) {
    tree_->clearSelection();
    for (QTreeWidgetItem* p = item->parent(); p != nullptr; p = p->parent()) p->setExpanded(true);
    tree_->setCurrentItem(item);
    item->setSelected(true);
    tree_->scrollToItem(item);
  }
  syncing_ = false;
}

void SceneBrowser::onUnpicked() {
  if (syncing_) return;
  if (selection_->getNumSelected() > 0) return;
  syncing_ = true;
  tree_->clearSelection();
  syncing_ = false;
}

void SceneBrowser::editSelectedTransform() {
  const std::vector<SoNode*> nodes = selectedNodes();
  SoNode* node = nodes.empty() ? nullptr : nodes.front();
  if (SoTransform* transform = transformOf(node)) {
    transform_editor_->setTarget(transform);
  } else if (objectOf(node) != nullptr) {
    // An object without a transform of its own (a group, an import, a loaded file's): it gets one, the identity,
    // when its pose is first edited; the tree shows it after that edit.
    transform_editor_->setTarget(nullptr, [this, node] {
      SoTransform* made = transformOf(node, true);
      QMetaObject::invokeMethod(
          this, [this] { rebuild(); }, Qt::QueuedConnection);
      return made;
    });
  } else {
    transform_editor_->setTarget(nullptr);
  }
}

SoSeparator* SceneBrowser::objectOf(SoNode* node) const {
  if (node == nullptr || !editable(node)) return nullptr;
  SoNode* object = node;
  while (object != nullptr && !object->isOfType(SoSeparator::getClassTypeId())) object = parentOf(object);
  return object == nullptr || object == editable_ ? nullptr : static_cast<SoSeparator*>(object);
}

SoTransform* SceneBrowser::transformOf(SoNode* node, bool create) {
  if (node == nullptr || !editable(node)) return nullptr;
  if (node->isOfType(SoTransform::getClassTypeId())) return static_cast<SoTransform*>(node);
  SoSeparator* group = objectOf(node);
  if (group == nullptr) return nullptr;
  if (group->getNumChildren() > 0 && group->getChild(0)->isOfType(SoTransform::getClassTypeId()))
    return static_cast<SoTransform*>(group->getChild(0));
  if (!create) return nullptr;
  auto* transform = new SoTransform;
  group->insertChild(transform, 0);
  return transform;
}

// ---- edits ----------------------------------------------------------------------------------------------

SoGroup* SceneBrowser::parentOf(SoNode* node) const {
  if (node == nullptr || node == editable_) return nullptr;
  SoPath* path = pathTo(editable_, node);
  if (path == nullptr) return nullptr;
  SoGroup* parent = path->getLength() >= 2 ? static_cast<SoGroup*>(path->getNodeFromTail(1)) : nullptr;
  path->unref();
  return parent;
}

SoGroup* SceneBrowser::insertionGroup(int& index) const {
  const std::vector<SoNode*> selected = selectedNodes();
  SoNode* at = selected.empty() ? nullptr : selected.front();
  if (at == editable_ || (at != nullptr && editable(at) && at->isOfType(SoGroup::getClassTypeId()))) {
    auto* group = static_cast<SoGroup*>(at);
    index = group->getNumChildren();
    return group;
  }
  if (at != nullptr && editable(at)) {
    SoGroup* parent = parentOf(at);
    index = parent->findChild(at) + 1;
    return parent;
  }
  index = editable_->getNumChildren();
  return editable_;
}

std::string SceneBrowser::uniqueName(const std::string& stem) {
  return identifier(stem) + "_" + std::to_string(++counter_);
}

SoNode* SceneBrowser::place(SoNode* node) {
  node->ref();
  int index = 0;
  SoGroup* group = insertionGroup(index);
  group->insertChild(node, index);
  node->unrefNoDelete();
  rebuild();
  selectNode(node);
  return node;
}

SoNode* SceneBrowser::insertShape(Shape shape) {
  auto* object = new SoSeparator;
  object->setName(SbName(uniqueName(stemOf(shape)).c_str()));
  auto* transform = new SoTransform;
  // New objects appear above the middle of the operating table, next to each other.
  transform->translation = SbVec3f(static_cast<float>(counter_ % 5) * 120.0f - 240.0f, 1300.0f, 0.0f);
  auto* material = new SoMaterial;
  material->diffuseColor = SbColor(0.35f, 0.7f, 0.4f);
  object->addChild(transform);
  object->addChild(material);
  object->addChild(makeShape(shape));
  message_ = QString("Inserted %1").arg(QString::fromLatin1(object->getName().getString()));
  return place(object);
}

SoNode* SceneBrowser::importFile(const QString& file) {
  SoInput in;
  if (!in.openFile(file.toLocal8Bit().constData(), TRUE)) {
    message_ = QString("Cannot open %1").arg(file);
    return nullptr;
  }
  SoSeparator* read = SoDB::readAll(&in);
  in.closeFile();
  if (read == nullptr) {
    message_ = QString("%1 is not a VRML or Open Inventor file Coin can read").arg(file);
    return nullptr;
  }
  read->setName(SbName(uniqueName(std::filesystem::path(file.toStdString()).stem().string()).c_str()));
  message_ = QString("Imported %1").arg(file);
  return place(read);
}

SoNode* SceneBrowser::groupSelected() {
  std::vector<SoNode*> nodes;
  for (SoNode* n : selectedNodes())
    if (editable(n)) nodes.push_back(n);
  if (nodes.empty()) {
    message_ = tr("Select the objects to group");
    return nullptr;
  }
  SoGroup* parent = parentOf(nodes.front());
  for (SoNode* n : nodes) {
    if (parentOf(n) != parent) {
      message_ = tr("Only objects of one group can be grouped");
      return nullptr;
    }
  }
  std::sort(nodes.begin(), nodes.end(),
            [parent](SoNode* a, SoNode* b) { return parent->findChild(a) < parent->findChild(b); });
  auto* group = new SoSeparator;
  group->ref();
  group->setName(SbName(uniqueName("group").c_str()));
  parent->insertChild(group, parent->findChild(nodes.front()));
  for (SoNode* n : nodes) {
    group->addChild(n);  // ref'd by the group before it leaves the parent
    parent->removeChild(n);
  }
  group->unrefNoDelete();
  message_ = QString("Grouped %1 objects").arg(nodes.size());
  rebuild();
  selectNode(group);
  return group;
}

SoNode* SceneBrowser::moveSelected(int delta) {
  const std::vector<SoNode*> nodes = selectedNodes();
  if (nodes.empty() || !editable(nodes.front())) return nullptr;
  SoNode* node = nodes.front();
  SoGroup* parent = parentOf(node);
  const int from = parent->findChild(node);
  const int to = from + delta;
  if (to < 0 || to >= parent->getNumChildren()) {
    message_ = tr("Already at the end of its group");
    return nullptr;
  }
  node->ref();
  parent->removeChild(from);
  parent->insertChild(node, to);
  node->unrefNoDelete();
  rebuild();
  selectNode(node);
  return node;
}

SoNode* SceneBrowser::indentSelected() {
  const std::vector<SoNode*> nodes = selectedNodes();
  if (nodes.empty() || !editable(nodes.front())) return nullptr;
  SoNode* node = nodes.front();
  SoGroup* parent = parentOf(node);
  const int at = parent->findChild(node);
  SoNode* above = at > 0 ? parent->getChild(at - 1) : nullptr;
  if (above == nullptr || !above->isOfType(SoGroup::getClassTypeId())) {
    message_ = tr("No group just above to move into");
    return nullptr;
  }
  node->ref();
  parent->removeChild(at);
  static_cast<SoGroup*>(above)->addChild(node);
  node->unrefNoDelete();
  rebuild();
  selectNode(node);
  return node;
}

SoNode* SceneBrowser::outdentSelected() {
  const std::vector<SoNode*> nodes = selectedNodes();
  if (nodes.empty() || !editable(nodes.front())) return nullptr;
  SoNode* node = nodes.front();
  SoGroup* parent = parentOf(node);
  SoGroup* grand = parentOf(parent);
  if (parent == editable_ || grand == nullptr) {
    message_ = tr("Already at the top of the scene objects");
    return nullptr;
  }
  node->ref();
  parent->removeChild(node);
  grand->insertChild(node, grand->findChild(parent) + 1);
  node->unrefNoDelete();
  rebuild();
  selectNode(node);
  return node;
}

SoNode* SceneBrowser::moveNode(SoNode* node, SoGroup* parent, int index) {
  if (node == nullptr || parent == nullptr || !editable(node) || (parent != editable_ && !editable(parent))) {
    message_ = tr("Only scene objects can be moved, and only among the scene objects");
    return nullptr;
  }
  if (SoPath* inside = pathTo(node, parent)) {  // parent is the node itself or below it
    inside->unref();
    message_ = tr("An object cannot move into itself");
    return nullptr;
  }
  SoGroup* from = parentOf(node);
  node->ref();
  const int at = from->findChild(node);
  from->removeChild(at);
  if (from == parent && at < index) --index;
  parent->insertChild(node, std::clamp(index, 0, parent->getNumChildren()));
  node->unrefNoDelete();
  rebuild();
  selectNode(node);
  return node;
}

void SceneBrowser::onDrop(QTreeWidgetItem* target, int where) {
  const std::vector<SoNode*> nodes = selectedNodes();
  if (nodes.empty()) return;
  SoNode* node = nodes.front();
  SoNode* on = nodeOf(target);
  if (on == nullptr || where == kDropEnd) {
    moveNode(node, editable_, editable_->getNumChildren());
  } else if (where == kDropInto && on->isOfType(SoGroup::getClassTypeId())) {
    auto* group = static_cast<SoGroup*>(on);
    moveNode(node, group, group->getNumChildren());
  } else if (SoGroup* parent = parentOf(on)) {
    const int at = parent->findChild(on);
    moveNode(node, parent, where == kDropAfter ? at + 1 : at);
  } else {
    message_ = tr("Drop scene objects among the scene objects");
  }
}

bool SceneBrowser::copySelected() {
  const std::vector<SoNode*> nodes = selectedNodes();
  if (nodes.empty() || nodes.front() == selection_) return false;
  if (clipboard_ != nullptr) clipboard_->unref();
  clipboard_ = nodes.front()->copy();  // deep copy: later edits of the original do not change it
  clipboard_->ref();
  message_ = QString("Copied %1").arg(labelOf(clipboard_));
  return true;
}

SoNode* SceneBrowser::paste() {
  if (clipboard_ == nullptr) {
    message_ = tr("Nothing to paste");
    return nullptr;
  }
  SoNode* node = clipboard_->copy();
  node->setName(
      SbName(uniqueName(clipboard_->getName().getLength() > 0 ? clipboard_->getName().getString() : "copy").c_str()));
  message_ = QString("Pasted %1").arg(labelOf(node));
  return place(node);
}

int SceneBrowser::deleteSelected() {
  int removed = 0;
  const std::vector<SoNode*> nodes = selectedNodes();
  selection_->deselectAll();  // no selected path may run through a removed node
  for (SoNode* n : nodes) {
    if (!editable(n)) continue;
    if (SoGroup* parent = parentOf(n)) {
      parent->removeChild(n);
      ++removed;
    }
  }
  message_ = QString("Deleted %1 objects").arg(removed);
  rebuild();
  return removed;
}

bool SceneBrowser::saveScene(const QString& file) {
  try {
    io::AtomicFile out(std::filesystem::path(file.toStdString()));
    {
      SoOutput output;  // writes into the temporary file; closing and renaming it is the AtomicFile's
      output.setFilePointer(out.handle());
      SoWriteAction write(&output);
      write.apply(editable_);
    }
    out.commit();
  } catch (const std::exception& e) {
    message_ = QString("Cannot save %1: %2").arg(file, QString::fromStdString(e.what()));
    return false;
  }
  message_ = QString("Saved %1").arg(file);
  return true;
}

bool SceneBrowser::loadScene(const QString& file) {
  SoInput in;
  if (!in.openFile(file.toLocal8Bit().constData(), TRUE)) {
    message_ = QString("Cannot open %1").arg(file);
    return false;
  }
  SoSeparator* read = SoDB::readAll(&in);
  in.closeFile();
  if (read == nullptr) {
    message_ = QString("%1 is not an Open Inventor or VRML file Coin can read").arg(file);
    return false;
  }
  read->ref();
  // A saved scene holds the editable group itself: take its children.
  SoGroup* top = read;
  if (read->getNumChildren() == 1 && read->getChild(0)->getName() == editable_->getName() &&
      read->getChild(0)->isOfType(SoGroup::getClassTypeId()))
    top = static_cast<SoGroup*>(read->getChild(0));
  selection_->deselectAll();
  editable_->removeAllChildren();
  for (int i = 0; i < top->getNumChildren(); ++i) editable_->addChild(top->getChild(i));
  read->unref();
  message_ = QString("Loaded %1").arg(file);
  rebuild();
  return true;
}

// ---- context menu ---------------------------------------------------------------------------------------

void SceneBrowser::fillContextMenu(QMenu& menu) {
  const std::vector<SoNode*> nodes = selectedNodes();
  SoNode* node = nodes.empty() ? nullptr : nodes.front();
  const bool can_edit = node != nullptr && editable(node);
  QMenu* insert = menu.addMenu(tr("Insert"));
  insert->addAction(tr("Cube"), this, [this] { insertShape(Shape::Cube); });
  insert->addAction(tr("Sphere"), this, [this] { insertShape(Shape::Sphere); });
  insert->addAction(tr("Cylinder"), this, [this] { insertShape(Shape::Cylinder); });
  insert->addAction(tr("Cone"), this, [this] { insertShape(Shape::Cone); });
  menu.addAction(tr("Group"), this, [this] { groupSelected(); })->setEnabled(can_edit);
  QMenu* move = menu.addMenu(tr("Move"));
  move->setEnabled(can_edit);
  move->addAction(tr("Up"), this, [this] { moveSelected(-1); });
  move->addAction(tr("Down"), this, [this] { moveSelected(+1); });
  move->addAction(tr("Into the group above"), this, [this] { indentSelected(); });
  move->addAction(tr("Out of its group"), this, [this] { outdentSelected(); });
  menu.addAction(tr("Copy"), this, [this] { copySelected(); })->setEnabled(node != nullptr);
  menu.addAction(tr("Paste"), this, [this] { paste(); })->setEnabled(clipboard_ != nullptr);
  menu.addAction(tr("Delete"), this, [this] { deleteSelected(); })->setEnabled(can_edit);
  if (node != nullptr && menu_hook_) {
    menu.addSeparator();
    menu_hook_(node, menu);
  }
}

void SceneBrowser::showContextMenu(const QPoint& global_pos) {
  QMenu menu(this);
  fillContextMenu(menu);
  menu.exec(global_pos);
}

}  // namespace aramis::gui
