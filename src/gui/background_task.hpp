#pragma once
// The one class for long work off the GUI thread (learning demonstrations, virtual-obstacle maps, applying a
// skill by the fluid): the work runs on a worker thread while a progress dialog with a Cancel button shows how
// far it got. The work function reports progress and polls for cancellation through TaskProgress (atomics only,
// so it may be called at any rate); it must not touch widgets or the Coin scene graph. progressed() and
// finished() are emitted on the GUI thread; finished() comes once the worker has been joined, so everything the
// work wrote is visible to its slots. Cancel is cooperative: the work stops at its next cancelled() check.
//
//   auto* task = new BackgroundTask(this, tr("Learning"), [=](TaskProgress& p) {
//     for (int i = 0; i < n && !p.cancelled(); ++i) { step(i); p.setFraction((i + 1.0) / n); }
//   });
//   connect(task, &BackgroundTask::finished, this, [=](BackgroundTask::Outcome o) { ...; task->deleteLater(); });
//   task->start();
#include <atomic>
#include <functional>
#include <string>

#include <QObject>
#include <QPointer>
#include <QProgressDialog>
#include <QString>
#include <QTimer>

class QThread;
class QWidget;

namespace aramis::gui {

class TaskProgress {
 public:
  static constexpr int kSteps = 1000;  // resolution of the fraction
  void setFraction(double fraction);   // clamped to [0, 1]
  double fraction() const;
  bool cancelled() const { return cancel_.load(std::memory_order_acquire); }
  void cancel() { cancel_.store(true, std::memory_order_release); }

 private:
  std::atomic<int> steps_{0};
  std::atomic<bool> cancel_{false};
};

class BackgroundTask : public QObject {
  Q_OBJECT

 public:
  enum class Outcome { Finished, Cancelled, Failed };
  using Work = std::function<void(TaskProgress&)>;

  // `parent` owns the task and its dialog (window-modal); the work is not started yet.
  BackgroundTask(QWidget* parent, const QString& title, Work work);
  ~BackgroundTask() override;  // cancels and waits for a running worker
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  void start();  // once per task: a cancelled task stays cancelled (make a new one to run again)
  bool running() const { return thread_ != nullptr; }
  void cancel() { progress_.cancel(); }
  Outcome outcome() const { return outcome_; }
  QString error() const { return error_; }  // the exception's message for Outcome::Failed
  const TaskProgress& progress() const { return progress_; }
  QProgressDialog* dialog() const { return dialog_; }  // null before start()
  // Without the dialog (before start()): a panel that shows progress itself, through progressed().
  void setDialogShown(bool shown) { show_dialog_ = shown; }

  // Runs `work` with the dialog and waits (in a local event loop, so the GUI stays live) for its outcome.
  static Outcome run(QWidget* parent, const QString& title, const Work& work, QString* error = nullptr);

 Q_SIGNALS:
  void finished(aramis::gui::BackgroundTask::Outcome outcome);
  // The fraction done, when it changed (polled every 50 ms while the worker runs).
  void progressed(double fraction);

 private:
  void onWorkerDone();
  void showProgress();
  Outcome workerOutcome() const;  // after the worker was joined

  Work work_;
  TaskProgress progress_;
  std::string worker_error_;  // written by the worker, read after it has been joined
  bool worker_failed_ = false;
  QThread* thread_ = nullptr;
  QWidget* parent_widget_;
  QString title_;
  QPointer<QProgressDialog> dialog_;  // a child of the parent widget, which may delete it first
  bool show_dialog_ = true;
  double shown_fraction_ = -1.0;
  QTimer poll_;
  Outcome outcome_ = Outcome::Finished;
  QString error_;
};

}  // namespace aramis::gui
