// SPDX-License-Identifier: MIT
// Derivative check of the example plugin with the engine's shipped checker
// (formwork/derivative_check.h): loads the built module given on the command line, as the
// engine would, and checks energy.bending's analytic Jacobians against finite differences on a
// closed mesh, an open one (boundary edges have no hinge) and the same in millimetres.
// Usage: energy_bending_check <path to energy_bending.so>; exit status 0 if every check passes.
#include <cstdio>
#include <string>

#include "formwork/derivative_check.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/plugin_loader.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <energy_bending module>\n", argv[0]);
    return 2;
  }
  formwork::PluginRegistry registry;
  formwork::PluginLoadReport load;
  formwork::LoadPluginModule(registry, argv[1], load);
  const formwork::EnergyBlockDescriptor* bending = registry.FindEnergyBlock("energy.bending");
  if (!bending) {
    std::fprintf(stderr, "energy.bending not loaded: %s\n", load.FailureSummary().c_str());
    return 1;
  }
  formwork::Mesh grid = formwork::MakePlaneGrid(2.0, 1.0, 8, 4);
  // Lift the grid into a saddle so that the rest angles are not all zero.
  formwork::Positions p = grid.positions();
  for (int i = 0; i < p.rows(); ++i) p(i, 2) = 0.3 * p(i, 0) * p(i, 1);
  grid.SetPositions(p);
  formwork::Mesh millimetres = formwork::MakeIcosphere(1e-3, 2);
  const formwork::Mesh meshes[] = {formwork::MakeIcosphere(1.0, 2), grid, millimetres};
  bool passed = true;
  try {
    for (const formwork::Mesh& mesh : meshes) {
      formwork::DerivativeCheckOptions options;
      options.num_configurations = 4;
      const formwork::DerivativeCheckReport report =
          formwork::CheckDerivatives(*bending, {{"weight", 2.0}}, mesh, {}, options);
      std::printf("%s\n", report.Summary().c_str());
      passed = passed && report.passed();
    }
  } catch (const formwork::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return passed ? 0 : 1;
}
