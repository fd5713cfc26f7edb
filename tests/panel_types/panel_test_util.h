// SPDX-License-Identifier: MIT
// Shared helpers of the panel type tests: loading a panel type from the build tree's plugin
// folder, random rigid frames, and the error text of a failing fit.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "formwork/error.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace panel_test {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

inline std::unique_ptr<PanelType> MakePanelType(const std::string& id, const std::string& module) {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  const PanelTypeDescriptor* descriptor = registry.FindPanelType(id);
  if (!descriptor) {
    ADD_FAILURE() << id << " not loaded from " << FORMWORK_PLUGIN_BUILD_DIR << ":\n"
                  << report.FailureSummary();
    std::abort();
  }
  EXPECT_EQ(registry.ModuleOf(id), module);
  return descriptor->create(ResolveParameters(descriptor->id, descriptor->parameters, {}));
}

inline Eigen::Isometry3d RandomFrame(std::mt19937& generator) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond rotation(normal(generator), normal(generator), normal(generator), normal(generator));
  rotation.normalize();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = rotation.toRotationMatrix();
  frame.translation() = Eigen::Vector3d(normal(generator), normal(generator), normal(generator)) * 3.0;
  return frame;
}

inline std::string FitError(const PanelType& type, const Points& points) {
  try {
    type.Fit(points);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

}  // namespace panel_test
}  // namespace formwork
