// SPDX-License-Identifier: MIT
// Helpers shared by the constraint block tests: the plugins loaded from the build tree, energy
// evaluation through a ceres::Problem, a GradientChecker pass over every residual block, and
// fixtures (random displacements, surface points at vertices, scaled meshes).
#pragma once

#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "formwork/derivative_check.h"
#include "formwork/energy_block.h"
#include "formwork/plugin_loader.h"

namespace formwork {
namespace testing_support {

// Other engineers' modules in the same folder may fail to load; only the block under test
// must be there.
inline const EnergyBlockDescriptor& Descriptor(const std::string& id) {
  static PluginRegistry registry;
  static const PluginLoadReport report = LoadPlugins(registry, {FORMWORK_PLUGIN_BUILD_DIR});
  const EnergyBlockDescriptor* descriptor = registry.FindEnergyBlock(id);
  if (!descriptor) {
    ADD_FAILURE() << id << " not loaded from " << FORMWORK_PLUGIN_BUILD_DIR << ":\n"
                  << report.FailureSummary();
    std::abort();
  }
  return *descriptor;
}

inline std::unique_ptr<EnergyBlock> MakeBlock(const std::string& id, const ParameterValues& given = {}) {
  const EnergyBlockDescriptor& descriptor = Descriptor(id);
  return descriptor.create(ResolveParameters(descriptor.id, descriptor.parameters, given));
}

inline EnergyContext Context(const Mesh& reference, Positions& deformed, const EnergySelection& selection,
                             const Eigen::VectorXd* vertex_weights = nullptr) {
  EnergyContext context;
  context.reference = &reference;
  context.positions = deformed.data();
  context.vertex_weights = vertex_weights;
  context.selection = selection;
  return context;
}

struct Evaluation {
  double energy = 0;  // sum of squared residuals
  int blocks = 0;
  bool ok = true;     // Problem::Evaluate succeeded
  std::vector<double> residuals;
};

inline Evaluation Evaluate(const EnergyBlock& block, const Mesh& reference, Positions deformed,
                           const EnergySelection& selection,
                           const Eigen::VectorXd* vertex_weights = nullptr) {
  ceres::Problem problem;
  Evaluation result;
  result.blocks = block.AddResiduals(Context(reference, deformed, selection, vertex_weights), &problem);
  EXPECT_EQ(result.blocks, problem.NumResidualBlocks());
  double cost = 0;  // ceres reports 1/2 sum |r|^2
  if (problem.NumResidualBlocks() > 0) {
    result.ok = problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &result.residuals,
                                 nullptr, nullptr);
  }
  result.energy = 2 * cost;
  return result;
}

// Probes every residual block at the deformed positions with the shipped derivative checker
// (formwork/derivative_check.h: central differences, steps relative to the mean edge length)
// and returns the worst relative error of the analytic Jacobians, each block's error measured
// against its largest entry (entry-wise measures report the differencing noise of an entry of
// 1e-8 next to entries of 1, a far vertex of a path, as a large relative error).
inline double CheckGradients(const EnergyBlock& block, const Mesh& reference, Positions deformed,
                             const EnergySelection& selection,
                             const Eigen::VectorXd* vertex_weights = nullptr) {
  DerivativeCheckOptions options;
  DerivativeCheckReport report = BeginDerivativeCheck("constraint block", reference, options);
  CheckDerivativesAt(block, reference, deformed, selection, options, &report, nullptr, vertex_weights);
  EXPECT_GT(report.num_checked, 0);
  for (const ResidualBlockCheck& b : report.blocks) {
    EXPECT_TRUE(b.evaluated) << report.Summary();
  }
  double jacobian_scale = 0;
  for (const ResidualBlockCheck& b : report.blocks) {
    jacobian_scale = std::max({jacobian_scale, std::abs(b.worst_analytic), std::abs(b.worst_finite_difference)});
  }
  EXPECT_GT(jacobian_scale, 0) << "all Jacobians are zero: nothing was compared";
  return report.max_relative_error;
}

inline Positions RandomDisplacement(int rows, double amplitude, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  Positions d(rows, 3);
  for (int i = 0; i < rows; ++i) {
    for (int k = 0; k < 3; ++k) d(i, k) = uniform(generator);
  }
  return d;
}

// The MeshPoint at a vertex, found from the faces directly (independent of surface_path.cc).
inline MeshPoint AtVertex(const Mesh& mesh, int vertex) {
  const FaceIndices faces = mesh.faces();
  for (int f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (faces(f, k) == vertex) {
        MeshPoint point;
        point.face = f;
        point.barycentric = Eigen::Vector3d::Zero();
        point.barycentric[k] = 1;
        return point;
      }
    }
  }
  ADD_FAILURE() << "vertex " << vertex << " is in no face";
  return MeshPoint{};
}

inline SurfacePath PathThroughVertices(const Mesh& mesh, const std::vector<int>& vertices, bool closed) {
  SurfacePath path;
  path.closed = closed;
  for (int v : vertices) path.points.push_back(AtVertex(mesh, v));
  return path;
}

