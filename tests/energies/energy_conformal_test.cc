// SPDX-License-Identifier: MIT
// energy.conformal in its three forms (thesis eqs. 3.21, 3.9, 3.11), loaded from the build
// tree's plugin folder: analytic Jacobians against finite differences on random meshes and
// deformations, the incircle construction of Fig. 3.10, the value 2 per unit face weight at
// the rest shape, agreement of (3.21) and (3.9) with the MIPS energy sigma1/sigma2 +
// sigma2/sigma1 computed here by SVD, (3.11) against its own formula, invariance under
// similarities of the deformed mesh and under scaling both meshes (3.3.3), and the rejection
// of collapsed triangles.
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <iostream>
#include <limits>

#include "energy_test_support.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "reference_triangle.h"

namespace formwork {
namespace {

using testing::EvaluateEnergy;

const char* const kForms[] = {"incircle", "cotangent", "angle"};

const EnergyBlockDescriptor& Conformal() {
  return testing::LoadEnergyBlock("energy_conformal", "energy.conformal");
}

std::unique_ptr<EnergyBlock> MakeConformal(const std::string& form, double weight) {
  return testing::MakeEnergyBlock(Conformal(), {{"form", form}, {"weight", weight}});
}

double Energy(const std::string& form, double weight, const Mesh& reference,
              const Positions& deformed) {
  const testing::EnergyEvaluation result =
      EvaluateEnergy(*MakeConformal(form, weight), reference, deformed);
  EXPECT_TRUE(result.ok) << form;
  EXPECT_EQ(result.blocks, reference.num_faces()) << form;
  return result.energy;
}

// Independent references, computed here from the triangles: the MIPS energy of each face's
// linear map (singular values by SVD) and the angle form (3.11), both area weighted as (3.10),
// and with per-vertex weights each face also weighted by the mean of its vertices' weights.
struct Reference {
  double mips = 0;   // 1/A_M sum_f A_f (sigma1/sigma2 + sigma2/sigma1)
  double angle = 0;  // 1/A_M sum_f A_f sum_u (alpha'_u - alpha_u)^2
};

Eigen::Vector3d Angles(const Eigen::Vector3d p[3]) {
  Eigen::Vector3d angles;
  for (int u = 0; u < 3; ++u) {
    const Eigen::Vector3d a = (p[(u + 1) % 3] - p[u]).normalized();
    const Eigen::Vector3d b = (p[(u + 2) % 3] - p[u]).normalized();
    angles[u] = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  }
  return angles;
}

Reference ReferenceEnergies(const Mesh& mesh, const Positions& deformed,
                            const Eigen::VectorXd* vertex_weights = nullptr) {
  const Positions rest = mesh.positions();
  const FaceIndices faces = mesh.faces();
  double total_area = 0;
  Reference sums;
  for (int f = 0; f < faces.rows(); ++f) {
    Eigen::Vector3d p[3], q[3];
    for (int i = 0; i < 3; ++i) {
      p[i] = rest.row(faces(f, i)).transpose();
      q[i] = deformed.row(faces(f, i)).transpose();
    }
    // 2D frame of the reference triangle; the map sends its edge matrix to the deformed one.
    const Eigen::Vector3d x = (p[1] - p[0]).normalized();
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
    const Eigen::Vector3d y = n.cross(x);
    Eigen::Matrix2d rest_edges;
    rest_edges << x.dot(p[1] - p[0]), x.dot(p[2] - p[0]), y.dot(p[1] - p[0]), y.dot(p[2] - p[0]);
    Eigen::Matrix<double, 3, 2> deformed_edges;
    deformed_edges << q[1] - q[0], q[2] - q[0];
    const Eigen::Matrix<double, 3, 2> map = deformed_edges * rest_edges.inverse();
    const Eigen::Vector2d sigma =
        Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>(map).singularValues();
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    total_area += area;
    const double weight = vertex_weights ? ((*vertex_weights)[faces(f, 0)] +
                                            (*vertex_weights)[faces(f, 1)] +
                                            (*vertex_weights)[faces(f, 2)]) / 3
                                         : 1.0;
    sums.mips += weight * area * (sigma[0] / sigma[1] + sigma[1] / sigma[0]);
    sums.angle += weight * area * (Angles(q) - Angles(p)).squaredNorm();
  }
  sums.mips /= total_area;
  sums.angle /= total_area;
  return sums;
}

TEST(EnergyConformal, DescriptorDeclaresFormAndWeight) {
  const EnergyBlockDescriptor& descriptor = Conformal();
  EXPECT_EQ(descriptor.id, "energy.conformal");
  EXPECT_FALSE(descriptor.label.empty());
  for (const char* equation : {"3.21", "3.9", "3.11"}) {
    EXPECT_NE(descriptor.description.find(equation), std::string::npos) << equation;
  }
  ASSERT_EQ(descriptor.parameters.size(), 2u);
  EXPECT_EQ(descriptor.parameters[0].name, "form");
  EXPECT_EQ(descriptor.parameters[0].type, ParameterType::kString);
  EXPECT_EQ(std::get<std::string>(descriptor.parameters[0].default_value), "incircle");
  EXPECT_EQ(descriptor.parameters[1].name, "weight");
  EXPECT_EQ(descriptor.parameters[1].type, ParameterType::kDouble);
  EXPECT_EQ(std::get<double>(descriptor.parameters[1].default_value), 1.0);
  ASSERT_TRUE(descriptor.parameters[1].minimum.has_value());
  EXPECT_EQ(*descriptor.parameters[1].minimum, 0.0);
  EXPECT_THROW(ResolveParameters(descriptor.id, descriptor.parameters, {{"weight", -1.0}}), Error);
  try {
    testing::MakeEnergyBlock(descriptor, {{"form", std::string("harmonic")}});
    ADD_FAILURE() << "an unknown form was accepted";
  } catch (const Error& error) {
    EXPECT_EQ(error.where(), "energy.conformal");
    EXPECT_NE(error.problem().find("harmonic"), std::string::npos) << error.what();
  }
}

TEST(EnergyConformal, IncircleConstructionOfFigure310) {
  // An obtuse triangle (120 degrees at vertex 0): the cotangent there is negative, while the
  // six virtual triangles of Fig. 3.10 have right angles at the touch points.
  const Eigen::Vector3d p0(0, 0, 0), p1(2, 0, 0.3), p2(-0.7, 1.1, -0.2);
  const energy_conformal::ReferenceTriangle t = energy_conformal::MakeReferenceTriangle(p0, p1, p2);
  const Eigen::Vector3d p[3] = {p0, p1, p2};
  EXPECT_LT(t.cotangents[0], 0) << "the fixture must be obtuse";
  EXPECT_NEAR(t.angles.sum(), M_PI, 1e-14);
  const double inradius = 2 * t.area / t.perimeter;
  const Eigen::Vector3d centre = (t.edge_lengths[0] * p0 + t.edge_lengths[1] * p1 +
                                  t.edge_lengths[2] * p2) / t.perimeter;
  for (int u = 0; u < 3; ++u) {
    EXPECT_NEAR(t.incircle.row(u).sum(), 0.0, 1e-15) << "translation invariant";
    const Eigen::Vector3d h = t.incircle(u, 0) * p0 + t.incircle(u, 1) * p1 + t.incircle(u, 2) * p2;
    const Eigen::Vector3d edge = p[(u + 2) % 3] - p[(u + 1) % 3];
    EXPECT_NEAR(h.norm(), inradius, 1e-14) << "u = " << u;
    EXPECT_NEAR(h.dot(edge), 0.0, 1e-14) << "h_u is perpendicular to edge u";
    // The touch point centre - h lies on edge u, between its end points.
    const Eigen::Vector3d touch = centre - h;
    const Eigen::Vector3d from_start = touch - p[(u + 1) % 3];
    EXPECT_NEAR(from_start.cross(edge).norm(), 0.0, 1e-14);
    EXPECT_GT(from_start.dot(edge), 0);
    EXPECT_LT(from_start.dot(edge), edge.squaredNorm());
  }
}

TEST(EnergyConformal, AnalyticJacobiansMatchFiniteDifferences) {
  const Mesh meshes[] = {testing::PerturbedIcosphere(2, 0.03, 41),
                         testing::PerturbedTorus(0.03, 42)};
  const char* names[] = {"icosphere", "torus"};
  for (const char* form : kForms) {
    for (int m = 0; m < 2; ++m) {
      for (unsigned seed : {1u, 2u}) {
        const Positions deformed = testing::RandomDeformation(meshes[m], 0.03, seed);
        const testing::JacobianCheck check =
            testing::CheckJacobians(*MakeConformal(form, 0.9), meshes[m], deformed, 1e-6);
        std::cout << "energy.conformal " << form << " Jacobian on " << names[m] << " (seed "
                  << seed << "): " << check.blocks << " blocks, max relative error "
                  << check.max_relative_error << "\n";
        RecordProperty(std::string("max_relative_error_") + form + "_" + names[m] +
                           std::to_string(seed),
                       std::to_string(check.max_relative_error));
        EXPECT_EQ(check.blocks, meshes[m].num_faces());
        EXPECT_EQ(check.failed, 0) << form << " on " << names[m] << "\n" << check.first_error_log;
        EXPECT_LE(check.max_relative_error, 1e-6);
      }
    }
  }
}

TEST(EnergyConformal, MinimumAtTheRestShape) {
  // The face weights k A_f / A_M sum to k, and (3.21) = (3.9) = 2 per face at the identity.
  const Mesh meshes[] = {testing::PerturbedIcosphere(2, 0.03, 51),
                         testing::PerturbedTorus(0.03, 52)};
  for (const Mesh& mesh : meshes) {
    for (double weight : {1.0, 0.3}) {
      const double incircle = Energy("incircle", weight, mesh, mesh.positions());
      const double cotangent = Energy("cotangent", weight, mesh, mesh.positions());
      const double angle = Energy("angle", weight, mesh, mesh.positions());
      std::cout << "energy.conformal at the identity, k = " << weight << ": incircle " << incircle
                << ", cotangent " << cotangent << ", angle " << angle << "\n";
      EXPECT_NEAR(incircle, 2 * weight, 1e-12 * weight);
      EXPECT_NEAR(cotangent, 2 * weight, 1e-12 * weight);
      EXPECT_LE(angle, 1e-26);
    }
  }
  // It is the minimum: any deformation that is not a similarity costs more.
  const Mesh mesh = testing::PerturbedIcosphere(1, 0.02, 53);
  const Positions stretched = testing::RandomDeformation(mesh, 0.0, 54);
  EXPECT_GT(Energy("incircle", 1.0, mesh, stretched), 2.0 + 1e-3);
  EXPECT_GT(Energy("angle", 1.0, mesh, stretched), 1e-4);
}

TEST(EnergyConformal, IncircleAndCotangentFormsEqualTheMipsEnergy) {
  const Mesh meshes[] = {testing::PerturbedIcosphere(2, 0.03, 61),
                         testing::PerturbedTorus(0.03, 62)};
  for (const Mesh& mesh : meshes) {
    for (unsigned seed : {3u, 4u, 5u}) {
      const Positions deformed = testing::RandomDeformation(mesh, 0.03, seed);
      const Reference expected = ReferenceEnergies(mesh, deformed);
      const double incircle = Energy("incircle", 1.0, mesh, deformed);
      const double cotangent = Energy("cotangent", 1.0, mesh, deformed);
      std::cout.precision(15);
      std::cout << "energy.conformal random deformation (seed " << seed << "): incircle "
                << incircle << ", cotangent " << cotangent << ", MIPS by SVD " << expected.mips
                << ", relative difference incircle/cotangent "
                << std::abs(incircle - cotangent) / cotangent << "\n";
      std::cout.precision(6);
      EXPECT_GT(expected.mips, 2.05) << "the deformation must be far from conformal";
      EXPECT_NEAR(incircle, cotangent, 1e-9 * cotangent);
      EXPECT_NEAR(incircle, expected.mips, 1e-9 * expected.mips);
      EXPECT_NEAR(cotangent, expected.mips, 1e-9 * expected.mips);
    }
  }
}

TEST(EnergyConformal, FormsAgreeOnObtuseTriangles) {
  // Where a cotangent weight is negative (3.4), the cotangent form cannot be split into
  // positive terms, but the six incircle terms still sum to the same energy.
  Positions rest(4, 3);
  rest << 0, 0, 0, 2, 0, 0.3, -0.7, 1.1, -0.2, 1.0, -0.15, 0.05;  // both faces obtuse
  FaceIndices faces(2, 3);
  faces << 0, 1, 2, 0, 3, 1;
  const Mesh mesh = Mesh::FromArrays(rest, faces);
  for (int f = 0; f < 2; ++f) {
    Eigen::Vector3d p[3];
    for (int i = 0; i < 3; ++i) p[i] = rest.row(faces(f, i)).transpose();
    EXPECT_LT(energy_conformal::MakeReferenceTriangle(p[0], p[1], p[2]).cotangents.minCoeff(), 0)
        << "face " << f << " must be obtuse";
  }
  double worst = 0;
  for (unsigned seed = 0; seed < 20; ++seed) {
    // Arbitrary positions in space: a general (non-planar, non-affine) deformation.
    const Positions deformed = testing::RandomDisplacement(4, 1.0, 100 + seed);
    const Reference expected = ReferenceEnergies(mesh, deformed);
    const double incircle = Energy("incircle", 1.0, mesh, deformed);
    const double cotangent = Energy("cotangent", 1.0, mesh, deformed);
    EXPECT_NEAR(incircle, expected.mips, 1e-9 * expected.mips) << "seed " << seed;
    EXPECT_NEAR(cotangent, expected.mips, 1e-9 * expected.mips) << "seed " << seed;
    worst = std::max(worst, std::abs(incircle - cotangent) / cotangent);
  }
  std::cout << "energy.conformal obtuse triangles, 20 random deformations: worst relative "
               "difference incircle/cotangent "
            << worst << "\n";
}

TEST(EnergyConformal, AngleFormIsEquation311NotTheMipsEnergy) {
  // (3.11) measures angle changes, a different energy from (3.9)/(3.21): it agrees with them
  // only in where the minimum is (similarities), not in value.
  const Mesh mesh = testing::PerturbedTorus(0.03, 71);
  for (unsigned seed : {6u, 7u}) {
    const Positions deformed = testing::RandomDeformation(mesh, 0.03, seed);
    const Reference expected = ReferenceEnergies(mesh, deformed);
    const double angle = Energy("angle", 0.5, mesh, deformed);
    std::cout << "energy.conformal angle form (seed " << seed << "): " << angle
              << ", k (3.11) computed here " << 0.5 * expected.angle << ", k (MIPS - 2) "
              << 0.5 * (expected.mips - 2) << "\n";
    EXPECT_NEAR(angle, 0.5 * expected.angle, 1e-9 * angle);
    EXPECT_GT(std::abs(angle - 0.5 * (expected.mips - 2)), 1e-3 * angle);
  }
}

TEST(EnergyConformal, StretchIsIndependentOfTheTessellation) {
  // The figure after (3.11): stretching a non-uniformly tessellated patch along one axis, the
  // MIPS forms measure the same distortion whatever the triangles, the angle form does not.
  // Stretching by a along x maps every face by diag(a, 1): sigma1/sigma2 + sigma2/sigma1 =
  // a + 1/a on each face, so k E_conf_M = k (a + 1/a) exactly.
  const Mesh regular = MakePlaneGrid(1.0, 1.0, 10, 10);
  Positions moved = regular.positions();
  const Positions jitter = testing::RandomDisplacement(regular.num_vertices(), 0.035, 121);
  for (int v = 0; v < regular.num_vertices(); ++v) {
    if (regular.om().is_boundary(TriMesh::VertexHandle(v))) continue;
    moved(v, 0) += jitter(v, 0);
    moved(v, 1) += jitter(v, 1);
  }
  const Mesh irregular = Mesh::FromArrays(moved, regular.faces());
  const double a = 2.5, k = 0.8;
  double angle_energies[2];
  int index = 0;
  for (const Mesh* mesh : {&regular, &irregular}) {
    Positions stretched = mesh->positions();
    stretched.col(0) *= a;
    const double incircle = Energy("incircle", k, *mesh, stretched);
    const double cotangent = Energy("cotangent", k, *mesh, stretched);
    angle_energies[index] = Energy("angle", k, *mesh, stretched);
    std::cout << "energy.conformal stretch by " << a << " of the "
              << (index == 0 ? "regular" : "irregular") << " grid: incircle " << incircle
              << ", cotangent " << cotangent << " (k (a + 1/a) = " << k * (a + 1 / a)
              << "), angle " << angle_energies[index] << "\n";
    EXPECT_NEAR(incircle, k * (a + 1 / a), 1e-12);
    EXPECT_NEAR(cotangent, k * (a + 1 / a), 1e-12);
    ++index;
  }
  EXPECT_GT(std::abs(angle_energies[1] - angle_energies[0]), 1e-3 * angle_energies[0])
      << "the angle form depends on the tessellation";
}

TEST(EnergyConformal, InvariantUnderSimilaritiesOfTheDeformedMesh) {
  const Mesh mesh = testing::PerturbedIcosphere(2, 0.03, 81);
  const Positions deformed = testing::RandomDeformation(mesh, 0.03, 82);
  for (const char* form : kForms) {
    const double energy = Energy(form, 1.0, mesh, deformed);
    for (double scale : {0.2, 2.5}) {
      const Positions moved = testing::Similarity(deformed, scale, testing::RandomRotation(83),
                                                  Eigen::Vector3d(-1, 4, 0.5));
      const double moved_energy = Energy(form, 1.0, mesh, moved);
      std::cout << "energy.conformal " << form << " after similarity (scale " << scale
                << "): " << moved_energy << " (before " << energy << ")\n";
      EXPECT_NEAR(moved_energy, energy, 1e-9 * energy) << form << " scale " << scale;
    }
  }
}

TEST(EnergyConformal, ScaleInvariant) {
  // 3.3.3 (iii): scaling the reference and the deformed mesh together changes nothing.
  const Mesh mesh = testing::PerturbedTorus(0.03, 91);
  const Positions deformed = testing::RandomDeformation(mesh, 0.03, 92);
  for (const char* form : kForms) {
    const double energy = Energy(form, 1.0, mesh, deformed);
    for (double scale : {1e-3, 1e3}) {
      const double scaled = Energy(form, 1.0, testing::Scaled(mesh, scale), deformed * scale);
      std::cout << "energy.conformal " << form << " scale " << scale << ": " << scaled
                << " (unscaled " << energy << ", relative change "
                << std::abs(scaled - energy) / energy << ")\n";
      EXPECT_NEAR(scaled, energy, 1e-9 * energy) << form << " scale " << scale;
    }
  }
}

TEST(EnergyConformal, CollapsedTriangleIsRejected) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 2, 2);
  const FaceIndices faces = grid.faces();
  const Positions rest = grid.positions();
  Positions collapsed = rest;
  collapsed.row(faces(0, 0)) = 0.5 * (rest.row(faces(0, 1)) + rest.row(faces(0, 2)));
  Positions broken = rest;
  broken(faces(0, 0), 1) = std::numeric_limits<double>::infinity();
  for (const char* form : kForms) {
    EXPECT_FALSE(EvaluateEnergy(*MakeConformal(form, 1.0), grid, collapsed).ok) << form;
    EXPECT_FALSE(EvaluateEnergy(*MakeConformal(form, 1.0), grid, broken).ok) << form;
    EXPECT_TRUE(EvaluateEnergy(*MakeConformal(form, 1.0), grid, rest).ok) << form;
  }
  // Approaching the collapse, the MIPS forms grow without bound (A' in the denominator).
  const Eigen::RowVector3d a = rest.row(faces(0, 0));
  const Eigen::RowVector3d target = collapsed.row(faces(0, 0));
  Positions almost = rest;
  almost.row(faces(0, 0)) = a + 0.999 * (target - a);
  const double near_collapse = Energy("incircle", 1.0, grid, almost);
  std::cout << "energy.conformal incircle with one triangle at 0.1% of its area: "
            << near_collapse << "\n";
  EXPECT_GT(near_collapse, 20.0);
  EXPECT_NEAR(Energy("cotangent", 1.0, grid, almost), near_collapse, 1e-9 * near_collapse);
}

