// SPDX-License-Identifier: MIT
// Per-face energies: one evaluation of each residual block, its r^2 assigned to faces by which
// mesh vertices its parameter blocks are.
#include "formwork/face_energies.h"

#include <ceres/cost_function.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

FaceEnergies EvaluateFaceEnergies(EnergyProblem& problem, const Mesh& mesh, const double* positions) {
  const int num_faces = mesh.num_faces();
  const int num_vertices = mesh.num_vertices();
  if (num_faces == 0) throw Error("face energies", "the mesh has no faces");
  const FaceIndices faces = mesh.faces();
  std::vector<std::vector<int>> vertex_faces(num_vertices);
  for (int f = 0; f < num_faces; ++f) {
    for (int k = 0; k < 3; ++k) vertex_faces[faces(f, k)].push_back(f);
  }

  FaceEnergies out;
  const auto& terms = problem.terms();
  out.values = Eigen::MatrixXd::Zero(num_faces, static_cast<Eigen::Index>(terms.size()));
  ceres::Problem& ceres_problem = problem.problem();
  bool first = true;
  std::vector<double> residuals;
  std::vector<double*> blocks;
  std::vector<int> vertices;
  std::unordered_map<int, int> counts;  // face -> how many of the block's vertices it holds
  std::vector<int> chosen;
  for (size_t t = 0; t < terms.size(); ++t) {
    out.terms.push_back(terms[t]->name);
    for (ceres::ResidualBlockId id : terms[t]->residual_blocks) {
      residuals.resize(static_cast<size_t>(ceres_problem.GetCostFunctionForResidualBlock(id)->num_residuals()));
      double cost = 0.0;
      // The first evaluation runs the cache (new point); the positions do not change after it.
      const bool ok = first ? ceres_problem.EvaluateResidualBlock(id, true, &cost, residuals.data(), nullptr)
                            : ceres_problem.EvaluateResidualBlockAssumingParametersUnchanged(
                                  id, true, &cost, residuals.data(), nullptr);
      first = false;
      // Ceres' cost is 1/2 rho(|r|^2); the solver's F counts rho(|r|^2).
      const double energy = 2.0 * cost;
      if (!ok || !std::isfinite(energy)) {
        throw Error("face energies", fmt::format("term '{}' cannot be evaluated at these positions "
                                                 "(a cost function refused them)", terms[t]->name));
      }
      if (energy == 0.0) continue;

      ceres_problem.GetParameterBlocksForResidualBlock(id, &blocks);
      vertices.clear();
      for (double* block : blocks) {
        const std::ptrdiff_t offset = block - positions;
        if (offset >= 0 && offset < 3 * static_cast<std::ptrdiff_t>(num_vertices) && offset % 3 == 0) {
          vertices.push_back(static_cast<int>(offset / 3));
        }
      }
      std::sort(vertices.begin(), vertices.end());
      vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
      counts.clear();
      for (int v : vertices) {
        for (int f : vertex_faces[v]) ++counts[f];
      }
      int most = 0;
      for (const auto& [f, count] : counts) most = std::max(most, count);
      chosen.clear();
      for (const auto& [f, count] : counts) {
        if (count == most) chosen.push_back(f);
      }
      if (chosen.empty()) {
        // Isolated vertices only, or no vertex at all: nothing locates it.
        out.values.col(static_cast<Eigen::Index>(t)).array() += energy / num_faces;
        continue;
      }
      const double share = energy / static_cast<double>(chosen.size());
      for (int f : chosen) out.values(f, static_cast<Eigen::Index>(t)) += share;
    }
  }
  return out;
}

}  // namespace formwork
