#include "panels/background_job.hpp"

#include <QProgressDialog>
#include <QThread>
#include <QTimer>

namespace aramis::gui {

BackgroundJob::BackgroundJob(QWidget* parent, const QString& label, int steps) : QObject(parent) {
  dialog_ = new QProgressDialog(label, tr("Cancel"), 0, steps, parent);
  dialog_->setWindowModality(Qt::WindowModal);
  dialog_->setMinimumDuration(0);
  dialog_->setAutoClose(false);
  dialog_->setAutoReset(false);
  connect(dialog_, &QProgressDialog::canceled, this, [this] { progress_->cancel(); });
}

BackgroundJob::~BackgroundJob() {
  if (thread_) {
    thread_->wait();
    delete thread_;
  }
  delete dialog_;
}

bool BackgroundJob::running() const { return thread_ && thread_->isRunning(); }

BackgroundJob* BackgroundJob::start(QWidget* parent, const QString& label, int steps,
                                    std::function<void(Progress&)> work, std::function<void(bool)> done) {
  auto* job = new BackgroundJob(parent, label, steps);
  std::shared_ptr<Progress> progress = job->progress_;
  job->thread_ = QThread::create([progress, work = std::move(work)] { work(*progress); });
  auto* poll = new QTimer(job);
  connect(poll, &QTimer::timeout, job, [job, progress] { job->dialog_->setValue(progress->done()); });
  poll->start(50);
  connect(job->thread_, &QThread::finished, job, [job, progress, done = std::move(done)] {
    job->dialog_->setValue(progress->done());
    job->dialog_->hide();
    if (done) done(progress->cancelled());
    job->deleteLater();
  });
  job->dialog_->show();
  job->thread_->start();
  return job;
}

}  // namespace aramis::gui
