// SPDX-License-Identifier: MIT
// Running formwork::Deform off the GUI thread, with progress and cancel. The engine's solver
// calls back after every iteration and stops when the callback says so; this class turns that
// into Qt signals on the GUI thread and keeps at most one solve running: starting a new one
// cancels the running one and runs the new one as soon as the old one has stopped (what the
// live sliders and the handle drag need).
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include <QObject>
#include <QString>

#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/mesh.h"
#include "formwork/plugin_registry.h"

namespace formwork_gui {

class SolveRunner : public QObject {
  Q_OBJECT

 public:
  /// `registry` must outlive the runner and not change while a solve runs.
  explicit SolveRunner(const formwork::PluginRegistry& registry, QObject* parent = nullptr);
  /// Cancels a running solve and waits for it to stop (a few milliseconds: one iteration).
  ~SolveRunner() override;

  /// Deforms `reference` as `setup` says (its solver callback is replaced by the runner's).
  /// If a solve is running, it is cancelled (it then ends with Cancelled(superseded = true))
  /// and this one starts after it; of several requests while one runs, only the last starts.
  void Start(formwork::Mesh reference, formwork::DeformationSetup setup);
  /// Cancels the running solve and drops a waiting one.
  void Cancel();
  bool running() const { return worker_.joinable(); }

 Q_SIGNALS:
  void Started(int max_iterations);
  /// After every solver iteration (0: the initial point).
  void Progress(int iteration, double cost);
  void Finished(std::shared_ptr<const formwork::DeformationResult> result);
  /// The solve stopped on request. `superseded`: because a newer one was started.
  void Cancelled(bool superseded);
  /// Deform threw: the engine's one-line message.
  void Failed(const QString& message);

 private:
  struct Request {
    formwork::Mesh reference;
    formwork::DeformationSetup setup;
  };
  void Launch(Request request);
  void OnWorkerDone(std::shared_ptr<const formwork::DeformationResult> result, const QString& error);

  const formwork::PluginRegistry& registry_;
  std::thread worker_;
  std::atomic<bool> cancel_{false};
  std::optional<Request> pending_;
  bool superseded_ = false;
};

}  // namespace formwork_gui
