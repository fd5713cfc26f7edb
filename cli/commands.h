// SPDX-License-Identifier: MIT
// Subcommands of `formwork`. Each registers itself on the app and returns the function that
// runs it; the function returns the process exit code and may throw formwork::Error.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace formwork::cli {

/// Exit codes shared by all subcommands.
enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,       ///< bad input or failed operation (message on stderr)
  kExitUsage = 2,       ///< wrong command line
  kExitDefects = 3,     ///< `info`: the mesh was read but has defects
};

using Runner = std::function<int()>;

Runner AddInfoCommand(CLI::App& app);
Runner AddPluginsCommand(CLI::App& app);
Runner AddDeformCommand(CLI::App& app);
Runner AddCurvatureCommand(CLI::App& app);
Runner AddImageCommand(CLI::App& app);
Runner AddPanelCommand(CLI::App& app);

}  // namespace formwork::cli
