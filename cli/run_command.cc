// SPDX-License-Identifier: MIT
// `formwork run SCRIPT.py [ARGS...]`: runs a Python script headless in the embedded interpreter
// (formwork_python_embed), with the `formwork` module of this build importable and sharing this
// process's engine and plugins. Exits with the script's exit code.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "formwork/error.h"
#ifdef FORMWORK_HAVE_PYTHON
#include "formwork/python_embed.h"
#endif

namespace formwork::cli {

int RunCommandArgumentCount(int argc, const char* const* argv) {
  auto is_option = [](const std::string& arg) { return arg.size() > 1 && arg[0] == '-'; };
  int i = 1;
  // The app's own options (--help, --version) take no values, so the subcommand is the first
  // non-option.
  while (i < argc && is_option(argv[i]) && std::string(argv[i]) != "--") ++i;
  if (i >= argc || std::string(argv[i]) != "run") return argc;
  for (++i; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") return std::min(argc, i + 2);  // `run -- -odd-name.py`: the next one is the script
    if (!is_option(arg)) return i + 1;             // the script: everything after it is the script's
  }
  return argc;
}

Runner AddRunCommand(CLI::App& app, std::vector<std::string> script_args) {
  auto script = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "run",
      "Run a Python script headless, as `python SCRIPT.py ARGS...` would, with the formwork module "
      "of this build importable and the engine's plugins loaded");
  command->add_option("script", *script, "Python script (.py); everything after it goes to the script")
      ->required();
  command->footer(
      "ARGS after SCRIPT reach the script untouched as sys.argv[1:] (also those starting with '-').\n"
      "In the script: __name__ == \"__main__\", sys.executable is the configured Python, the script's\n"
      "folder comes first on sys.path, then the formwork package of this build and PYTHONPATH.\n"
      "Exit code: 0, or the code given to sys.exit(); 1 for an uncaught exception (traceback on\n"
      "stderr); 2 if the script cannot be read; 130 if interrupted by Ctrl-C (KeyboardInterrupt).\n");
  return [script, script_args = std::move(script_args)]() -> int {
#ifdef FORMWORK_HAVE_PYTHON
    return formwork::python::RunScript(*script, script_args);
#else
    throw Error("run", "this formwork was built without Python (configure with -DFORMWORK_BUILD_PYTHON=ON)");
#endif
  };
}

}  // namespace formwork::cli
