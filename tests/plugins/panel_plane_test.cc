// SPDX-License-Identifier: MIT
// panel.plane, loaded from the build tree's plugin folder: exact and noisy fits, the fitted
// frame, closest points, and clear errors on input that determines no plane.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "formwork/error.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

std::unique_ptr<PanelType> MakePlane() {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  const PanelTypeDescriptor* descriptor = registry.FindPanelType("panel.plane");
  if (!descriptor) {
    ADD_FAILURE() << "panel.plane not loaded from " << FORMWORK_PLUGIN_BUILD_DIR << ":\n"
                  << report.FailureSummary();
    std::abort();
  }
  EXPECT_EQ(registry.ModuleOf("panel.plane"), "panel_plane");
  return descriptor->create(ResolveParameters(descriptor->id, descriptor->parameters, {}));
}

// `count` points on the plane through `origin` spanned by `u`, `v`, offset along the normal by
// Gaussian noise of standard deviation `sigma`.
Points PlanePoints(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                   int count, double sigma, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  const Eigen::Vector3d normal = u.cross(v).normalized();
  Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    const double offset = sigma > 0 ? noise(generator) : 0.0;
    points.row(i) = (origin + uniform(generator) * u + uniform(generator) * v + offset * normal).transpose();
  }
  return points;
}

std::string FitError(const PanelType& plane, const Points& points) {
  try {
    plane.Fit(points);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(PanelPlane, TypeFacts) {
  const auto plane = MakePlane();
  ASSERT_NE(plane, nullptr);
  EXPECT_EQ(plane->num_shape_parameters(), 0);
  EXPECT_EQ(plane->mold_cost(), 1.0);
}

TEST(PanelPlane, FitsExactPlanePoints) {
  const auto plane = MakePlane();
  const Eigen::Vector3d origin(1.0, -2.0, 3.0);
  const Eigen::Vector3d u(2.0, 0.5, -1.0), v(0.0, 1.0, 1.5);
  const Points points = PlanePoints(origin, u, v, 50, 0.0, 1);
  const PanelFit fit = plane->Fit(points);
  EXPECT_EQ(fit.shape.size(), 0);
  EXPECT_LT(fit.rms_distance, 1e-12);
  // The frame is rigid and maps the canonical plane z = 0 onto the points' plane.
  const Eigen::Matrix3d rotation = fit.frame.linear();
  EXPECT_LT((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d normal = rotation.col(2);
  EXPECT_NEAR(std::abs(normal.dot(u.cross(v).normalized())), 1.0, 1e-12);
  EXPECT_LT((fit.frame.translation() - points.colwise().mean().transpose()).norm(), 1e-12)
      << "origin at the centroid";
  for (int i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d canonical = fit.frame.inverse() * Eigen::Vector3d(points.row(i).transpose());
    EXPECT_NEAR(canonical.z(), 0.0, 1e-12);
  }
  // A canonical point maps into the plane: its offset from the origin is orthogonal to u x v.
  const Eigen::Vector3d world = fit.frame * Eigen::Vector3d(0.3, -0.7, 0.0);
  EXPECT_NEAR((world - origin).dot(u.cross(v).normalized()), 0.0, 1e-12);
}

TEST(PanelPlane, FitsNoisyPoints) {
  const auto plane = MakePlane();
  const Eigen::Vector3d u(1.0, 0.0, 0.2), v(0.0, 1.0, -0.1);
  const double sigma = 0.01;
  const Points points = PlanePoints(Eigen::Vector3d(0, 0, 5), u, v, 2000, sigma, 2);
  const PanelFit fit = plane->Fit(points);
  // The least-squares plane's rms is the noise level (slightly below: the fit absorbs some).
  EXPECT_NEAR(fit.rms_distance, sigma, 0.1 * sigma);
  const Eigen::Vector3d normal = fit.frame.linear().col(2);
  EXPECT_GT(std::abs(normal.dot(u.cross(v).normalized())), 1 - 1e-4);
  // rms_distance is the rms of the points' canonical z.
  double sum = 0;
  for (int i = 0; i < points.rows(); ++i) {
    sum += std::pow((fit.frame.inverse() * Eigen::Vector3d(points.row(i).transpose())).z(), 2);
  }
  EXPECT_NEAR(fit.rms_distance, std::sqrt(sum / points.rows()), 1e-12);
}

TEST(PanelPlane, ClosestPointIsTheProjection) {
  const auto plane = MakePlane();
  const SurfacePoint closest = plane->ClosestPoint(Eigen::VectorXd(0), Eigen::Vector3d(1.5, -2.0, 0.75));
  EXPECT_EQ(closest.point, Eigen::Vector3d(1.5, -2.0, 0.0));
  EXPECT_EQ(closest.normal, Eigen::Vector3d::UnitZ());
  const SurfacePoint below = plane->ClosestPoint(Eigen::VectorXd(0), Eigen::Vector3d(0.0, 0.0, -3.0));
  EXPECT_EQ(below.point, Eigen::Vector3d::Zero());
  EXPECT_THROW(plane->ClosestPoint(Eigen::VectorXd::Ones(1), Eigen::Vector3d::Zero()), Error);
}

TEST(PanelPlane, RejectsTooFewPoints) {
  const auto plane = MakePlane();
  Points two(2, 3);
  two << 0, 0, 0, 1, 0, 0;
  const std::string message = FitError(*plane, two);
  EXPECT_NE(message.find("panel.plane"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 3 points"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
}

TEST(PanelPlane, RejectsCollinearAndCoincidentPoints) {
  const auto plane = MakePlane();
  for (double scale : {1e-3, 1.0, 1e3}) {
    Points collinear(5, 3);
    for (int i = 0; i < 5; ++i) collinear.row(i) = scale * Eigen::RowVector3d(1 + 0.5 * i, 2 - i, 3 + 2.0 * i);
    const std::string message = FitError(*plane, collinear);
    EXPECT_NE(message.find("collinear"), std::string::npos) << scale << ": " << message;
    Points coincident = Points::Constant(4, 3, 0.0);
    coincident.rowwise() += scale * Eigen::RowVector3d(0.1, 0.2, 0.3);
    EXPECT_NE(FitError(*plane, coincident).find("coincide"), std::string::npos) << scale;
    // A small but real triangle at the same scale is fine.
    Points triangle(3, 3);
    triangle << 0, 0, 0, 1, 0, 0, 0, 1, 0;
    EXPECT_EQ(FitError(*plane, triangle * scale), "") << scale;
  }
  EXPECT_NE(FitError(*plane, Points::Zero(3, 3)).find("coincide"), std::string::npos);
}

}  // namespace
}  // namespace formwork
