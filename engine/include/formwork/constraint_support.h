// SPDX-License-Identifier: MIT
// Shared, header-only support for the constraint energy plugins (energy.length, energy.area,
// energy.normal_curvature, energy.path_curvature, energy.triangle_metric): context checks,
// local numbering of the vertices one residual depends on, and surface-point stencils.
// Inline, so plugins built outside the source tree can use it with nothing but the engine's
// headers.
#pragma once

#include <ceres/dynamic_cost_function.h>
#include <ceres/problem.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "formwork/energy_block.h"
#include "formwork/error.h"
#include "formwork/mesh.h"
#include "formwork/surface_path.h"

namespace formwork {
namespace constraint {

/// Throws formwork::Error (owner `id`) unless the context has a reference mesh, deformed
/// positions and (if given) one vertex weight per vertex. What EnergyBlock::Measure needs.
inline void CheckGeometry(const char* id, const EnergyContext& context) {
  if (!context.reference) throw Error(id, "no reference mesh in the energy context");
  if (!context.positions) throw Error(id, "no deformed positions in the energy context");
  if (context.vertex_weights &&
      context.vertex_weights->size() != context.reference->num_vertices()) {
    throw Error(id, "vertex_weights has " + std::to_string(context.vertex_weights->size()) +
                        " entries for " + std::to_string(context.reference->num_vertices()) +
                        " vertices");
  }
}

/// CheckGeometry, and a problem to add residuals to. What EnergyBlock::AddResiduals needs.
inline void CheckContext(const char* id, const EnergyContext& context, const ceres::Problem* problem) {
  CheckGeometry(id, context);
  if (!problem) throw Error(id, "no ceres::Problem to add residuals to");
}

/// Total area of the reference mesh, A_M in (3.18) and (3.10); throws if it is zero.
inline double ReferenceArea(const char* id, const Mesh& mesh) {
  // Straight from the half-edge structure: Mesh::faces() and positions() are copies, and a
  // setup with many constraints asks this once per constraint.
  const TriMesh& om = mesh.om();
  double area = 0;
  for (const auto fh : om.faces()) {
    auto v = om.cfv_iter(fh);
    const auto& a = om.point(*v);
    const auto& b = om.point(*++v);
    const auto& c = om.point(*++v);
    const Eigen::Vector3d ab(b[0] - a[0], b[1] - a[1], b[2] - a[2]), ac(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    area += 0.5 * ab.cross(ac).norm();
  }
  if (!(area > 0)) throw Error(id, "the reference mesh has no area");
  return area;
}

/// The skew matrix [v]x with [v]x w = v x w.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Derivative of u / |u| with respect to u: (I - u^ u^T) / |u|.
inline Eigen::Matrix3d NormalizeJacobian(const Eigen::Vector3d& u) {
  const double length = u.norm();
  const Eigen::Vector3d unit = u / length;
  return (Eigen::Matrix3d::Identity() - unit * unit.transpose()) / length;
}

/// The vertices one residual depends on, numbered locally in first-use order. Ceres forbids
/// a parameter block twice in one residual block, so every vertex appears once here and the
/// Jacobian columns of repeated uses are accumulated into its local column block.
class LocalVertices {
 public:
  int Add(int vertex) {
    auto [it, inserted] = local_.emplace(vertex, static_cast<int>(vertices_.size()));
    if (inserted) vertices_.push_back(vertex);
    return it->second;
  }
  int size() const { return static_cast<int>(vertices_.size()); }
  const std::vector<int>& vertices() const { return vertices_; }
  /// Parameter blocks `positions + 3 v` in local order (the EnergyContext layout).
  std::vector<double*> Blocks(double* positions) const {
    std::vector<double*> blocks;
    blocks.reserve(vertices_.size());
    for (int v : vertices_) blocks.push_back(positions + 3 * v);
    return blocks;
  }

 private:
  std::unordered_map<int, int> local_;
  std::vector<int> vertices_;
};

/// A surface point as a weighted sum of up to three vertices: only the non-zero barycentric
/// weights are kept, so a point on an edge or at a vertex depends only on those vertices.
struct PointStencil {
  int count = 0;
  std::array<int, 3> vertex{};  ///< global vertex indices
  std::array<int, 3> local{};   ///< indices into the residual's LocalVertices
  std::array<double, 3> weight{};

  Eigen::Vector3d Position(double const* const* parameters) const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < count; ++k) p += weight[k] * Eigen::Vector3d(parameters[local[k]]);
    return p;
  }
  /// Position in a `#V x 3` row-major array such as EnergyContext::positions.
  Eigen::Vector3d PositionIn(const double* positions) const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < count; ++k) p += weight[k] * Eigen::Vector3d(positions + 3 * vertex[k]);
    return p;
  }
  /// Position on the mesh's own (reference) points.
  Eigen::Vector3d Position(const Mesh& mesh) const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < count; ++k) p += weight[k] * mesh.point(vertex[k]);
    return p;
  }
  Eigen::Vector3d Position(const Positions& positions) const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int k = 0; k < count; ++k) p += weight[k] * positions.row(vertex[k]).transpose();
    return p;
  }
};

