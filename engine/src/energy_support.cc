// SPDX-License-Identifier: MIT
// Shared checks of energy contexts (see energy_support.h).
#include "formwork/energy_support.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

void CheckVertexWeights(const char* id, const EnergyContext& context, int num_vertices) {
  if (!context.vertex_weights) return;
  const Eigen::VectorXd& weights = *context.vertex_weights;
  if (weights.size() != num_vertices) {
    throw Error(id, fmt::format("{} per-vertex weights for {} vertices", weights.size(), num_vertices));
  }
  for (int v = 0; v < num_vertices; ++v) {
    if (!(weights[v] >= 0) || !std::isfinite(weights[v])) {
      throw Error(id, fmt::format("per-vertex weight {} of vertex {} is not a finite value >= 0",
                                  weights[v], v));
    }
  }
}

double FaceVertexWeight(const EnergyContext& context, const FaceIndices& faces, int face) {
  if (!context.vertex_weights) return 1.0;
  const Eigen::VectorXd& weights = *context.vertex_weights;
  return (weights[faces(face, 0)] + weights[faces(face, 1)] + weights[faces(face, 2)]) / 3.0;
}

EvaluationCache::EvaluationCache(int num_threads) { set_num_threads(num_threads); }

void EvaluationCache::set_num_threads(int num_threads) { num_threads_ = std::max(1, num_threads); }

void EvaluationCache::Register(std::shared_ptr<SharedQuantities> quantities) {
  if (!quantities) throw Error("EvaluationCache", "cannot register null shared quantities");
  quantities_.push_back(std::move(quantities));
  prepared_ = false;
}

void EvaluationCache::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (new_evaluation_point) prepared_ = false;
  if (prepared_ && (has_jacobians_ || !evaluate_jacobians)) return;
  Refresh(evaluate_jacobians);
}

void EvaluationCache::Refresh(bool jacobians) {
  ++refreshes_;
  if (jacobians) ++jacobian_refreshes_;
  // Invalid until the passes have all run: an exception leaves the cache unprepared.
  prepared_ = false;
  for (const std::shared_ptr<SharedQuantities>& quantities : quantities_) {
    quantities->Begin(jacobians);
    for (int pass = 0; pass < quantities->num_passes(); ++pass) {
      const int size = quantities->pass_size(pass);
      const int threads = std::max(1, std::min(num_threads_, size / 64));
      if (threads == 1) {
        quantities->Compute(pass, 0, size, jacobians);
        continue;
      }
      std::vector<std::exception_ptr> errors(static_cast<size_t>(threads));
      auto work = [&](int t) {
        try {
          const int begin = static_cast<int>(static_cast<long>(size) * t / threads);
          const int end = static_cast<int>(static_cast<long>(size) * (t + 1) / threads);
          quantities->Compute(pass, begin, end, jacobians);
        } catch (...) {
          errors[static_cast<size_t>(t)] = std::current_exception();
        }
      };
      std::vector<std::thread> helpers;
      helpers.reserve(static_cast<size_t>(threads) - 1);
      for (int t = 1; t < threads; ++t) helpers.emplace_back(work, t);
      work(0);
      for (std::thread& helper : helpers) helper.join();
      for (const std::exception_ptr& error : errors) {
        if (error) std::rethrow_exception(error);
      }
    }
  }
  prepared_ = true;
  has_jacobians_ = jacobians;
}

long EvaluationCache::hits() const {
  long total = 0;
  for (const auto& quantities : quantities_) total += quantities->hits();
  return total;
}

long EvaluationCache::misses() const {
  long total = 0;
  for (const auto& quantities : quantities_) total += quantities->misses();
  return total;
}

}  // namespace formwork
