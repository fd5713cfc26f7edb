// SPDX-License-Identifier: MIT
// Subcommands of `formwork`. Each registers itself on the app and returns the function that
// runs it; the function returns the process exit code and may throw formwork::Error.
#pragma once

#include <functional>
#include <string>
#include <vector>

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
/// `formwork run SCRIPT [ARGS...]`; `script_args` are the ARGS, cut off argv before parsing
/// (RunCommandArgumentCount), since CLI11 would still parse options such as --help among them.
Runner AddRunCommand(CLI::App& app, std::vector<std::string> script_args);

/// How many leading entries of argv CLI11 should parse: all of them, except for `formwork
/// [--flags] run [--flags] SCRIPT ARGS...`, where it stops after SCRIPT (or after the entry that
/// follows a `--`), so the script gets ARGS untouched.
int RunCommandArgumentCount(int argc, const char* const* argv);

}  // namespace formwork::cli