namespace detail {

// MakeStencil once the point's face is known to exist, with that face's three vertices.
inline PointStencil StencilOnFace(const char* id, const std::array<int, 3>& corners, const MeshPoint& point,
                                  int index, LocalVertices* local) {
  const Eigen::Vector3d& b = point.barycentric;
  if (!b.allFinite() || b.minCoeff() < 0 || std::abs(b.sum() - 1) > 1e-9) {
    throw Error(id, "path point " + std::to_string(index) + " has barycentric coordinates (" +
                        std::to_string(b[0]) + ", " + std::to_string(b[1]) + ", " + std::to_string(b[2]) +
                        "): they must be non-negative and sum to 1");
  }
  PointStencil stencil;
  for (int k = 0; k < 3; ++k) {
    if (b[k] == 0) continue;
    stencil.vertex[stencil.count] = corners[k];
    stencil.weight[stencil.count] = b[k];
    stencil.local[stencil.count] = local ? local->Add(corners[k]) : -1;
    ++stencil.count;
  }
  return stencil;
}

inline void CheckPointFace(const char* id, const MeshPoint& point, int index, int num_faces) {
  if (point.face < 0 || point.face >= num_faces) {
    throw Error(id, "path point " + std::to_string(index) + " has face " + std::to_string(point.face) +
                        " outside [0, " + std::to_string(num_faces) + ")");
  }
}

}  // namespace detail

/// Validates path point `index` (face in range, finite non-negative weights summing to 1
/// within 1e-9) and returns its stencil, adding its vertices to `local`. Throws formwork::Error
/// naming the point otherwise.
inline PointStencil MakeStencil(const char* id, const FaceIndices& faces, const MeshPoint& point,
                                int index, LocalVertices* local) {
  detail::CheckPointFace(id, point, index, static_cast<int>(faces.rows()));
  return detail::StencilOnFace(id, {faces(point.face, 0), faces(point.face, 1), faces(point.face, 2)}, point,
                               index, local);
}

/// The same on the mesh itself, for callers without a FaceIndices copy at hand (Mesh::faces()
/// builds one from the half-edge structure on every call; the face's vertices are read from
/// that structure here, in the same order).
inline PointStencil MakeStencil(const char* id, const Mesh& mesh, const MeshPoint& point, int index,
                                LocalVertices* local) {
  detail::CheckPointFace(id, point, index, mesh.num_faces());
  std::array<int, 3> corners{};
  int k = 0;
  for (const auto vh : mesh.om().fv_range(TriMesh::FaceHandle(point.face))) corners[k++] = vh.idx();
  return detail::StencilOnFace(id, corners, point, index, local);
}

/// True if two stencils are the same surface point in every deformation (same vertices with
/// the same weights, in any order or face): e.g. a vertex repeated where two shortest paths
/// join, or an edge point written in either of the edge's faces.
inline bool SameSurfacePoint(const PointStencil& a, const PointStencil& b) {
  if (a.count != b.count) return false;
  for (int i = 0; i < a.count; ++i) {
    bool found = false;
    for (int j = 0; j < b.count; ++j) {
      if (a.vertex[i] == b.vertex[j] && std::abs(a.weight[i] - b.weight[j]) <= 1e-12) found = true;
    }
    if (!found) return false;
  }
  return true;
}

/// Mean of the per-vertex weights over the given vertices, weighted by `share` (e.g. the
/// barycentric weights of a segment's end points); 1 without per-vertex weights.
inline double MeanVertexWeight(const EnergyContext& context, const std::vector<int>& vertices,
                               const std::vector<double>& share) {
  if (!context.vertex_weights) return 1.0;
  double sum = 0, total = 0;
  for (size_t i = 0; i < vertices.size(); ++i) {
    sum += share[i] * (*context.vertex_weights)[vertices[i]];
    total += share[i];
  }
  return total > 0 ? sum / total : 1.0;
}

/// Evaluates `cost` (no Jacobians) at the parameter blocks `blocks`; NaN residuals if the
/// cost rejects the geometry. For EnergyBlock::Measure, which reuses the residuals' code.
inline Eigen::VectorXd EvaluateResiduals(const ceres::CostFunction& cost, const std::vector<double*>& blocks) {
  Eigen::VectorXd residuals(cost.num_residuals());
  if (!cost.Evaluate(blocks.data(), residuals.data(), nullptr)) {
    residuals.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return residuals;
}

/// A ceres::DynamicCostFunction whose parameter blocks are `num_vertices` vertices (3 doubles
/// each) and which has `num_residuals` residuals. Subclasses implement Evaluate; jacobians[j]
/// is row-major `num_residuals x 3` for local vertex j, and a null jacobians[j] is skipped.
class VertexCostFunction : public ceres::DynamicCostFunction {
 public:
  VertexCostFunction(int num_vertices, int num_residuals) {
    for (int j = 0; j < num_vertices; ++j) AddParameterBlock(3);
    SetNumResiduals(num_residuals);
  }

 protected:
  /// Writes the dense `num_residuals x 3 num_vertices` Jacobian `jacobian` into the requested
  /// per-block arrays.
  void Scatter(const Eigen::MatrixXd& jacobian, double** jacobians) const {
    if (!jacobians) return;
    const int rows = num_residuals();
    for (size_t j = 0; j < parameter_block_sizes().size(); ++j) {
      if (!jacobians[j]) continue;
      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < 3; ++c) jacobians[j][3 * r + c] = jacobian(r, 3 * j + c);
      }
    }
  }
};

}  // namespace constraint
}  // namespace formwork
