// SPDX-License-Identifier: MIT
// energy.normal_curvature (thesis eqs. 3.17, 3.18), loaded from the build tree's plugin folder:
// Jacobian against finite differences on random meshes and paths, the curvature along great
// circles of a sphere of radius 0.5 (about 2) and along a cylinder's circumference (1/r) and
// axis (0), agreement with an independent evaluation of (3.17), zero energy at the current
// curvatures, scale invariance, per-vertex weights, and rejection of degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>

#include "constraint_test_support.h"
#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using namespace testing_support;

constexpr const char* kId = "energy.normal_curvature";

EnergySelection PathSelection(const SurfacePath& path, double target,
                              const Eigen::VectorXd* per_segment = nullptr) {
  EnergySelection selection;
  selection.path = &path;
  selection.target = target;
  selection.targets_per_element = per_segment;
  return selection;
}

// Equation 3.17 evaluated literally, independently of the plugin: area-weighted unit vertex
// normals, barycentric interpolation, projection onto the osculating plane spanned by the
// midpoint normal and the tangent, beta from acos, the sign from the turn along the tangent.
Eigen::VectorXd CurvatureOf(const Mesh& mesh, const Positions& p, const SurfacePath& path) {
  const FaceIndices f = mesh.faces();
  Positions normals = Positions::Zero(p.rows(), 3);
  for (int i = 0; i < f.rows(); ++i) {
    const Eigen::RowVector3d n = (p.row(f(i, 1)) - p.row(f(i, 0))).cross(p.row(f(i, 2)) - p.row(f(i, 0)));
    for (int k = 0; k < 3; ++k) normals.row(f(i, k)) += n;
  }
  normals.rowwise().normalize();
  auto normal_at = [&](const MeshPoint& q) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) n += q.barycentric[k] * normals.row(f(q.face, k)).transpose();
    return Eigen::Vector3d(n.normalized());
  };
  Eigen::VectorXd kappa(path.num_segments());
  for (int s = 0; s < path.num_segments(); ++s) {
    const MeshPoint& a = path.points[s];
    const MeshPoint& b = path.points[(s + 1) % path.points.size()];
    const Eigen::Vector3d t = PointPosition(mesh, p, b) - PointPosition(mesh, p, a);
    const Eigen::Vector3d na = normal_at(a), nb = normal_at(b);
    const Eigen::Vector3d binormal = (na + nb).cross(t).normalized();
    const Eigen::Vector3d pa = (na - na.dot(binormal) * binormal).normalized();
    const Eigen::Vector3d pb = (nb - nb.dot(binormal) * binormal).normalized();
    const double beta = std::acos(std::clamp(pa.dot(pb), -1.0, 1.0));
    const double sign = (pb - pa).dot(t) >= 0 ? 1.0 : -1.0;
    kappa[s] = sign * 2 * std::sin(beta / 2) / t.norm();
  }
  return kappa;
}

// The plugin's curvature per segment, read back from the residuals r = scale (kappa - target)
// with two targets: kappa = (0 - target1 * r0 / ... ) solved from r(0) and r(1).
Eigen::VectorXd PluginCurvature(const Mesh& mesh, const Positions& p, const SurfacePath& path) {
  const auto block = MakeBlock(kId);
  const Evaluation zero = Evaluate(*block, mesh, p, PathSelection(path, 0.0));
  const Evaluation one = Evaluate(*block, mesh, p, PathSelection(path, 1.0));
  Eigen::VectorXd kappa(zero.residuals.size());
  for (size_t i = 0; i < zero.residuals.size(); ++i) {
    const double scale = zero.residuals[i] - one.residuals[i];  // scale * 1
    kappa[i] = zero.residuals[i] / scale;
  }
  return kappa;
}

struct Stats {
  double mean = 0, min = 1e300, max = -1e300;
};
Stats StatsOf(const Eigen::VectorXd& v) {
  Stats s;
  s.mean = v.mean();
  s.min = v.minCoeff();
  s.max = v.maxCoeff();
  return s;
}

TEST(EnergyNormalCurvature, DescriptorDeclaresWeight) {
  const EnergyBlockDescriptor& descriptor = Descriptor(kId);
  EXPECT_EQ(descriptor.id, kId);
  EXPECT_NE(descriptor.description.find("3.17"), std::string::npos);
  EXPECT_NE(descriptor.description.find("3.18"), std::string::npos);
  ASSERT_EQ(descriptor.parameters.size(), 1u);
  EXPECT_EQ(descriptor.parameters[0].name, "weight");
  EXPECT_EQ(std::get<double>(descriptor.parameters[0].default_value), 1.0);
}

