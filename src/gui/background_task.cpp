#include "background_task.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <QEventLoop>
#include <QProgressDialog>
#include <QThread>

namespace aramis::gui {

namespace {
constexpr int kPollMs = 50;
}

void TaskProgress::setFraction(double fraction) {
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  steps_.store(static_cast<int>(std::lround(f * kSteps)), std::memory_order_relaxed);
}

double TaskProgress::fraction() const { return steps_.load(std::memory_order_relaxed) / double{kSteps}; }

BackgroundTask::BackgroundTask(QWidget* parent, const QString& title, Work work)
    : QObject(parent), work_(std::move(work)), parent_widget_(parent), title_(title) {
  connect(&poll_, &QTimer::timeout, this, [this] { showProgress(); });
}

BackgroundTask::~BackgroundTask() {
  if (thread_ != nullptr) {
    progress_.cancel();
    thread_->wait();
    delete thread_;
  }
  delete dialog_.data();
}

void BackgroundTask::showProgress() {
  const double f = progress_.fraction();
  if (f == shown_fraction_) return;
  shown_fraction_ = f;
  if (dialog_ != nullptr) dialog_->setValue(static_cast<int>(std::lround(f * TaskProgress::kSteps)));
  Q_EMIT progressed(f);
}

void BackgroundTask::start() {
  if (thread_ != nullptr) return;
  worker_failed_ = false;
  worker_error_.clear();
  thread_ = QThread::create([this] {
    try {
      work_(progress_);
    } catch (const std::exception& e) {
      worker_failed_ = true;
      worker_error_ = e.what();
    } catch (...) {
      worker_failed_ = true;
      worker_error_ = "unknown error";
    }
  });
  // Emitted by the worker thread as it ends; queued to this object's (the GUI) thread.
  connect(thread_, &QThread::finished, this, &BackgroundTask::onWorkerDone, Qt::QueuedConnection);
  if (dialog_ == nullptr && show_dialog_) {
    // Made here, not in the constructor: a QProgressDialog shows itself a while after it is made.
    dialog_ = new QProgressDialog(title_, tr("Cancel"), 0, TaskProgress::kSteps, parent_widget_);
    dialog_->setWindowTitle(title_);
    dialog_->setWindowModality(Qt::WindowModal);
    dialog_->setAutoClose(false);
    dialog_->setAutoReset(false);
    dialog_->setMinimumDuration(0);
    connect(dialog_, &QProgressDialog::canceled, this, [this] { progress_.cancel(); });
  }
  if (dialog_ != nullptr) {
    dialog_->setValue(0);
    dialog_->show();
  }
  shown_fraction_ = -1.0;
  poll_.start(kPollMs);
  thread_->start();
}

void BackgroundTask::onWorkerDone() {
  if (thread_ == nullptr) return;
  thread_->wait();  // joined: the worker's writes are visible from here on
  delete thread_;
  thread_ = nullptr;
  poll_.stop();
  showProgress();
  if (dialog_ != nullptr) dialog_->hide();
  outcome_ = workerOutcome();
  error_ = outcome_ == Outcome::Failed ? QString::fromStdString(worker_error_) : QString();
  Q_EMIT finished(outcome_);
}

BackgroundTask::Outcome BackgroundTask::workerOutcome() const {
  // A work that stops on cancel by throwing (from deep inside a library call) was cancelled, not failed.
  if (progress_.cancelled()) return Outcome::Cancelled;
  return worker_failed_ ? Outcome::Failed : Outcome::Finished;
}

BackgroundTask::Outcome BackgroundTask::run(QWidget* parent, const QString& title, const Work& work, QString* error) {
  BackgroundTask task(parent, title, work);
  QEventLoop loop;
  connect(&task, &BackgroundTask::finished, &loop, &QEventLoop::quit);
  task.start();
  loop.exec();
  if (error != nullptr) *error = task.error();
  return task.outcome();
}

}  // namespace aramis::gui
