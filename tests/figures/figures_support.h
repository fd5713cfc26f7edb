// SPDX-License-Identifier: MIT
// Helpers shared by the thesis-figure tests (Eigensatz 2010, chapter 3): the energy plugins of
// the build tree, a one-line print of a deformation's outcome, and the measurements the figures
// are judged by (spread of the radius, patch areas, normals).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "formwork/deformation.h"
#include "formwork/geometry.h"
#include "formwork/mesh.h"
#include "formwork/plugin_loader.h"
#include "build_tree_plugins.h"

namespace formwork {
namespace figures {

inline const PluginRegistry& Plugins() { return testing::BuildTreePlugins(); }

// Prints the solve and every constraint's numbers on a few lines starting with `name`.
inline void Print(const std::string& name, const DeformationResult& result) {
  double mean_step = 0;
  const auto& reports = result.summary.iterations_report;
  for (size_t k = 1; k < reports.size(); ++k) mean_step += reports[k].step_size;
  if (reports.size() > 1) mean_step /= static_cast<double>(reports.size() - 1);
  std::cout << name << ": " << result.summary.termination << " after " << result.summary.iterations
            << " iterations (mean step size " << mean_step << "), " << result.summary.seconds
            << " s, F " << result.summary.initial_cost << " -> " << result.summary.final_cost << "\n";
  for (const ConstraintOutcome& c : result.constraints) {
    std::cout << "  " << c.label << ": target " << c.target << " initial " << c.initial
              << " achieved " << c.achieved << " relative error " << c.relative_error << "\n";
  }
}

// The mesh with the result's positions.
inline Mesh Deformed(const Mesh& reference, const DeformationResult& result) {
  Mesh deformed = reference;
  deformed.SetPositions(result.positions);
  return deformed;
}

// Standard deviation over mean of the vertices' distances from their centroid: 0 on a sphere.
inline double RadiusSpread(const Positions& positions) {
  const Eigen::RowVector3d centroid = positions.colwise().mean();
  const Eigen::ArrayXd radius = (positions.rowwise() - centroid).rowwise().norm().array();
  const double mean = radius.mean();
  return std::sqrt((radius - mean).square().mean()) / mean;
}

inline double PatchArea(const Mesh& mesh, const std::vector<int>& faces) {
  const Eigen::VectorXd areas = FaceAreas(mesh);
  double area = 0;
  for (int f : faces) area += areas[f];
  return area;
}

inline double RelativeError(double achieved, double target) { return std::abs(achieved - target) / std::abs(target); }

}  // namespace figures
}  // namespace formwork