TEST(EnergyNormalCurvature, AnalyticJacobianMatchesFiniteDifferences) {
  const auto block = MakeBlock(kId, {{"weight", 0.6}});
  double worst = 0;
  {
    const Mesh sphere = MakeIcosphere(0.5, 2);
    const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 31);
    worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(FaceWalkPath(sphere, 20, 32), 1.5)));
    // Points at vertices (one-vertex stencils) and on an edge.
    SurfacePath mixed = PathThroughVertices(sphere, {0, 12, 13}, false);
    MeshPoint on_edge = mixed.points[1];
    on_edge.barycentric = Eigen::Vector3d(0.4, 0.6, 0);
    mixed.points.insert(mixed.points.begin() + 2, on_edge);
    worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(mixed, -0.5)));
  }
  {
    // Open boundary (one-sided fans) and a non-uniform mesh.
    const Mesh vase = MakeSurfaceOfRevolution([](double z) { return 0.4 + 0.1 * std::sin(6 * z); }, 0, 1, 8, 12);
    const Positions deformed = vase.positions() + RandomDisplacement(vase.num_vertices(), 0.02, 33);
    worst = std::max(worst, CheckGradients(*block, vase, deformed, PathSelection(FaceWalkPath(vase, 25, 34), 0.0)));
    const std::vector<int> rim = RingAtHeight(vase, 1.0);
    worst = std::max(worst, CheckGradients(*block, vase, deformed, PathSelection(PathThroughVertices(vase, rim, true), 2.0)));
  }
  {
    Eigen::VectorXd weights = Eigen::VectorXd::LinSpaced(162, 0.5, 2.0);
    const Mesh sphere = MakeIcosphere(0.5, 2);
    const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 35);
    worst = std::max(worst, CheckGradients(*block, sphere, deformed, PathSelection(FaceWalkPath(sphere, 10, 36), 1.0), &weights));
  }
  std::cout << "energy.normal_curvature worst Jacobian relative error: " << worst << "\n";
  EXPECT_LE(worst, 1e-6);
}

