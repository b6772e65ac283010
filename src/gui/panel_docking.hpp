#pragma once
// Docks the work panels of src/gui/panels (key-frame editor, trajectory & learning panel, task editor, online
// GUI) in the main window, each built from a PanelContext bound to the window: previews go into its overlay
// group, shown joints into its preview state, the tip of a track is the forward kinematics of the model's
// measured joints, the scene objects are the scene browser's (MainWindow::sceneObjects, docs/gui-panels.md).
#include "aramis/storage/store.hpp"
#include "panels/panel_context.hpp"

namespace aramis::gui {

class MainWindow;

// The context the docked panels are built from (tests build a panel against a real window with it).
PanelContext panelContext(MainWindow& window, storage::Store& store);

// `store` must outlive the window's panels.
// `store_url`: the store's URL (unmasked), for the unit's recorder of a console session; empty: none.
void dockPanels(MainWindow& window, storage::Store& store, const std::string& store_url = {});

}  // namespace aramis::gui
