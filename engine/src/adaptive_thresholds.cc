// SPDX-License-Identifier: MIT
#include "formwork/adaptive_thresholds.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "formwork/curve_network.h"
#include "formwork/error.h"
#include "formwork/paneling_design.h"
#include "formwork/reference_surface.h"

namespace formwork {
namespace {

// Barycentric weights of `point` in triangle `face` of `mesh`, clamped to the triangle (the
// closest point lies in it up to rounding).
Eigen::Vector3d Barycentric(const Positions& positions, const FaceIndices& faces, int face, const Eigen::Vector3d& point) {
  const Eigen::Vector3d a = positions.row(faces(face, 0)), b = positions.row(faces(face, 1)),
                        c = positions.row(faces(face, 2));
  const Eigen::Vector3d e0 = b - a, e1 = c - a, p = point - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = p.dot(e0), d21 = p.dot(e1);
  const double denominator = d00 * d11 - d01 * d01;
  if (!(denominator > 0)) return Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3);
  const double v = (d11 * d20 - d01 * d21) / denominator, w = (d00 * d21 - d01 * d20) / denominator;
  Eigen::Vector3d weights(1 - v - w, v, w);
  weights = weights.cwiseMax(0.0);
  return weights / weights.sum();
}

}  // namespace

std::string ThresholdSourceName(ThresholdSource source) {
  switch (source) {
    case ThresholdSource::kGlobal: return "global";
    case ThresholdSource::kList: return "list";
    case ThresholdSource::kField: return "field";
    case ThresholdSource::kVisibility: return "visibility";
  }
  return "global";
}

double VisibilityThreshold(double visibility, double nearest, double min, double max, double near, double far,
                           double full_visibility) {
  const double seen = std::clamp(visibility / full_visibility, 0.0, 1.0);
  double closeness = 0.0;
  if (std::isfinite(nearest)) {
    closeness = far > near ? std::clamp((far - nearest) / (far - near), 0.0, 1.0) : (nearest <= near ? 1.0 : 0.0);
  }
  const double weight = seen * closeness;
  return max - weight * (max - min);
}

SampleThresholds SampleThresholds::Global(int num_samples, double divergence, double kink) {
  SampleThresholds out;
  out.divergence = Eigen::VectorXd::Constant(num_samples, divergence);
  out.kink = Eigen::VectorXd::Constant(num_samples, kink);
  out.deviation = Eigen::VectorXd::Constant(num_samples, std::numeric_limits<double>::infinity());
  return out;
}

SampleThresholds ResolveSampleThresholds(const PanelingDesign& design, const ReferenceSurface& reference,
                                         const CurveNetwork& network, int num_threads) {
  const std::string where = design.path.empty() ? "design" : design.path;
  const int num_samples = network.num_samples();
  const AdaptiveThresholdDesign& adaptive = design.adaptive;
  SampleThresholds out = SampleThresholds::Global(num_samples, design.thresholds.divergence, design.thresholds.kink);

  if (adaptive.uses_visibility()) {
    const VisibilitySettings& settings = adaptive.visibility;
    std::vector<Eigen::Vector3d> viewpoints;
    try {
      viewpoints = SampleViewpoints(settings.paths, settings.viewpoint_spacing);
    } catch (const Error& e) {
      throw Error(where, fmt::format("adaptive_thresholds.visibility: {}", e.what()));
    }
    const auto start = std::chrono::steady_clock::now();
    const PointVisibility visibility = ComputeVisibility(design.reference, network.rest, viewpoints, num_threads);
    out.visibility_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.visibility = visibility.visibility;
    out.nearest = visibility.nearest;
    out.num_viewpoints = static_cast<int>(viewpoints.size());
  }

  // Per sample, the face of F's mesh its rest position lies on and the barycentric weights
  // there. The closest points come from a tree of the mesh itself, whose vertices the field
  // is given on (`reference` may be a subdivision limit surface with faces of its own).
  std::vector<int> faces;
  std::vector<Eigen::Vector3d> weights;
  const Positions positions = design.reference.positions();
  const FaceIndices corners = design.reference.faces();
  const auto interpolate = [&](const std::vector<double>& field, int l) {
    if (faces.empty()) {
      const ReferenceSurface mesh(design.reference);
      faces.resize(num_samples);
      weights.resize(num_samples);
      for (int s = 0; s < num_samples; ++s) {
        const SurfaceFoot foot = mesh.Closest(network.rest.row(s).transpose());
        faces[s] = foot.face;
        weights[s] = Barycentric(positions, corners, foot.face, foot.point);
      }
    }
    double value = 0;
    for (int k = 0; k < 3; ++k) value += weights[l][k] * field[corners(faces[l], k)];
    return value;
  };

  const auto resolve = [&](const ThresholdInput& input, Eigen::VectorXd* values, ThresholdSource* source) {
    *source = input.source;
    const std::string entry = input.entry.empty() ? "adaptive_thresholds" : input.entry;
    switch (input.source) {
      case ThresholdSource::kGlobal:
        return;
      case ThresholdSource::kList:
        if (static_cast<int>(input.values.size()) != num_samples) {
          throw Error(where, fmt::format("{}: has {} values, the curve network has {} samples (one value per "
                                         "sample, in the order of samples.csv)",
                                         entry, input.values.size(), num_samples));
        }
        for (int l = 0; l < num_samples; ++l) (*values)[l] = input.values[l];
        break;
      case ThresholdSource::kField:
        if (static_cast<int>(input.values.size()) != design.reference.num_vertices()) {
          throw Error(where, fmt::format("{}: has {} values, the reference surface has {} vertices (one value per "
                                         "vertex)",
                                         entry, input.values.size(), design.reference.num_vertices()));
        }
        for (int l = 0; l < num_samples; ++l) (*values)[l] = interpolate(input.values, l);
        break;
      case ThresholdSource::kVisibility: {
        if (!(input.min > 0) || !(input.min <= input.max) || !std::isfinite(input.max)) {
          throw Error(where, fmt::format("{}: needs 0 < min <= max, got [{}, {}]", entry, input.min, input.max));
        }
        const VisibilitySettings& settings = adaptive.visibility;
        const double far = settings.far > 0 ? settings.far : reference.diagonal();
        for (int l = 0; l < num_samples; ++l) {
          (*values)[l] = VisibilityThreshold(out.visibility[l], out.nearest[l], input.min, input.max, settings.near, far,
                                             settings.full_visibility);
        }
        break;
      }
    }
    for (int l = 0; l < num_samples; ++l) {
      if (!std::isfinite((*values)[l]) || !((*values)[l] > 0)) {
        throw Error(where, fmt::format("{}: the value for sample {} must be finite and > 0, got {}", entry, l, (*values)[l]));
      }
    }
  };
  resolve(adaptive.divergence, &out.divergence, &out.divergence_source);
  resolve(adaptive.kink, &out.kink, &out.kink_source);
  resolve(adaptive.deviation, &out.deviation, &out.deviation_source);
  return out;
}

}  // namespace formwork