TEST(EnergyNormalCurvature, MatchesAnIndependentEvaluationOfEquation317) {
  // The bumpy vase has convex and concave regions, so both signs are compared.
  const Mesh vase = MakeSurfaceOfRevolution([](double z) { return 0.4 + 0.1 * std::sin(6 * z); }, 0, 1, 16, 24);
  const Positions deformed = vase.positions() + RandomDisplacement(vase.num_vertices(), 0.01, 37);
  const SurfacePath path = FaceWalkPath(vase, 60, 38);
  const Eigen::VectorXd expected = CurvatureOf(vase, deformed, path);
  const Eigen::VectorXd measured = PluginCurvature(vase, deformed, path);
  ASSERT_EQ(measured.size(), expected.size());
  std::cout << "random walk on a deformed vase: kappa in [" << expected.minCoeff() << ", "
            << expected.maxCoeff() << "], max |plugin - independent| = "
            << (measured - expected).cwiseAbs().maxCoeff() << "\n";
  EXPECT_LT((measured - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(expected.minCoeff(), 0);
  EXPECT_GT(expected.maxCoeff(), 0);
}

TEST(EnergyNormalCurvature, SignAndValueAlongAMeridianOfASurfaceOfRevolution) {
  // r(z) = 0.4 + 0.1 sin(6 z): along a meridian the normal curvature is the profile's,
  // -r'' / (1 + r'^2)^(3/2) with outward normals: positive on the bulges, negative in the waist.
  auto radius = [](double z) { return 0.4 + 0.1 * std::sin(6 * z); };
  const int rings = 60;
  const Mesh vase = MakeSurfaceOfRevolution(radius, 0, 1, rings, 48);
  std::vector<int> meridian;
  for (int i = 0; i <= rings; ++i) {
    const double z = double(i) / rings;
    meridian.push_back(NearestVertex(vase, Eigen::Vector3d(radius(z), 0, z)));
  }
  const SurfacePath path = PathThroughVertices(vase, meridian, false);
  const Eigen::VectorXd kappa = PluginCurvature(vase, vase.positions(), path);
  double worst = 0;
  int positive = 0, negative = 0;
  for (int s = 1; s + 1 < kappa.size(); ++s) {  // the end segments have one-sided normals
    const double z = (s + 0.5) / rings;
    const double d1 = 0.6 * std::cos(6 * z), d2 = -3.6 * std::sin(6 * z);
    const double exact = -d2 / std::pow(1 + d1 * d1, 1.5);
    worst = std::max(worst, std::abs(kappa[s] - exact));
    if (std::abs(exact) > 0.5) {
      EXPECT_EQ(kappa[s] > 0, exact > 0) << "segment " << s;
      (exact > 0 ? positive : negative)++;
    }
  }
  std::cout << "vase meridian (" << rings << " rings): kappa in [" << kappa.minCoeff() << ", " << kappa.maxCoeff()
            << "], max |kappa - profile curvature| = " << worst << " (profile curvature up to 3.6)\n";
  EXPECT_GT(positive, 5);
  EXPECT_GT(negative, 5);
  EXPECT_LT(worst, 0.03);
}

TEST(EnergyNormalCurvature, GreatCirclesOfASphereOfRadiusHalf) {
  const Mesh sphere = MakeUvSphere(0.5, 32, 64);
  const std::vector<int> equator = RingAtHeight(sphere, 0.0);
  ASSERT_EQ(equator.size(), 64u);
  const Stats e = StatsOf(PluginCurvature(sphere, sphere.positions(), PathThroughVertices(sphere, equator, true)));
  std::cout << std::setprecision(10) << "UV sphere r = 0.5 equator: kappa mean " << e.mean << " in [" << e.min << ", " << e.max
            << "] (exact 2)\n";
  EXPECT_NEAR(e.mean, 2.0, 0.02 * 2.0);
  EXPECT_NEAR(e.min, 2.0, 0.02 * 2.0);
  EXPECT_NEAR(e.max, 2.0, 0.02 * 2.0);
  // A great circle through face interiors of an icosphere: the section with a tilted plane
  // through the centre, sampled densely (points inside faces found by ray casting).
  const Mesh ico = MakeIcosphere(0.5, 4);
  const Positions p = ico.positions();
  const FaceIndices f = ico.faces();
  const Eigen::Vector3d u = Eigen::Vector3d(1, 0.2, 0.1).normalized();
  const Eigen::Vector3d w = u.cross(Eigen::Vector3d(0.3, 1, -0.4)).normalized().cross(u);
  SurfacePath circle;
  circle.closed = true;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double angle = 2 * M_PI * i / n;
    const Eigen::Vector3d direction = std::cos(angle) * u + std::sin(angle) * w;
    for (int face = 0; face < f.rows(); ++face) {
      const Eigen::Vector3d a = p.row(f(face, 0)), b = p.row(f(face, 1)), c = p.row(f(face, 2));
      Eigen::Matrix3d m;
      m << b - a, c - a, -direction;
      const Eigen::Vector3d solution = m.inverse() * (-a);  // a + s (b - a) + t (c - a) = h direction
      const Eigen::Vector3d bary(1 - solution[0] - solution[1], solution[0], solution[1]);
      if (solution[2] > 0 && bary.minCoeff() >= 0) {
        circle.points.push_back(MeshPoint{face, bary});
        break;
      }
    }
  }
  ASSERT_EQ(static_cast<int>(circle.points.size()), n);
  const Stats g = StatsOf(PluginCurvature(ico, p, circle));
  std::cout << "icosphere (4 subdivisions) r = 0.5, tilted great circle of " << n << " points: kappa mean "
            << g.mean << " in [" << g.min << ", " << g.max << "] (exact 2)\n";
  EXPECT_NEAR(g.mean, 2.0, 0.03 * 2.0);
  EXPECT_GT(g.min, 1.5);
  EXPECT_LT(g.max, 2.5);
}

TEST(EnergyNormalCurvature, CylinderCircumferenceAndAxis) {
  for (double radius : {1.0, 0.25}) {
    const Mesh cylinder = MakeCylinder(radius, 2.0, 8, 32);
    const Positions p = cylinder.positions();
    const std::vector<int> ring = RingAtHeight(cylinder, 1.0);
    ASSERT_EQ(ring.size(), 32u);
    const Stats around = StatsOf(PluginCurvature(cylinder, p, PathThroughVertices(cylinder, ring, true)));
    // Along the axis: the vertices at angle 0 of the interior rings.
    std::vector<int> axis;
    for (int i = 1; i < 8; ++i) axis.push_back(NearestVertex(cylinder, Eigen::Vector3d(radius, 0, 0.25 * i)));
    const Stats along = StatsOf(PluginCurvature(cylinder, p, PathThroughVertices(cylinder, axis, false)));
    std::cout << std::setprecision(10) << "cylinder r = " << radius << ": circumference kappa mean " << around.mean << " in ["
              << around.min << ", " << around.max << "] (exact " << 1 / radius << "); axis kappa in ["
              << along.min << ", " << along.max << "] (exact 0)\n";
    EXPECT_NEAR(around.mean, 1 / radius, 0.01 / radius);
    EXPECT_NEAR(around.min, 1 / radius, 0.02 / radius);
    EXPECT_NEAR(around.max, 1 / radius, 0.02 / radius);
    EXPECT_NEAR(along.min, 0.0, 1e-9 / radius);
    EXPECT_NEAR(along.max, 0.0, 1e-9 / radius);
  }
}

TEST(EnergyNormalCurvature, MeasuresTheLengthWeightedMean) {
  const auto block = MakeBlock(kId);
  const Mesh sphere = MakeUvSphere(0.5, 32, 64);
  Positions p = sphere.positions();
  const SurfacePath equator = PathThroughVertices(sphere, RingAtHeight(sphere, 0.0), true);
  const std::optional<double> on_sphere = block->Measure(Context(sphere, p, PathSelection(equator, 0.0)));
  ASSERT_TRUE(on_sphere.has_value());
  EXPECT_NEAR(*on_sphere, 2.0, 1e-9);
  // On a random walk: sum l_i kappa_i / sum l_i with the reference lengths.
  const Mesh vase = MakeSurfaceOfRevolution([](double z) { return 0.4 + 0.1 * std::sin(6 * z); }, 0, 1, 16, 24);
  Positions deformed = vase.positions() + RandomDisplacement(vase.num_vertices(), 0.01, 45);
  const SurfacePath walk = FaceWalkPath(vase, 40, 46);
  const Eigen::VectorXd kappa = CurvatureOf(vase, deformed, walk);
  double weighted = 0, total = 0;
  for (int s = 0; s < walk.num_segments(); ++s) {
    const double l = (PointPosition(vase, vase.positions(), walk.points[s + 1]) -
                      PointPosition(vase, vase.positions(), walk.points[s])).norm();
    weighted += l * kappa[s];
    total += l;
  }
  const std::optional<double> mean = block->Measure(Context(vase, deformed, PathSelection(walk, 0.0)));
  ASSERT_TRUE(mean.has_value());
  std::cout << "Measure: equator " << *on_sphere << ", vase walk " << *mean << " (computed here " << weighted / total
            << ")\n";
  EXPECT_NEAR(*mean, weighted / total, 1e-10);
}

TEST(EnergyNormalCurvature, ZeroAtTheCurrentCurvatures) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 39);
  const SurfacePath path = FaceWalkPath(sphere, 25, 40);
  const Eigen::VectorXd current = CurvatureOf(sphere, deformed, path);
  const auto block = MakeBlock(kId, {{"weight", 2.0}});
  const Evaluation at = Evaluate(*block, sphere, deformed, PathSelection(path, 0, &current));
  std::cout << "targets = current curvatures: E = " << at.energy << "\n";
  EXPECT_LT(at.energy, 1e-18);
  // Against a uniform target 2 the energy is the sum of (3.18)'s terms.
  const Eigen::VectorXd all_two = Eigen::VectorXd::Constant(path.num_segments(), 2.0);
  const Positions rest = sphere.positions();
  const FaceIndices f = sphere.faces();
  double total_area = 0;
  for (int i = 0; i < f.rows(); ++i) {
    total_area += 0.5 * (rest.row(f(i, 1)) - rest.row(f(i, 0))).cross(rest.row(f(i, 2)) - rest.row(f(i, 0))).norm();
  }
  double expected = 0;
  for (int s = 0; s < path.num_segments(); ++s) {
    const double l = (PointPosition(sphere, rest, path.points[s + 1]) - PointPosition(sphere, rest, path.points[s])).norm();
    expected += 2.0 * std::sqrt(total_area) * l * std::pow(current[s] - 2.0, 2);
  }
  const Evaluation off = Evaluate(*block, sphere, deformed, PathSelection(path, 0, &all_two));
  std::cout << "target 2 everywhere: E = " << off.energy << " (eq. 3.18 here: " << expected << ")\n";
  EXPECT_NEAR(off.energy, expected, 1e-10 * expected);
  EXPECT_NEAR(Evaluate(*block, sphere, deformed, PathSelection(path, 2.0)).energy, expected, 1e-10 * expected);
}

