// SPDX-License-Identifier: MIT
// Local registration of a mold to a segment (formwork/panel_registration.h).
#include <gtest/gtest.h>

#include <random>

#include "formwork/panel_registration.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace {

std::unique_ptr<PanelType> Make(const std::string& id) {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  const PanelTypeDescriptor& descriptor = registry.GetPanelType(id);
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, {}));
}

// Samples on the boundary of the square [-h, h]^2 of a canonical surface, placed by `frame`.
SegmentGeometry Samples(const PanelType& type, const Eigen::VectorXd& shape, const Eigen::Isometry3d& frame, double h) {
  std::vector<Eigen::Vector3d> points, normals;
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 5; ++k) {
      const double t = -h + 2 * h * k / 5.0;
      Eigen::Vector2d uv = side == 0 ? Eigen::Vector2d(t, -h) : side == 1 ? Eigen::Vector2d(h, t)
                         : side == 2 ? Eigen::Vector2d(-t, h) : Eigen::Vector2d(-h, -t);
      // Project a point above the square onto the surface.
      const SurfacePoint p = type.ClosestPoint(shape, Eigen::Vector3d(uv.x(), uv.y(), 0.0));
      points.push_back(frame * p.point);
      normals.push_back(frame.linear() * p.normal);
    }
  }
  SegmentGeometry g;
  g.points.resize(points.size(), 3);
  g.normals.resize(points.size(), 3);
  for (size_t k = 0; k < points.size(); ++k) {
    g.points.row(k) = points[k].transpose();
    g.normals.row(k) = normals[k].transpose();
  }
  g.barycenter = g.points.colwise().mean().transpose();
  return g;
}

TEST(VariantFrame, LaysEveryVariantOntoTheSegment) {
  // A segment whose principal cubic is variant v of a mold cubic: placing the mold with
  // VariantFrame(v) must reproduce the segment's heights.
  const PanelCubic mold{0.05, -0.02, 0.003, -0.004, 0.002, 0.001};
  const std::array<PanelCubic, 8> variants = SymmetricVariants(mold);
  LocalFrame segment;
  segment.origin = Eigen::Vector3d(1, 2, 3);
  segment.axes = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  for (int v = 0; v < 8; ++v) {
    const Eigen::Isometry3d frame = VariantFrame(segment, v);
    EXPECT_NEAR(frame.linear().determinant(), 1.0, 1e-12);
    for (double x : {-1.0, 0.3, 0.8}) {
      for (double y : {-0.6, 0.2, 1.1}) {
        const Eigen::Vector3d local(x, y, variants[v].Evaluate(x, y));
        const Eigen::Vector3d world = segment.origin + segment.axes * local;
        const Eigen::Vector3d canonical = frame.inverse() * world;
        EXPECT_NEAR(canonical.z(), mold.Evaluate(canonical.x(), canonical.y()), 1e-12) << "variant " << v;
      }
    }
  }
}

TEST(RegisterPanel, RecoversAPerturbedPlacement) {
  for (const auto& [id, shape] : std::vector<std::pair<std::string, Eigen::VectorXd>>{
           {"panel.cylinder", (Eigen::VectorXd(1) << 8.0).finished()},
           {"panel.paraboloid", (Eigen::VectorXd(2) << 0.05, -0.03).finished()},
           {"panel.torus", (Eigen::VectorXd(3) << 6.0, 20.0, 0.4).finished()}}) {
    const std::unique_ptr<PanelType> type = Make(id);
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
    truth.translation() = Eigen::Vector3d(5, -2, 7);
    const SegmentGeometry segment = Samples(*type, shape, truth, 1.0);
    PanelPlacement placement{shape, truth};
    RegistrationWeights weights;
    EXPECT_LT(MeasurePlacement(*type, placement, segment, weights).max_divergence, 1e-9) << id;
    // Move it off by 2 cm and 1 degree; registration with the shape fixed brings it back.
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
    offset.linear() = Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d(1, 0.5, 0).normalized()).toRotationMatrix();
    offset.translation() = Eigen::Vector3d(0.01, -0.015, 0.005);
    placement.frame = offset * truth;
    const PlacementMeasure before = MeasurePlacement(*type, placement, segment, weights);
    const PlacementMeasure after = RegisterPanel(*type, segment, weights, ShapeFreedom::kPlacementOnly, 20, &placement);
    std::printf("%s: max divergence %.3g -> %.3g m, max angle %.3g -> %.3g rad\n", id.c_str(), before.max_divergence,
                after.max_divergence, before.max_angle, after.max_angle);
    EXPECT_GT(before.max_divergence, 5e-3) << id;
    EXPECT_LT(after.max_divergence, 1e-5) << id;
    EXPECT_LT(after.max_angle, 1e-5) << id;
  }
}

}  // namespace
}  // namespace formwork
