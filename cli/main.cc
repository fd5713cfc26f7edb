// SPDX-License-Identifier: MIT
// Entry point of `formwork`: parses the command line and runs one subcommand. Every error
// reaches the user as one line on stderr with a non-zero exit code.
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "commands.h"
#include "formwork/error.h"
#include "formwork/version.h"

int main(int argc, char** argv) {
  using namespace formwork::cli;
  CLI::App app{"Formwork: constraint-based surface processing", "formwork"};
  app.set_version_flag("--version", FORMWORK_VERSION_STRING);
  app.require_subcommand(1);
  std::map<const CLI::App*, Runner> runners;
  auto add = [&](Runner runner) { runners[app.get_subcommands({}).back()] = std::move(runner); };
  add(AddInfoCommand(app));
  add(AddPluginsCommand(app));
  add(AddDeformCommand(app));
  add(AddCurvatureCommand(app));
  add(AddImageCommand(app));
  add(AddPanelCommand(app));
  const int parsed = RunCommandArgumentCount(argc, argv);
  add(AddRunCommand(app, std::vector<std::string>(argv + parsed, argv + argc)));

  try {
    app.parse(parsed, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "formwork: " << e.what() << " (see formwork --help)\n";
    return kExitUsage;
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    try {
      return runners.at(sub)();
    } catch (const formwork::Error& e) {
      std::cerr << "formwork " << sub->get_name() << ": " << e.what() << "\n";
      return kExitError;
    } catch (const std::exception& e) {
      std::cerr << "formwork " << sub->get_name() << ": internal error: " << e.what() << "\n";
      return kExitError;
    }
  }
  return kExitUsage;
}
