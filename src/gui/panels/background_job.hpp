#pragma once
// Long work of a panel off the GUI thread (learning demonstrations): a QThread runs the work, a modal
// QProgressDialog shows its steps and offers Cancel. The work gets a Progress through which it reports each
// finished step and asks whether it was cancelled (an atomic flag; the work stops at its next step); the
// `done` callback runs on the GUI thread once the thread has finished. Kept small so that it can be swapped
// for the application's common background task (src/gui/background_task.hpp) at merge.
#include <QObject>
#include <QString>
#include <atomic>
#include <functional>
#include <memory>

class QProgressDialog;
class QThread;
class QWidget;

namespace aramis::gui {

class Progress {
 public:
  bool cancelled() const { return cancel_.load(std::memory_order_acquire); }
  void step(int done) { done_.store(done, std::memory_order_release); }
  int done() const { return done_.load(std::memory_order_acquire); }
  void cancel() { cancel_.store(true, std::memory_order_release); }

 private:
  std::atomic<bool> cancel_{false};
  std::atomic<int> done_{0};
};

class BackgroundJob : public QObject {
 public:
  // Starts `work` at once on its own thread; `steps` sizes the progress bar. `done(cancelled)` runs on the
  // GUI thread after the work returned. The job deletes itself afterwards.
  static BackgroundJob* start(QWidget* parent, const QString& label, int steps, std::function<void(Progress&)> work,
                              std::function<void(bool cancelled)> done);
  bool running() const;
  void cancel() { progress_->cancel(); }
  QProgressDialog* dialog() const { return dialog_; }

 private:
  BackgroundJob(QWidget* parent, const QString& label, int steps);
  ~BackgroundJob() override;

  std::shared_ptr<Progress> progress_ = std::make_shared<Progress>();
  QProgressDialog* dialog_ = nullptr;
  QThread* thread_ = nullptr;
};

}  // namespace aramis::gui
