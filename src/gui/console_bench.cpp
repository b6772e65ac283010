#include "console_bench.hpp"

#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "aramis/control/launcher.hpp"
#include "aramis/kinematics/frame.hpp"
#include "endoscope_view.hpp"
#include "main_window.hpp"
#include "panels/online_panel.hpp"

namespace aramis::gui {

namespace {

constexpr double kRadiusMm = 15.0, kHz = 0.5;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(i, 1, v.size()) - 1];
}

struct Bench {
  Bench(EndoscopeView& e, OnlinePanel& p, std::shared_ptr<hal::HandStylus> s, double secs, std::function<void(int)> d)
      : endoscope(e), panel(p), stylus(std::move(s)), seconds(secs), done(std::move(d)) {}
  EndoscopeView& endoscope;
  OnlinePanel& panel;
  std::shared_ptr<hal::HandStylus> stylus;
  double seconds;
  std::function<void(int)> done;
  QTimer timer;
  std::chrono::steady_clock::time_point operating_since{};
  bool pressed = false, operating = false, retracting = false;
  std::vector<double> frame_ms;

  void tick() {
    const teleop::SessionPhase phase = panel.phase();
    if (retracting) {
      if (!panel.running()) finish();
      return;
    }
    if (phase == teleop::SessionPhase::Ready && !pressed) {
      panel.pedals().set("startstop", true);
      pressed = true;
      return;
    }
    panel.pedals().set("startstop", false);
    if (phase != teleop::SessionPhase::Operating) return;
    if (!operating) operating_since = std::chrono::steady_clock::now();
    operating = true;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - operating_since).count();
    const double a = 2.0 * kinematics::kPi * kHz * t;
    stylus->setPose(
        kinematics::translation(kinematics::Vector3(0.0, kRadiusMm * std::sin(a), kRadiusMm * (std::cos(a) - 1.0))));
    const std::vector<double> one = endoscope.benchFrames(1);
    frame_ms.insert(frame_ms.end(), one.begin(), one.end());
    if (t >= seconds) {
      retracting = true;
      panel.stop();
    }
  }

  void finish() {
    timer.stop();
    const auto latency = panel.liveLatency();
    const double f50 = quantile(frame_ms, 0.5), f99 = quantile(frame_ms, 0.99);
    std::printf(
        "{\"console_latency_ms\": {\"p50\": %.4f, \"p99\": %.4f, \"max\": %.4f, \"cycles\": %llu}, "
        "\"endoscope_frame_ms\": {\"p50\": %.3f, \"p99\": %.3f, \"frames\": %zu, \"fps_at_p50\": %.1f}, "
        "\"mode\": \"%s\", \"renderer\": \"%s\"}\n",
        latency ? latency->p50_ms : 0.0, latency ? latency->p99_ms : 0.0, latency ? latency->max_ms : 0.0,
        static_cast<unsigned long long>(latency ? latency->count : 0), f50, f99, frame_ms.size(),
        f50 > 0.0 ? 1000.0 / f50 : 0.0, toString(endoscope.mode()), endoscope.glRenderer().c_str());
    std::fflush(stdout);
    done(latency && latency->count > 0 && !frame_ms.empty() ? 0 : 1);
  }
};

}  // namespace

void startConsoleBench(MainWindow& window, EndoscopeView& endoscope, double seconds, std::function<void(int)> done) {
  OnlinePanel* panel = nullptr;  // no Q_OBJECT: findChild<OnlinePanel*> would take any widget
  for (QWidget* w : window.findChildren<QWidget*>())
    if ((panel = dynamic_cast<OnlinePanel*>(w)) != nullptr) break;
  const control::Launcher* launcher = window.model().launcher();
  std::shared_ptr<hal::HandStylus> stylus = launcher ? launcher->handStylus(0) : nullptr;
  if (!panel || !stylus || !window.model().controlUnit()) {
    std::fprintf(stderr, "aramis: --console-bench needs the running simulated set-up with a hand-driven master\n");
    done(1);
    return;
  }
  auto bench = std::make_shared<Bench>(endoscope, *panel, stylus, seconds, std::move(done));
  try {
    panel->setProgram("two-arms-manual");
    panel->setMasterSource(MasterSource::Live);
    panel->start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aramis: --console-bench: %s\n", e.what());
    bench->done(1);
    return;
  }
  bench->timer.setInterval(5);
  QObject::connect(&bench->timer, &QTimer::timeout, &window, [bench] { bench->tick(); });
  bench->timer.start();
  // The bench lives as long as its timer's connection (the lambda holds it).
}

}  // namespace aramis::gui
