// SPDX-License-Identifier: MIT
// panel.torus, loaded from the build tree's plugin folder: exact closest points and normals,
// fits of randomly placed torus patches, errors, and the Taylor cubic at the origin against
// TorusCubic of panel_metric.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "formwork/panel_metric.h"
#include "panel_test_util.h"

namespace formwork {
namespace {

using panel_test::FitError;
using panel_test::MakePanelType;
using panel_test::Points;
using panel_test::RandomFrame;

std::unique_ptr<PanelType> MakeTorus() { return MakePanelType("panel.torus", "panel_torus"); }

// The canonical torus at meridian angle s and parallel angle phi (s = sigma, phi = 0 is the
// origin), written independently of the plugin from the frame of TorusCubic.
Eigen::Vector3d TorusPoint(double r1, double r2, double sigma, double s, double phi) {
  const Eigen::Vector3d centre(-r2 * std::sin(sigma), 0.0, r1 + r2 * std::cos(sigma));
  const Eigen::Vector3d radial(std::sin(sigma), 0.0, -std::cos(sigma));
  const Eigen::Vector3d around(0.0, -1.0, 0.0);
  const Eigen::Vector3d axis(-std::cos(sigma), 0.0, -std::sin(sigma));
  return centre + (r2 + r1 * std::cos(s)) * (std::cos(phi) * radial + std::sin(phi) * around) +
         r1 * std::sin(s) * axis;
}

Points Samples(const Eigen::Vector3d& shape, double half_angle, const Eigen::Isometry3d& frame, int count,
               std::mt19937& generator) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    const double s = shape[2] + half_angle * uniform(generator), phi = half_angle * uniform(generator);
    points.row(i) = (frame * TorusPoint(shape[0], shape[1], shape[2], s, phi)).transpose();
  }
  return points;
}

TEST(PanelTorus, TypeFacts) {
  const auto torus = MakeTorus();
  EXPECT_EQ(torus->num_shape_parameters(), 3);
  EXPECT_EQ(torus->mold_cost(), 4.0);
  EXPECT_GT(torus->mold_cost(), MakePanelType("panel.paraboloid", "panel_paraboloid")->mold_cost());
}

