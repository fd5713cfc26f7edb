// SPDX-License-Identifier: MIT
// Fake plugin modules for the loader tests, one per failure case, selected by a compile
// definition: FAKE_GOOD, FAKE_WRONG_ABI, FAKE_WRONG_ENGINE, FAKE_NO_ENTRY, FAKE_DUPLICATE (with
// FAKE_NAME), FAKE_THROW (1: formwork::Error, 2: std::exception, 3: something else).
#include <memory>
#include <stdexcept>

#include "formwork/error.h"
#include "formwork/plugin_api.h"

#define FORMWORK_FAKE_STR2(x) #x
#define FORMWORK_FAKE_STR(x) FORMWORK_FAKE_STR2(x)

namespace {

class NoEnergy final : public formwork::EnergyBlock {
 public:
  int AddResiduals(const formwork::EnergyContext&, ceres::Problem*) const override { return 0; }
};

formwork::EnergyBlockDescriptor Energy(const std::string& id) {
  formwork::EnergyBlockDescriptor descriptor;
  descriptor.id = id;
  descriptor.label = "Fake " + id;
  descriptor.create = [](const formwork::ParameterValues&) -> std::unique_ptr<formwork::EnergyBlock> {
    return std::make_unique<NoEnergy>();
  };
  return descriptor;
}

[[maybe_unused]] void Register(formwork::PluginRegistrar& registrar) {
#if defined(FAKE_GOOD)
  registrar.AddEnergyBlock(Energy("test.good_energy"));
  formwork::PanelTypeDescriptor panel;
  panel.id = "test.good_panel";
  panel.label = "Fake panel";
  panel.create = [](const formwork::ParameterValues&) -> std::unique_ptr<formwork::PanelType> {
    return nullptr;
  };
  registrar.AddPanelType(panel);
#elif defined(FAKE_DUPLICATE)
  registrar.AddEnergyBlock(Energy(std::string("test.only_") + FAKE_NAME));
  registrar.AddEnergyBlock(Energy("test.duplicate"));
#elif defined(FAKE_THROW)
  // Something is added before the throw: the loader must drop it.
  registrar.AddEnergyBlock(Energy("test.throws_" + std::to_string(FAKE_THROW)));
#if FAKE_THROW == 1
  throw formwork::Error("fake_throw", "formwork error from register");
#elif FAKE_THROW == 2
  throw std::logic_error("std exception from register");
#else
  throw 42;
#endif
#else
  registrar.AddEnergyBlock(Energy("test.should_not_load"));
#endif
}

}  // namespace

#if defined(FAKE_GOOD)
FORMWORK_PLUGIN("fake_good", Register)
#elif defined(FAKE_DUPLICATE)
FORMWORK_PLUGIN(FAKE_NAME, Register)
#elif defined(FAKE_THROW)
FORMWORK_PLUGIN("fake_throw_" FORMWORK_FAKE_STR(FAKE_THROW), Register)
#elif defined(FAKE_WRONG_ABI) || defined(FAKE_WRONG_ENGINE)
extern "C" __attribute__((visibility("default"))) const FormworkPluginInfo* formwork_plugin_entry() {
#if defined(FAKE_WRONG_ABI)
  static const FormworkPluginInfo info{FORMWORK_PLUGIN_ABI_VERSION + 998u, FORMWORK_VERSION_STRING,
                                       "fake_wrong_abi", &Register};
#else
  static const FormworkPluginInfo info{FORMWORK_PLUGIN_ABI_VERSION, "0.0.0-wrong",
                                       "fake_wrong_engine", &Register};
#endif
  return &info;
}
#elif defined(FAKE_NO_ENTRY)
// Exported, but under the wrong name.
extern "C" __attribute__((visibility("default"))) const FormworkPluginInfo* formwork_plugin_entry_v0() {
  return nullptr;
}
#endif
