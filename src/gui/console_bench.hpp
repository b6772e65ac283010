#pragma once
// aramis --console-bench SECONDS (docs/teleop.md "Latency with the GUI"): the latency of the live console while
// the GUI renders. The online panel starts a live session (two-arms-manual) on the running simulated set-up, the
// startstop pedal is pressed once the instruments are in, the right master's hand stylus is moved on a circle from
// the GUI thread (as the master pad would) and the endoscope's view renders frame after frame on the GUI thread
// for SECONDS of operation. Then the session retracts and one JSON line goes to stdout: the console loop's stylus
// sample to joint command latency (p50, p99, max, cycles) and the endoscope's frame times (p50, p99, frames/s).
#include <functional>

namespace aramis::gui {

class EndoscopeView;
class MainWindow;

// Schedules the benchmark on the window's event loop; `done(exit_code)` is called at the end (0 ok, 1 failed).
void startConsoleBench(MainWindow& window, EndoscopeView& endoscope, double seconds, std::function<void(int)> done);

}  // namespace aramis::gui
