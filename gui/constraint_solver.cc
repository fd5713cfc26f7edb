// SPDX-License-Identifier: MIT
#include "constraint_solver.h"

#include <exception>
#include <utility>

#include <QMetaObject>
#include <QPointer>

namespace formwork_gui {

SolveRunner::SolveRunner(const formwork::PluginRegistry& registry, QObject* parent)
    : QObject(parent), registry_(registry) {}

SolveRunner::~SolveRunner() {
  pending_.reset();
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

void SolveRunner::Start(formwork::Mesh reference, formwork::DeformationSetup setup) {
  Request request{std::move(reference), std::move(setup)};
  if (running()) {
    pending_ = std::move(request);
    superseded_ = true;
    cancel_ = true;
    return;
  }
  Launch(std::move(request));
}

void SolveRunner::Cancel() {
  pending_.reset();
  superseded_ = false;
  if (running()) cancel_ = true;
}

void SolveRunner::Launch(Request request) {
  cancel_ = false;
  superseded_ = false;
  Q_EMIT Started(request.setup.solver.max_iterations);
  // The worker owns its copy of the request; it only touches the runner through the atomic
  // flag and queued calls, which run on the GUI thread after it posted them.
  QPointer<SolveRunner> self(this);
  worker_ = std::thread([this, self, request = std::move(request)]() mutable {
    request.setup.solver.callback = [this, self](const formwork::IterationReport& report) {
      const int iteration = report.iteration;
      const double cost = report.cost;
      QMetaObject::invokeMethod(this, [self, iteration, cost] {
        if (self) Q_EMIT self->Progress(iteration, cost);
      }, Qt::QueuedConnection);
      return !cancel_.load();
    };
    std::shared_ptr<const formwork::DeformationResult> result;
    QString error;
    try {
      result = std::make_shared<const formwork::DeformationResult>(
          formwork::Deform(request.reference, request.setup, registry_));
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(this, [self, result, error] {
      if (self) self->OnWorkerDone(result, error);
    }, Qt::QueuedConnection);
  });
}

void SolveRunner::OnWorkerDone(std::shared_ptr<const formwork::DeformationResult> result, const QString& error) {
  // The worker posted this as its last act; join waits at most for its return.
  if (worker_.joinable()) worker_.join();
  const bool cancelled = cancel_.load() || (result && result->summary.termination == "cancelled");
  const bool superseded = superseded_;
  if (!error.isEmpty()) {
    Q_EMIT Failed(error);
  } else if (cancelled) {
    Q_EMIT Cancelled(superseded);
  } else {
    Q_EMIT Finished(result);
  }
  if (pending_) {
    Request next = std::move(*pending_);
    pending_.reset();
    Launch(std::move(next));
  }
}

}  // namespace formwork_gui