TEST(EnergyConformal, PerVertexWeightsScaleFacesByTheirMean) {
  const Mesh mesh = testing::PerturbedIcosphere(2, 0.03, 111);
  const Positions deformed = testing::RandomDeformation(mesh, 0.03, 112);
  // 0 on the southern half (z < 0), random in [0, 3] elsewhere.
  Eigen::VectorXd weights =
      testing::RandomDisplacement(mesh.num_vertices(), 1.5, 113).col(0).array() + 1.5;
  const Positions rest = mesh.positions();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (rest(v, 2) < 0) weights[v] = 0;
  }
  const Reference expected = ReferenceEnergies(mesh, deformed, &weights);
  const double expected_by_form[] = {expected.mips, expected.mips, expected.angle};
  for (int i = 0; i < 3; ++i) {
    auto block = MakeConformal(kForms[i], 0.7);
    const testing::EnergyEvaluation result = EvaluateEnergy(*block, mesh, deformed, &weights);
    std::cout << "energy.conformal " << kForms[i] << " with per-vertex weights: " << result.energy
              << " (expected " << 0.7 * expected_by_form[i] << "), " << result.blocks << " of "
              << mesh.num_faces() << " faces\n";
    ASSERT_TRUE(result.ok);
    EXPECT_LT(result.blocks, mesh.num_faces()) << "faces of weight 0 add no residual";
    EXPECT_NEAR(result.energy, 0.7 * expected_by_form[i], 1e-9 * result.energy) << kForms[i];
    Positions positions = deformed;
    Eigen::VectorXd bad = weights;
    bad[7] = std::numeric_limits<double>::quiet_NaN();
    ceres::Problem problem;
    EnergyContext context = testing::MakeContext(&mesh, positions.data());
    context.vertex_weights = &bad;
    EXPECT_THROW(block->AddResiduals(context, &problem), Error);
    EXPECT_EQ(problem.NumResidualBlocks(), 0);
  }
}

TEST(EnergyConformal, ZeroWeightAndIncompleteContext) {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 2, 2);
  Positions positions = grid.positions();
  for (const char* form : kForms) {
    EXPECT_EQ(EvaluateEnergy(*MakeConformal(form, 0.0), grid, positions).blocks, 0) << form;
    ceres::Problem problem;
    auto block = MakeConformal(form, 1.0);
    EXPECT_THROW(block->AddResiduals(testing::MakeContext(nullptr, positions.data()), &problem),
                 Error);
    EXPECT_THROW(block->AddResiduals(testing::MakeContext(&grid, nullptr), &problem), Error);
    EXPECT_EQ(problem.NumResidualBlocks(), 0);
  }
}

}  // namespace
}  // namespace formwork
