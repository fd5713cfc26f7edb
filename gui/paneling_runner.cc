// SPDX-License-Identifier: MIT
#include "paneling_runner.h"

#include <exception>
#include <utility>

#include <QMetaObject>
#include <QPointer>

namespace formwork_gui {

PanelingRunner::PanelingRunner(const formwork::PluginRegistry& registry, QObject* parent)
    : QObject(parent), registry_(registry) {
  qRegisterMetaType<formwork::PanelingProgress>("formwork::PanelingProgress");
  qRegisterMetaType<std::shared_ptr<const PanelingRun>>("std::shared_ptr<const PanelingRun>");
}

PanelingRunner::~PanelingRunner() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

bool PanelingRunner::Start(formwork::PanelingDesign design, formwork::PanelingMode mode, int num_threads) {
  if (running()) return false;
  cancel_ = false;
  Q_EMIT Started();
  // The worker owns the design; it reaches the runner only through the atomic flag and
  // queued calls, which run on the GUI thread (and not at all once the runner is gone).
  QPointer<PanelingRunner> self(this);
  worker_ = std::thread([this, self, design = std::move(design), mode, num_threads]() mutable {
    formwork::PanelingOptions options;
    options.mode = mode;
    options.num_threads = num_threads;
    options.progress = [this, self](const formwork::PanelingProgress& progress) {
      QMetaObject::invokeMethod(this, [self, progress] {
        if (self) Q_EMIT self->Progress(progress);
      }, Qt::QueuedConnection);
      return !cancel_.load();
    };
    std::shared_ptr<PanelingRun> run;
    QString error;
    try {
      run = std::make_shared<PanelingRun>();
      run->result = formwork::RunPaneling(design, registry_, options);
      run->design = std::move(design);
      run->mode = mode;
    } catch (const std::exception& e) {
      run.reset();
      error = QString::fromStdString(e.what());
    }
    std::shared_ptr<const PanelingRun> done = run;
    QMetaObject::invokeMethod(this, [self, done, error] {
      if (self) self->OnWorkerDone(done, error);
    }, Qt::QueuedConnection);
  });
  return true;
}

void PanelingRunner::Cancel() {
  if (running()) cancel_ = true;
}

void PanelingRunner::OnWorkerDone(std::shared_ptr<const PanelingRun> run, const QString& error) {
  // The worker posted this as its last act; join waits at most for its return.
  if (worker_.joinable()) worker_.join();
  // RunPaneling reports a cancel as an error; a run that finished although Cancel came after
  // its last step is still a good result and is kept.
  if (run) {
    Q_EMIT Finished(run);
  } else if (cancel_.load()) {
    Q_EMIT Cancelled();
  } else {
    Q_EMIT Failed(error);
  }
}

}  // namespace formwork_gui