TEST(EnergyNormalCurvature, ScaleInvariant) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions displacement = RandomDisplacement(sphere.num_vertices(), 0.03, 41);
  const SurfacePath path = FaceWalkPath(sphere, 25, 42);
  const auto block = MakeBlock(kId);
  const double target = 3.0;
  const double base = Evaluate(*block, sphere, sphere.positions() + displacement, PathSelection(path, target)).energy;
  EXPECT_GT(base, 1e-3);
  for (double s : {1e-3, 1e3}) {
    const Mesh scaled = Scaled(sphere, s);
    // Curvatures scale by 1/s.
    const double energy =
        Evaluate(*block, scaled, scaled.positions() + s * displacement, PathSelection(path, target / s)).energy;
    std::cout << "scale " << s << ": E = " << energy << " (unscaled " << base << ")\n";
    EXPECT_NEAR(energy, base, 1e-9 * base);
  }
}

TEST(EnergyNormalCurvature, VertexWeightsScaleTheTerms) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const Positions deformed = sphere.positions() + RandomDisplacement(sphere.num_vertices(), 0.03, 43);
  const SurfacePath path = FaceWalkPath(sphere, 15, 44);
  const auto block = MakeBlock(kId);
  const double base = Evaluate(*block, sphere, deformed, PathSelection(path, 1.0)).energy;
  const Eigen::VectorXd three = Eigen::VectorXd::Constant(sphere.num_vertices(), 3.0);
  EXPECT_NEAR(Evaluate(*block, sphere, deformed, PathSelection(path, 1.0), &three).energy, 3 * base, 1e-12 * base);
  const Eigen::VectorXd wrong_size = Eigen::VectorXd::Ones(5);
  Positions copy = deformed;
  ceres::Problem problem;
  EXPECT_THROW(block->AddResiduals(Context(sphere, copy, PathSelection(path, 1.0), &wrong_size), &problem), Error);
}