// A path of random interior points in random faces (general position: every point depends on
// three vertices), as a stress test for the stencils and the deduplication of vertex blocks.
inline SurfacePath RandomFacePath(const Mesh& mesh, int num_points, bool closed, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_int_distribution<int> face(0, mesh.num_faces() - 1);
  std::uniform_real_distribution<double> uniform(0.1, 1.0);
  SurfacePath path;
  path.closed = closed;
  for (int i = 0; i < num_points; ++i) {
    MeshPoint point;
    point.face = face(generator);
    point.barycentric = Eigen::Vector3d(uniform(generator), uniform(generator), uniform(generator));
    point.barycentric /= point.barycentric.sum();
    path.points.push_back(point);
  }
  return path;
}

// A walk over faces that share an edge, one random interior point per face: short segments
// as on a real surface path, every point depending on three vertices.
inline SurfacePath FaceWalkPath(const Mesh& mesh, int num_points, unsigned seed) {
  const FaceIndices faces = mesh.faces();
  std::vector<std::vector<int>> neighbours(faces.rows());
  for (int f = 0; f < faces.rows(); ++f) {
    for (int g = f + 1; g < faces.rows(); ++g) {
      int shared = 0;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) shared += faces(f, i) == faces(g, j);
      }
      if (shared == 2) {
        neighbours[f].push_back(g);
        neighbours[g].push_back(f);
      }
    }
  }
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(0.1, 1.0);
  SurfacePath path;
  int face = std::uniform_int_distribution<int>(0, faces.rows() - 1)(generator), previous = -1;
  for (int i = 0; i < num_points; ++i) {
    MeshPoint point;
    point.face = face;
    point.barycentric = Eigen::Vector3d(uniform(generator), uniform(generator), uniform(generator));
    point.barycentric /= point.barycentric.sum();
    path.points.push_back(point);
    std::vector<int> options;
    for (int g : neighbours[face]) {
      if (g != previous) options.push_back(g);
    }
    previous = face;
    face = options[std::uniform_int_distribution<int>(0, static_cast<int>(options.size()) - 1)(generator)];
  }
  return path;
}

// Vertices with |z - z0| < 1e-9, sorted by the angle around the z axis.
inline std::vector<int> RingAtHeight(const Mesh& mesh, double z0) {
  const Positions p = mesh.positions();
  std::vector<int> ring;
  for (int v = 0; v < p.rows(); ++v) {
    if (std::abs(p(v, 2) - z0) < 1e-9) ring.push_back(v);
  }
  std::sort(ring.begin(), ring.end(), [&](int a, int b) {
    return std::atan2(p(a, 1), p(a, 0)) < std::atan2(p(b, 1), p(b, 0));
  });
  return ring;
}

// The MeshPoint at (x, y) on a mesh in the z = 0 plane: the face whose triangle contains it.
inline MeshPoint OnPlane(const Mesh& mesh, double x, double y) {
  const FaceIndices faces = mesh.faces();
  const Positions p = mesh.positions();
  for (int f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector2d a = p.row(faces(f, 0)).head<2>(), b = p.row(faces(f, 1)).head<2>(),
                          c = p.row(faces(f, 2)).head<2>();
    Eigen::Matrix2d m;
    m << b - a, c - a;
    const Eigen::Vector2d uv = m.inverse() * (Eigen::Vector2d(x, y) - a);
    const Eigen::Vector3d bary(1 - uv[0] - uv[1], uv[0], uv[1]);
    if (bary.minCoeff() >= -1e-12) {
      MeshPoint point;
      point.face = f;
      point.barycentric = bary.cwiseMax(0.0);
      point.barycentric /= point.barycentric.sum();
      return point;
    }
  }
  ADD_FAILURE() << "(" << x << ", " << y << ") is outside the mesh";
  return MeshPoint{};
}

// The vertex nearest to `point`.
inline int NearestVertex(const Mesh& mesh, const Eigen::Vector3d& point) {
  const Positions p = mesh.positions();
  int best = 0;
  for (int v = 1; v < p.rows(); ++v) {
    if ((p.row(v).transpose() - point).norm() < (p.row(best).transpose() - point).norm()) best = v;
  }
  return best;
}

inline Mesh Scaled(const Mesh& mesh, double factor) {
  return Mesh::FromArrays(mesh.positions() * factor, mesh.faces(), "scaled");
}

inline Eigen::Vector3d PointPosition(const Mesh& mesh, const Positions& positions, const MeshPoint& point) {
  const FaceIndices faces = mesh.faces();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) p += point.barycentric[k] * positions.row(faces(point.face, k)).transpose();
  return p;
}

// Path length computed here, independently of the plugins.
inline double PathLength(const Mesh& mesh, const Positions& positions, const SurfacePath& path) {
  double length = 0;
  for (int s = 0; s < path.num_segments(); ++s) {
    length += (PointPosition(mesh, positions, path.points[(s + 1) % path.points.size()]) -
               PointPosition(mesh, positions, path.points[s]))
                  .norm();
  }
  return length;
}

}  // namespace testing_support
}  // namespace formwork
