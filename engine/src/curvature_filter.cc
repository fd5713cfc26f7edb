// SPDX-License-Identifier: MIT
// The curvature-domain filters of thesis 3.6 on per-vertex target principal curvatures.
#include "formwork/curvature_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "formwork/curvature_field.h"
#include "formwork/curvature_tensor.h"
#include "formwork/error.h"

namespace formwork {

Eigen::VectorXd CurvatureTargets::Interleaved() const {
  Eigen::VectorXd out(2 * kappa1.size());
  for (Eigen::Index v = 0; v < kappa1.size(); ++v) {
    out[2 * v] = kappa1[v];
    out[2 * v + 1] = kappa2[v];
  }
  return out;
}

Eigen::VectorXd CurvatureTargets::InterleavedUpper() const {
  if (!bounded()) return {};
  Eigen::VectorXd out(2 * kappa1_upper.size());
  for (Eigen::Index v = 0; v < kappa1_upper.size(); ++v) {
    out[2 * v] = kappa1_upper[v];
    out[2 * v + 1] = kappa2_upper[v];
  }
  return out;
}

Eigen::ArrayXd CurvatureTargets::SquaredDistance(const CurvatureTargets& curvatures) const {
  // Point targets: the same expression as before intervals existed, so sigma is unchanged to
  // the last bit.
  if (!bounded()) {
    return (kappa1 - curvatures.kappa1).array().square() + (kappa2 - curvatures.kappa2).array().square();
  }
  const CurvatureTargets nearest = NearestTo(curvatures);
  return (nearest.kappa1 - curvatures.kappa1).array().square() +
         (nearest.kappa2 - curvatures.kappa2).array().square();
}

CurvatureTargets CurvatureTargets::NearestTo(const CurvatureTargets& curvatures) const {
  if (!bounded()) return {kappa1, kappa2, {}, {}};
  CurvatureTargets out{curvatures.kappa1, curvatures.kappa2, {}, {}};
  for (Eigen::Index v = 0; v < kappa1.size(); ++v) {
    out.kappa1[v] = std::clamp(out.kappa1[v], kappa1[v], kappa1_upper[v]);
    out.kappa2[v] = std::clamp(out.kappa2[v], kappa2[v], kappa2_upper[v]);
  }
  return out;
}

CurvatureTargets MeshCurvatureTargets(const Mesh& mesh, double radius) {
  CurvatureOptions options;
  options.radius = radius * AverageOneRingRadius(mesh);
  const PrincipalCurvatureField field = EstimatePrincipalCurvatures(mesh, options);
  return {field.kappa1, field.kappa2, {}, {}};
}

namespace {

// The vertices a filter writes: its region, or all.
std::vector<int> Written(const CurvatureFilter& filter, int num_vertices) {
  if (!filter.restricted) {
    std::vector<int> all(num_vertices);
    for (int v = 0; v < num_vertices; ++v) all[v] = v;
    return all;
  }
  for (int v : filter.region) {
    if (v < 0 || v >= num_vertices) throw Error(filter.label, fmt::format("region vertex {} is out of range", v));
  }
  return filter.region;
}

// One step of eq. (3.22) for one curvature: a normalized weighted average over N_i.
Eigen::VectorXd BilateralStep(const Positions& x, const std::vector<std::vector<int>>& neighbourhoods,
                              const std::vector<int>& written, const Eigen::VectorXd& kappa,
                              double sigma_spatial, double sigma_curvature) {
  Eigen::VectorXd out = kappa;
  const double inv_2ss = 1.0 / (2 * sigma_spatial * sigma_spatial);
  const double inv_2sc = 1.0 / (2 * sigma_curvature * sigma_curvature);
  for (int i : written) {
    double numerator = 0, denominator = 0;
    for (int j : neighbourhoods[i]) {
      const double d2 = (x.row(i) - x.row(j)).squaredNorm();
      const double dk = kappa[i] - kappa[j];
      const double w = std::exp(-d2 * inv_2ss - dk * dk * inv_2sc);
      numerator += w * kappa[j];
      denominator += w;
    }
    // N_i contains i itself with weight 1, so the denominator is at least 1.
    if (denominator > 0) out[i] = numerator / denominator;
  }
  return out;
}

}  // namespace

void ApplyCurvatureFilter(const Mesh& mesh, const CurvatureFilter& filter, CurvatureTargets& targets) {
  const int n = mesh.num_vertices();
  if (targets.kappa1.size() != n || targets.kappa2.size() != n) {
    throw Error(filter.label, fmt::format("targets for {} vertices on a mesh of {}", targets.kappa1.size(), n));
  }
  if (targets.bounded()) {
    throw Error(filter.label, "the targets are already intervals: a clamp with as_bound must be the last filter");
  }
  const std::vector<int> written = Written(filter, n);
  Eigen::VectorXd& k1 = targets.kappa1;
  Eigen::VectorXd& k2 = targets.kappa2;
  const std::string& type = filter.type;
  if (type == "scale") {
    for (int v : written) {
      k1[v] *= filter.kappa1;
      k2[v] *= filter.kappa2;
    }
  } else if (type == "constant") {
    for (int v : written) {
      if (filter.value1) k1[v] = *filter.value1;
      if (filter.value2) k2[v] = *filter.value2;
    }
  } else if (type == "negate") {
    for (int v : written) {
      if (filter.negate1) k1[v] = -k1[v];
      if (filter.negate2) k2[v] = -k2[v];
    }
  } else if (type == "clamp") {
    const double lo = filter.min.value_or(-std::numeric_limits<double>::infinity());
    const double hi = filter.max.value_or(std::numeric_limits<double>::infinity());
    if (lo > hi) throw Error(filter.label, fmt::format("min {} is above max {}", lo, hi));
    if (!filter.as_bound) {
      for (int v : written) {
        k1[v] = std::clamp(k1[v], lo, hi);
        k2[v] = std::clamp(k2[v], lo, hi);
      }
    } else {
      // Vertices outside the region keep their point targets: intervals of zero width.
      targets.kappa1_upper = k1;
      targets.kappa2_upper = k2;
      // A target beyond a bound is pinned to it; one inside may move towards the bounds given
      // but not away from them (a missing bound is infinite, so that end stays at the target).
      auto bound = [&](double t, double& lower, double& upper) {
        if (t < lo) {
          lower = upper = lo;
        } else if (t > hi) {
          lower = upper = hi;
        } else {
          lower = std::isfinite(lo) ? lo : t;
          upper = std::isfinite(hi) ? hi : t;
        }
      };
      std::vector<int> freed = written;
      if (filter.reach) {
        if (!(*filter.reach > 0)) throw Error(filter.label, "the reach must be positive");
        std::vector<bool> pinned(static_cast<size_t>(n), false);
        for (int v : written) {
          pinned[static_cast<size_t>(v)] = k1[v] < lo || k1[v] > hi || k2[v] < lo || k2[v] > hi;
        }
        const std::vector<std::vector<int>> balls = CurvatureRegions(mesh, *filter.reach * AverageOneRingRadius(mesh));
        // A pinned vertex is in its own ball, so it is always bounded; the vertices left out
        // have their targets inside the bounds and keep them as points.
        freed.clear();
        for (int v : written) {
          const std::vector<int>& ball = balls[static_cast<size_t>(v)];
          if (std::any_of(ball.begin(), ball.end(), [&](int u) { return pinned[static_cast<size_t>(u)]; })) {
            freed.push_back(v);
          }
        }
      }
      for (int v : freed) {
        bound(k1[v], k1[v], targets.kappa1_upper[v]);
        bound(k2[v], k2[v], targets.kappa2_upper[v]);
      }
    }
  } else if (type == "cross_scale") {
    if (!(filter.radius > 0)) throw Error(filter.label, "the radius must be positive");
    const CurvatureTargets coarse = MeshCurvatureTargets(mesh, filter.radius);
    for (int v : written) {
      k1[v] = coarse.kappa1[v];
      k2[v] = coarse.kappa2[v];
    }
  } else if (type == "enhance") {
    for (int v : written) {
      const double a1 = std::abs(k1[v]), a2 = std::abs(k2[v]);
      // The larger magnitude grows by amount * (|kappa_a| - |kappa_b|) >= 0, keeping its sign.
      if (a1 >= a2) {
        k1[v] += std::copysign(filter.amount * (a1 - a2), k1[v]);
      } else {
        k2[v] += std::copysign(filter.amount * (a2 - a1), k2[v]);
      }
    }
  } else if (type == "bilateral") {
    if (!(filter.sigma_spatial > 0) || !(filter.sigma_curvature > 0)) {
      throw Error(filter.label, "sigma_spatial and sigma_curvature must be positive");
    }
    const double unit = AverageOneRingRadius(mesh);
    const double sigma_spatial = filter.sigma_spatial * unit;
    // N_i: the vertices within two spatial deviations (phi_c < 0.14 beyond), connected to i
    // through the ball so that a thin part's other side does not leak in.
    const std::vector<std::vector<int>> neighbourhoods = CurvatureRegions(mesh, 2 * sigma_spatial);
    const Positions x = mesh.positions();
    for (int step = 0; step < filter.steps; ++step) {
      k1 = BilateralStep(x, neighbourhoods, written, k1, sigma_spatial, filter.sigma_curvature);
      k2 = BilateralStep(x, neighbourhoods, written, k2, sigma_spatial, filter.sigma_curvature);
    }
  } else {
    throw Error(filter.label, fmt::format("unknown filter type '{}' (expected scale, constant, negate, "
                                          "clamp, cross_scale, enhance or bilateral)", type));
  }
}

CurvatureTargets ApplyCurvatureFilters(const Mesh& mesh, const std::vector<CurvatureFilter>& filters,
                                       CurvatureTargets targets) {
  const CurvatureFilter* bounding = nullptr;
  for (const CurvatureFilter& filter : filters) {
    if (bounding) {
      throw Error(filter.label, fmt::format("comes after {}, a clamp with as_bound, which must be the last filter",
                                            bounding->label));
    }
    ApplyCurvatureFilter(mesh, filter, targets);
    if (targets.bounded()) bounding = &filter;
  }
  for (Eigen::Index v = 0; v < targets.kappa1.size(); ++v) {
    if (targets.kappa1[v] < targets.kappa2[v]) std::swap(targets.kappa1[v], targets.kappa2[v]);
    if (targets.bounded() && targets.kappa1_upper[v] < targets.kappa2_upper[v]) {
      std::swap(targets.kappa1_upper[v], targets.kappa2_upper[v]);
    }
  }
  return targets;
}

CurvatureTargets LayerTargets(const Mesh& mesh, const CurvatureLayer& layer) {
  return ApplyCurvatureFilters(mesh, layer.filters, MeshCurvatureTargets(mesh, layer.radius));
}

}  // namespace formwork