TEST(PanelTorus, ClosestPointIsExact) {
  const auto torus = MakeTorus();
  std::mt19937 generator(37);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::Vector3d shape(1.0, 3.0, 0.6);
  const SurfacePoint origin = torus->ClosestPoint(shape, Eigen::Vector3d(0, 0, 0.2));
  EXPECT_LT(origin.point.norm(), 1e-15);
  EXPECT_LT((origin.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  double worst_on_surface = 0, worst_perpendicular = 0, worst_excess = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d p = TorusPoint(1.0, 3.0, 0.6, 0.6 + uniform(generator), 0.5 * uniform(generator)) +
                              0.4 * Eigen::Vector3d(uniform(generator), uniform(generator), uniform(generator));
    const SurfacePoint foot = torus->ClosestPoint(shape, p);
    EXPECT_NEAR(foot.normal.norm(), 1.0, 1e-14);
    worst_perpendicular = std::max(worst_perpendicular, (p - foot.point).cross(foot.normal).norm());
    double sampled = std::numeric_limits<double>::infinity(), on_surface = sampled;
    for (int i = 0; i < 1500; ++i) {
      for (int j = 0; j < 1500; ++j) {
        const Eigen::Vector3d q = TorusPoint(1.0, 3.0, 0.6, 2.0 * M_PI * i / 1500.0, 2.0 * M_PI * j / 1500.0);
        sampled = std::min(sampled, (p - q).norm());
        on_surface = std::min(on_surface, (foot.point - q).norm());
      }
    }
    worst_excess = std::max(worst_excess, (p - foot.point).norm() - sampled);
    // The foot lies on the torus: its distance to the ring of meridian centres is R1.
    const Eigen::Vector3d centre(-3.0 * std::sin(0.6), 0.0, 1.0 + 3.0 * std::cos(0.6));
    const Eigen::Vector3d axis(-std::cos(0.6), 0.0, -std::sin(0.6));
    const Eigen::Vector3d v = foot.point - centre;
    const double h = v.dot(axis), rho = (v - h * axis).norm();
    worst_on_surface = std::max(worst_on_surface, std::abs(std::hypot(rho - 3.0, h) - 1.0));
  }
  std::printf("torus closest point: on surface %.3g, |(p - f) x n| %.3g, distance - sampled min %.3g\n",
              worst_on_surface, worst_perpendicular, worst_excess);
  EXPECT_LT(worst_on_surface, 1e-12);
  EXPECT_LT(worst_perpendicular, 1e-12);
  EXPECT_LE(worst_excess, 1e-12);
}

TEST(PanelTorus, FitRecoversRandomTori) {
  const auto torus = MakeTorus();
  std::mt19937 generator(41);
  const Eigen::Vector3d shapes[] = {{1.0, 3.0, 0.6}, {2.0, 5.0, 1.2}, {1.5, 4.0, 0.0}};
  for (const Eigen::Vector3d& shape : shapes) {
    for (int trial = 0; trial < 2; ++trial) {
      const Eigen::Isometry3d frame = RandomFrame(generator);
      const PanelFit fit = torus->Fit(Samples(shape, 0.3, frame, 120, generator));
      ASSERT_EQ(fit.shape.size(), 3);
      // sigma only says where on the meridian the frame origin sits (the fit keeps it near the
      // segment's centre), so compare R1, R2 and the torus itself: centre and axis in world.
      auto centre = [](const Eigen::Isometry3d& f, const Eigen::Vector3d& m) {
        return f * Eigen::Vector3d(-m[1] * std::sin(m[2]), 0.0, m[0] + m[1] * std::cos(m[2]));
      };
      auto axis = [](const Eigen::Isometry3d& f, const Eigen::Vector3d& m) {
        return Eigen::Vector3d(f.linear() * Eigen::Vector3d(-std::cos(m[2]), 0.0, -std::sin(m[2])));
      };
      const Eigen::Vector3d fitted = fit.shape;
      const double centre_error = (centre(fit.frame, fitted) - centre(frame, shape)).norm();
      const double axis_error = 1.0 - std::abs(axis(fit.frame, fitted).dot(axis(frame, shape)));
      std::printf("torus (%g, %g, %g): fitted (%.12g, %.12g, %.6g), R error %.3g, centre error %.3g, "
                  "1 - |axis cos| %.3g, rms %.3g\n", shape[0], shape[1], shape[2], fit.shape[0], fit.shape[1],
                  fit.shape[2], (fit.shape.head<2>() - shape.head<2>()).norm(), centre_error, axis_error,
                  fit.rms_distance);
      EXPECT_LT((fit.shape.head<2>() - shape.head<2>()).norm(), 1e-8);
      EXPECT_LT(centre_error, 1e-8);
      EXPECT_LT(axis_error, 1e-12);
      EXPECT_NEAR(fit.shape[2], shape[2], 0.1) << "the origin stays near the patch centre";
      EXPECT_LT(fit.rms_distance, 1e-10);
    }
  }
}

TEST(PanelTorus, FitRejectsTooFewAndCoincidentPoints) {
  const auto torus = MakeTorus();
  std::mt19937 generator(43);
  const Points few = Samples(Eigen::Vector3d(1.0, 3.0, 0.5), 0.3, Eigen::Isometry3d::Identity(), 4, generator);
  EXPECT_NE(FitError(*torus, few).find("at least 10"), std::string::npos) << FitError(*torus, few);
  const Points same = Eigen::RowVector3d(0.5, 0.5, 0.5).replicate(30, 1);
  EXPECT_NE(FitError(*torus, same).find("coincide"), std::string::npos) << FitError(*torus, same);
}

// Points of the canonical torus near the origin differ from TorusCubic(R1, R2, sigma) by
// O(h^4): the ratio of the worst differences for h and h / 2 tends to 1/16.
TEST(PanelTorus, TaylorCubicIsTorusCubic) {
  const double r1 = 1.0, r2 = 3.0, sigma = 0.6;
  const PanelCubic cubic = TorusCubic(r1, r2, sigma);
  double previous = 0;
  for (double h : {0.04, 0.02, 0.01}) {
    double worst = 0;
    for (int i = -4; i <= 4; ++i) {
      for (int j = -4; j <= 4; ++j) {
        const Eigen::Vector3d p = TorusPoint(r1, r2, sigma, sigma + h * i / 4.0, h * j / 4.0);
        worst = std::max(worst, std::abs(p.z() - cubic.Evaluate(p.x(), p.y())));
      }
    }
    std::printf("torus Taylor: h %g, max |z - TorusCubic| %.3g, ratio %.4g\n", h, worst,
                previous > 0 ? worst / previous : 0.0);
    if (previous > 0) EXPECT_NEAR(worst / previous, 1.0 / 16.0, 0.01);
    previous = worst;
  }
  // The plugin's canonical surface is this torus: its closest points reproduce these points.
  const auto torus = MakeTorus();
  for (int i = -3; i <= 3; ++i) {
    const Eigen::Vector3d p = TorusPoint(r1, r2, sigma, sigma + 0.1 * i, -0.07 * i);
    EXPECT_LT((torus->ClosestPoint(Eigen::Vector3d(r1, r2, sigma), p).point - p).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace formwork
