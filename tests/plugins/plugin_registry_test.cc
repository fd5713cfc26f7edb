// SPDX-License-Identifier: MIT
// PluginRegistrar id validation and PluginRegistry merge (atomic, duplicates name both modules).
#include <gtest/gtest.h>

#include <string>

#include "formwork/error.h"
#include "formwork/plugin_registry.h"

namespace formwork {
namespace {

class NoEnergy final : public EnergyBlock {
 public:
  int AddResiduals(const EnergyContext&, ceres::Problem*) const override { return 0; }
};

EnergyBlockDescriptor Energy(const std::string& id) {
  EnergyBlockDescriptor descriptor;
  descriptor.id = id;
  descriptor.create = [](const ParameterValues&) -> std::unique_ptr<EnergyBlock> {
    return std::make_unique<NoEnergy>();
  };
  return descriptor;
}

PanelTypeDescriptor Panel(const std::string& id) {
  PanelTypeDescriptor descriptor;
  descriptor.id = id;
  descriptor.create = [](const ParameterValues&) -> std::unique_ptr<PanelType> { return nullptr; };
  return descriptor;
}

template <typename Call>
std::string ErrorOf(Call call) {
  try {
    call();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(PluginRegistrar, AcceptsDottedLowerCaseIds) {
  PluginRegistrar registrar;
  registrar.AddEnergyBlock(Energy("energy.position"));
  registrar.AddEnergyBlock(Energy("energy.curvature_2"));
  registrar.AddPanelType(Panel("panel.plane"));
  registrar.AddPanelType(Panel("panel.user.torus"));
  ASSERT_EQ(registrar.energy_blocks().size(), 2u);
  ASSERT_EQ(registrar.panel_types().size(), 2u);
  EXPECT_EQ(registrar.energy_blocks()[1].id, "energy.curvature_2");
}

TEST(PluginRegistrar, RejectsMalformedIds) {
  for (const std::string id : {"", "energy", "Energy.position", "energy.Position", "energy..x",
                               ".energy", "energy.", "energy.position ", "energy-x.y", "2d.plane",
                               "energy.2d"}) {
    PluginRegistrar registrar;
    const std::string message = ErrorOf([&] { registrar.AddEnergyBlock(Energy(id)); });
    EXPECT_NE(message, "") << "accepted id '" << id << "'";
    if (!id.empty()) {
      EXPECT_NE(message.find("'" + id + "'"), std::string::npos) << message;
    }
    EXPECT_TRUE(registrar.energy_blocks().empty());
    EXPECT_NE(ErrorOf([&] { registrar.AddPanelType(Panel(id)); }), "") << id;
  }
}

TEST(PluginRegistrar, RejectsDuplicatesAcrossKinds) {
  PluginRegistrar registrar;
  registrar.AddEnergyBlock(Energy("shared.id"));
  EXPECT_NE(ErrorOf([&] { registrar.AddEnergyBlock(Energy("shared.id")); }).find("twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { registrar.AddPanelType(Panel("shared.id")); }), "");
  EXPECT_EQ(registrar.energy_blocks().size(), 1u);
  EXPECT_TRUE(registrar.panel_types().empty());
}

TEST(PluginRegistrar, RejectsMissingFactory) {
  PluginRegistrar registrar;
  EnergyBlockDescriptor descriptor;
  descriptor.id = "energy.nothing";
  const std::string message = ErrorOf([&] { registrar.AddEnergyBlock(descriptor); });
  EXPECT_NE(message.find("factory"), std::string::npos) << message;
  PanelTypeDescriptor panel;
  panel.id = "panel.nothing";
  EXPECT_NE(ErrorOf([&] { registrar.AddPanelType(panel); }), "");
}

TEST(PluginRegistry, MergeFindAndModuleOf) {
  PluginRegistrar registrar;
  registrar.AddEnergyBlock(Energy("energy.b"));
  registrar.AddEnergyBlock(Energy("energy.a"));
  registrar.AddPanelType(Panel("panel.plane"));
  PluginRegistry registry;
  registry.Merge("module_one", registrar);
  ASSERT_NE(registry.FindEnergyBlock("energy.a"), nullptr);
  EXPECT_EQ(registry.FindEnergyBlock("panel.plane"), nullptr) << "kinds are separate";
  EXPECT_EQ(registry.GetPanelType("panel.plane").id, "panel.plane");
  EXPECT_EQ(registry.ModuleOf("energy.b"), "module_one");
  EXPECT_EQ(registry.ModuleOf("energy.none"), "");
  const auto blocks = registry.energy_blocks();
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0]->id, "energy.a") << "sorted by id";
  EXPECT_EQ(blocks[1]->id, "energy.b");
  const std::string message = ErrorOf([&] { registry.GetEnergyBlock("energy.c"); });
  EXPECT_NE(message.find("energy.c"), std::string::npos) << message;
  EXPECT_NE(message.find("energy.a, energy.b"), std::string::npos) << message;
  EXPECT_NE(ErrorOf([&] { registry.GetPanelType("panel.none"); }), "");
}

TEST(PluginRegistry, DuplicateMergeNamesBothModulesAndAddsNothing) {
  PluginRegistrar first;
  first.AddEnergyBlock(Energy("energy.shared"));
  PluginRegistrar second;
  second.AddEnergyBlock(Energy("energy.fresh"));
  second.AddPanelType(Panel("panel.fresh"));
  second.AddEnergyBlock(Energy("energy.shared"));
  PluginRegistry registry;
  registry.Merge("module_one", first);
  const std::string message = ErrorOf([&] { registry.Merge("module_two", second); });
  EXPECT_NE(message.find("energy.shared"), std::string::npos) << message;
  EXPECT_NE(message.find("module_one"), std::string::npos) << message;
  EXPECT_NE(message.find("module_two"), std::string::npos) << message;
  EXPECT_EQ(registry.FindEnergyBlock("energy.fresh"), nullptr);
  EXPECT_EQ(registry.FindPanelType("panel.fresh"), nullptr);
  EXPECT_EQ(registry.ModuleOf("energy.shared"), "module_one");
  EXPECT_EQ(registry.energy_blocks().size(), 1u);
}

}  // namespace
}  // namespace formwork
