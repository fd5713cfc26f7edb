// SPDX-License-Identifier: MIT
// Running formwork::RunPaneling off the GUI thread, with progress and cancel. The engine calls
// its progress callback after every step (initialize, each discrete and continuous step, the
// final one) and stops when the callback returns false; this class turns that into Qt signals
// on the GUI thread. At most one run at a time: Start while one runs is refused.
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include <QObject>
#include <QString>

#include "formwork/paneling.h"
#include "formwork/paneling_design.h"
#include "formwork/plugin_registry.h"

namespace formwork_gui {

/// A finished run: the design it ran on (with the thresholds the GUI added), the mode and the
/// result, everything the output folder writer needs.
struct PanelingRun {
  formwork::PanelingDesign design;
  formwork::PanelingMode mode = formwork::PanelingMode::kFull;
  formwork::PanelingResult result;
};

class PanelingRunner : public QObject {
  Q_OBJECT

 public:
  /// `registry` must outlive the runner and not change while a run is going.
  explicit PanelingRunner(const formwork::PluginRegistry& registry, QObject* parent = nullptr);
  /// Cancels a running paneling and waits for it to stop (the end of the current step).
  ~PanelingRunner() override;

  /// Starts `design` in `mode` on `num_threads` threads. Returns false (and does nothing) if a
  /// run is still going.
  bool Start(formwork::PanelingDesign design, formwork::PanelingMode mode, int num_threads);
  /// Asks the running paneling to stop after its current step; it ends with Cancelled().
  void Cancel();
  bool running() const { return worker_.joinable(); }

 Q_SIGNALS:
  void Started();
  /// After every step of the run.
  void Progress(const formwork::PanelingProgress& progress);
  void Finished(std::shared_ptr<const PanelingRun> run);
  void Cancelled();
  /// RunPaneling threw: the engine's one-line message.
  void Failed(const QString& message);

 private:
  void OnWorkerDone(std::shared_ptr<const PanelingRun> run, const QString& error);

  const formwork::PluginRegistry& registry_;
  std::thread worker_;
  std::atomic<bool> cancel_{false};
};

}  // namespace formwork_gui