TEST(EnergyNormalCurvature, DegenerateGeometryRejectsTheStep) {
  const Mesh sphere = MakeIcosphere(0.5, 2);
  const SurfacePath path = PathThroughVertices(sphere, {0, 12}, false);
  Positions collapsed = sphere.positions();
  collapsed.row(12) = collapsed.row(0);
  EXPECT_FALSE(Evaluate(*MakeBlock(kId), sphere, collapsed, PathSelection(path, 2.0)).ok);
  // All vertices at one point: no vertex normals at all.
  Positions point = Positions::Zero(sphere.num_vertices(), 3);
  EXPECT_FALSE(Evaluate(*MakeBlock(kId), sphere, point, PathSelection(path, 2.0)).ok);
}

TEST(EnergyNormalCurvature, BadInputThrows) {
  const Mesh sphere = MakeIcosphere(0.5, 1);
  Positions deformed = sphere.positions();
  const auto block = MakeBlock(kId);
  ceres::Problem problem;
  const SurfacePath good = PathThroughVertices(sphere, {0, 12, 13}, false);
  EXPECT_THROW(block->AddResiduals(Context(sphere, deformed, EnergySelection{}), &problem), Error);
  EXPECT_THROW(block->AddResiduals(Context(sphere, deformed, PathSelection(good, NAN)), &problem), Error);
  const Eigen::VectorXd three(3);  // the open path has 2 segments
  EXPECT_THROW(block->AddResiduals(Context(sphere, deformed, PathSelection(good, 0, &three)), &problem), Error);
  SurfacePath one = good;
  one.points.resize(1);
  EXPECT_THROW(block->AddResiduals(Context(sphere, deformed, PathSelection(one, 1.0)), &problem), Error);
  SurfacePath bad = good;
  bad.points[1].barycentric = Eigen::Vector3d(-0.5, 1.0, 0.5);
  EXPECT_THROW(block->AddResiduals(Context(sphere, deformed, PathSelection(bad, 1.0)), &problem), Error);
  EXPECT_EQ(problem.NumResidualBlocks(), 0);
  // A repeated point is skipped, not an error.
  const SurfacePath repeated = PathThroughVertices(sphere, {0, 12, 12, 13}, false);
  EXPECT_EQ(block->AddResiduals(Context(sphere, deformed, PathSelection(repeated, 1.0)), &problem), 2);
}

}  // namespace
}  // namespace formwork
