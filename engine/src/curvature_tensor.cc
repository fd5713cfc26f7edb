// SPDX-License-Identifier: MIT
// Cohen-Steiner-Morvan curvature tensor (thesis eq. 3.13) with the analytic derivatives of
// Appendix A.1.2, and the per-mesh principal curvature estimate built on it.
#include "formwork/curvature_tensor.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <deque>

#include "formwork/error.h"
#include "formwork/geometry.h"

namespace formwork {

namespace {

Eigen::Vector3d Point(const double* const* positions, int local) {
  return Eigen::Map<const Eigen::Vector3d>(positions[local]);
}

// Adds g (a 3-vector, the gradient of a scalar s with respect to local vertex l) times the
// matrix M to the derivative slots of l: d(s M) / dx_{l,c} += g_c M.
void AddScaled(std::vector<Eigen::Matrix3d>* derivatives, int local, const Eigen::Vector3d& g,
               const Eigen::Matrix3d& m) {
  for (int c = 0; c < 3; ++c) (*derivatives)[3 * local + c] += g[c] * m;
}

// Any unit vector orthogonal to n (n unit).
Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d axis = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                                                     : Eigen::Vector3d::UnitY();
  return n.cross(axis).normalized();
}

}  // namespace

std::vector<std::vector<int>> CurvatureRegions(const Mesh& mesh, double radius) {
  const TriMesh& om = mesh.om();
  const int n = mesh.num_vertices();
  std::vector<std::vector<int>> regions(n);
  if (!(radius > 0)) {
    for (int v = 0; v < n; ++v) regions[v] = {v};
    return regions;
  }
  const Positions p = mesh.positions();
  const double radius2 = radius * radius;
  // Breadth-first search inside the ball; `stamp` marks vertices seen for the current centre so
  // the search costs only the region it visits.
  std::vector<int> stamp(n, -1);
  std::deque<int> queue;
  for (int v = 0; v < n; ++v) {
    std::vector<int>& region = regions[v];
    stamp[v] = v;
    queue.assign(1, v);
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop_front();
      region.push_back(u);
      for (const auto wh : om.vv_range(om.vertex_handle(u))) {
        const int w = wh.idx();
        if (stamp[w] == v) continue;
        stamp[w] = v;
        if ((p.row(w) - p.row(v)).squaredNorm() <= radius2) queue.push_back(w);
      }
    }
  }
  return regions;
}

namespace {

// Per-thread marks for BuildCurvatureStencil, indexed by global vertex, face and edge ids. A
// mark is valid only if its stamp is the current call's, so nothing is cleared between calls
// and each call costs only what its stencil touches. (Hash maps here made the stencils most of
// the cost of a cross-scale curvature field: regions of a few hundred vertices on bunny00.)
struct StencilMarks {
  std::vector<unsigned> region_stamp;  // vertex is in S
  std::vector<unsigned> local_stamp;   // vertex has a local index ...
  std::vector<int> local_index;        // ... this one
  std::vector<unsigned> face_stamp, edge_stamp;
  unsigned stamp = 0;

  void Begin(size_t vertices, size_t faces, size_t edges) {
    if (++stamp == 0) {  // wrapped: every old stamp could match again
      std::fill(region_stamp.begin(), region_stamp.end(), 0u);
      std::fill(local_stamp.begin(), local_stamp.end(), 0u);
      std::fill(face_stamp.begin(), face_stamp.end(), 0u);
      std::fill(edge_stamp.begin(), edge_stamp.end(), 0u);
      stamp = 1;
    }
    if (region_stamp.size() < vertices) {
      region_stamp.resize(vertices, 0u);
      local_stamp.resize(vertices, 0u);
      local_index.resize(vertices, -1);
    }
    if (face_stamp.size() < faces) face_stamp.resize(faces, 0u);
    if (edge_stamp.size() < edges) edge_stamp.resize(edges, 0u);
  }
};

}  // namespace

CurvatureStencil BuildCurvatureStencil(const Mesh& mesh, int vertex,
                                       const std::vector<int>& region) {
  const TriMesh& om = mesh.om();
  if (vertex < 0 || vertex >= mesh.num_vertices()) {
    throw Error("curvature tensor", "vertex " + std::to_string(vertex) + " out of range");
  }
  thread_local StencilMarks marks;
  marks.Begin(om.n_vertices(), om.n_faces(), om.n_edges());
  const unsigned stamp = marks.stamp;
  CurvatureStencil stencil;
  for (int u : region) {
    if (u < 0 || u >= mesh.num_vertices()) {
      throw Error("curvature tensor", "the region of vertex " + std::to_string(vertex) +
                                          " holds vertex " + std::to_string(u) + ", out of range");
    }
    marks.region_stamp[u] = stamp;
  }
  if (marks.region_stamp[vertex] != stamp) {
    throw Error("curvature tensor", "the region of vertex " + std::to_string(vertex) +
                                        " does not contain the vertex");
  }
  auto in_region = [&](int id) { return marks.region_stamp[id] == stamp ? 1 : 0; };
  // Region in BFS order with the centre first (CurvatureRegions already gives that order).
  stencil.region.push_back(vertex);
  for (int u : region) {
    if (u != vertex) stencil.region.push_back(u);
  }
  auto local_of = [&](int global) {
    if (marks.local_stamp[global] == stamp) return marks.local_index[global];
    const int index = static_cast<int>(stencil.vertices.size());
    marks.local_stamp[global] = stamp;
    marks.local_index[global] = index;
    stencil.vertices.push_back(global);
    return index;
  };
  local_of(vertex);
  for (int u : stencil.region) {
    const auto uh = om.vertex_handle(u);
    for (const auto fh : om.vf_range(uh)) {
      if (marks.face_stamp[fh.idx()] == stamp) continue;
      marks.face_stamp[fh.idx()] = stamp;
      int ids[3], k = 0;
      for (const auto vh : om.fv_range(fh)) ids[k++] = vh.idx();
      CurvatureStencil::Face face;
      face.i = local_of(ids[0]);
      face.j = local_of(ids[1]);
      face.k = local_of(ids[2]);
      face.fraction = (in_region(ids[0]) + in_region(ids[1]) + in_region(ids[2])) / 3.0;  // B_f of eq. (A.11)
      face.id = fh.idx();
      stencil.faces.push_back(face);
    }
    for (const auto eh : om.ve_range(uh)) {
      if (marks.edge_stamp[eh.idx()] == stamp) continue;
      marks.edge_stamp[eh.idx()] = stamp;
      if (om.is_boundary(eh)) {
        // beta = 0 on a boundary edge (one face only), so it adds nothing to K; B still holds
        // its faces' areas, which is why boundary values are biased and flagged.
        stencil.boundary = true;
        continue;
      }
      const auto h0 = om.halfedge_handle(eh, 0);
      const auto h1 = om.halfedge_handle(eh, 1);
      const int a = om.from_vertex_handle(h0).idx();
      const int b = om.to_vertex_handle(h0).idx();
      CurvatureStencil::Edge edge;
      edge.a = local_of(a);
      edge.b = local_of(b);
      edge.left = local_of(om.to_vertex_handle(om.next_halfedge_handle(h0)).idx());
      edge.right = local_of(om.to_vertex_handle(om.next_halfedge_handle(h1)).idx());
      edge.fraction = (in_region(a) + in_region(b)) / 2.0;  // B_e of eq. (A.16)
      edge.id = eh.idx();
      stencil.edges.push_back(edge);
    }
  }
  // No incident face means B is empty (an isolated vertex; a region always contains its centre's
  // faces, so this is a property of the centre).
  stencil.isolated = stencil.faces.empty();
  return stencil;
}

void EvaluateCurvatureTensor(const CurvatureStencil& stencil,
                             const double* const* local_positions, bool with_derivatives,
                             CurvatureTensorValue* value) {
  const int n = static_cast<int>(stencil.vertices.size());
  value->tensor.setZero();
  value->area = 0;
  value->normal.setZero();
  value->derivatives.clear();
  std::vector<Eigen::Vector3d> area_gradient;  // d|B| / dx_l
  std::vector<Eigen::Matrix3d> raw;            // dK^ / dx_{l,c} of eq. (A.8)
  if (with_derivatives) {
    area_gradient.assign(n, Eigen::Vector3d::Zero());
    raw.assign(3 * n, Eigen::Matrix3d::Zero());
  }

  // |B| = sum_f B_f A_f and its gradient (A.11 with A.1: dA_f / dv_1 = n x e_23 / 2).
  for (const CurvatureStencil::Face& f : stencil.faces) {
    const Eigen::Vector3d pi = Point(local_positions, f.i), pj = Point(local_positions, f.j),
                          pk = Point(local_positions, f.k);
    const Eigen::Vector3d cross = (pj - pi).cross(pk - pi);
    const double twice_area = cross.norm();
    value->area += f.fraction * 0.5 * twice_area;
    value->normal += f.fraction * 0.5 * cross;
    if (with_derivatives && twice_area > 0) {
      const Eigen::Vector3d unit = cross / twice_area;
      area_gradient[f.i] += f.fraction * 0.5 * unit.cross(pk - pj);
      area_gradient[f.j] += f.fraction * 0.5 * unit.cross(pi - pk);
      area_gradient[f.k] += f.fraction * 0.5 * unit.cross(pj - pi);
    }
  }

  // K^ = sum_e beta(e) |e ∩ B| ebar ebar^T = sum_e beta B_e e e^T / |e|   (3.13, A.7).
  Eigen::Matrix3d raw_tensor = Eigen::Matrix3d::Zero();
  for (const CurvatureStencil::Edge& edge : stencil.edges) {
    const Eigen::Vector3d pa = Point(local_positions, edge.a), pb = Point(local_positions, edge.b),
                          pl = Point(local_positions, edge.left),
                          pr = Point(local_positions, edge.right);
    const Eigen::Vector3d e = pb - pa;
    const double length = e.norm();
    if (!(length > 0)) continue;  // a collapsed edge has no direction and no length in B
    const Eigen::Vector3d cross_left = e.cross(pl - pa);      // face (a, b, left)
    const Eigen::Vector3d cross_right = (pa - pb).cross(pr - pb);  // face (b, a, right)
    const double twice_left = cross_left.norm(), twice_right = cross_right.norm();
    if (!(twice_left > 0) || !(twice_right > 0)) continue;  // a normal is undefined: beta = 0
    const Eigen::Vector3d n_left = cross_left / twice_left, n_right = cross_right / twice_right;
    const Eigen::Vector3d unit = e / length;
    // Signed dihedral angle, convex positive: the convention of SignedDihedralAngles.
    const double beta = std::atan2(n_left.cross(n_right).dot(unit), n_left.dot(n_right));
    const Eigen::Matrix3d outer = e * e.transpose() / length;  // |e| ebar ebar^T
    raw_tensor += beta * edge.fraction * outer;
    if (!with_derivatives) continue;

    // Dihedral angle gradients (A.12 to A.15, [BMF03]) written with the heights h of the
    // opposite vertices over the edge line and the foot parameters t along the edge: moving an
    // opposite vertex along its face normal by dh turns that face by -dh / h; the edge's
    // endpoints share that rotation in the proportions (1 - t) and t.
    const double h_left = twice_left / length, h_right = twice_right / length;
    const double t_left = (pl - pa).dot(e) / (length * length);
    const double t_right = (pr - pa).dot(e) / (length * length);
    const Eigen::Vector3d g_left = n_left / h_left, g_right = n_right / h_right;
    const Eigen::Vector3d d_beta_a = (1 - t_left) * g_left + (1 - t_right) * g_right;
    const Eigen::Vector3d d_beta_b = t_left * g_left + t_right * g_right;
    const Eigen::Vector3d d_beta_l = -g_left, d_beta_r = -g_right;
    const Eigen::Matrix3d beta_term = edge.fraction * outer;
    AddScaled(&raw, edge.a, d_beta_a, beta_term);
    AddScaled(&raw, edge.b, d_beta_b, beta_term);
    AddScaled(&raw, edge.left, d_beta_l, beta_term);
    AddScaled(&raw, edge.right, d_beta_r, beta_term);
    // d(e e^T / |e|) along coordinate c of b (A.9, A.10, A.16 combined):
    // (u_c e^T + e u_c^T) / |e| - e_c e e^T / |e|^3; the same with opposite sign for a.
    const double s = beta * edge.fraction;
    for (int c = 0; c < 3; ++c) {
      Eigen::Matrix3d d = -e[c] / (length * length * length) * (e * e.transpose());
      d.row(c) += e.transpose() / length;
      d.col(c) += e / length;
      raw[3 * edge.b + c] += s * d;
      raw[3 * edge.a + c] -= s * d;
    }
  }

  if (!(value->area > 0)) {
    // Empty or zero-area B (isolated vertex, collapsed ring): K = 0 by definition, derivatives
    // zero, so nothing downstream divides by zero.
    if (with_derivatives) value->derivatives.assign(3 * n, Eigen::Matrix3d::Zero());
    return;
  }
  const double inverse_area = 1.0 / value->area;
  value->tensor = raw_tensor * inverse_area;
  if (!with_derivatives) return;
  // dK = dK^ / |B| - K^ d|B| / |B|^2   (A.7).
  value->derivatives.resize(3 * n);
  for (int l = 0; l < n; ++l) {
    for (int c = 0; c < 3; ++c) {
      value->derivatives[3 * l + c] =
          raw[3 * l + c] * inverse_area - value->tensor * (area_gradient[l][c] * inverse_area);
    }
  }
}

PrincipalCurvatures SelectPrincipalCurvatures(const Eigen::Matrix3d& tensor,
                                              const Eigen::Vector3d& normal_hint,
                                              NormalEigenvalueRule rule) {
  PrincipalCurvatures result;
  const double hint_norm = normal_hint.norm();
  const bool has_hint = hint_norm > 0 && std::isfinite(hint_norm);
  const Eigen::Vector3d hint = has_hint ? Eigen::Vector3d(normal_hint / hint_norm)
                                        : Eigen::Vector3d::UnitZ();
  if (!tensor.allFinite() || tensor.cwiseAbs().maxCoeff() == 0) {
    // K = 0 (a plane, an isolated vertex): flat and umbilic, directions any tangent frame.
    result.normal = hint;
    result.eigenvector1 = AnyOrthogonal(hint);
    result.eigenvector2 = hint.cross(result.eigenvector1);
    result.direction1 = result.eigenvector2;
    result.direction2 = result.eigenvector1;
    result.point = CurvaturePoint::kUmbilic;
    return result;
  }
  // K is symmetric by construction; symmetrize against rounding before the solver.
  const Eigen::Matrix3d symmetric = 0.5 * (tensor + tensor.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(symmetric);
  const Eigen::Vector3d lambda = solver.eigenvalues();  // ascending
  const Eigen::Matrix3d u = solver.eigenvectors();
  const double scale = lambda.cwiseAbs().maxCoeff();
  const double tolerance = kCurvatureEigenvalueTolerance * scale;

  // The normal eigenvalue: the eigenvector most aligned with the region's normal, or (the
  // thesis's wording) the eigenvalue closest to zero. See NormalEigenvalueRule for why the
  // first is the default; on smooth, well-sampled surfaces both pick the same one.
  int normal = 0;
  const bool aligned = rule == NormalEigenvalueRule::kAlignedWithNormal && has_hint;
  for (int k = 1; k < 3; ++k) {
    const bool better = aligned ? std::abs(u.col(k).dot(hint)) > std::abs(u.col(normal).dot(hint))
                                : std::abs(lambda[k]) < std::abs(lambda[normal]);
    if (better) normal = k;
  }
  int tangent[2] = {(normal + 1) % 3, (normal + 2) % 3};
  // Cylindric (A.1.2 case 2): a tangent eigenvalue (nearly) equal to the normal one. With the
  // thesis's rule "nearly equal" compares magnitudes, as the case's wording does.
  auto gap = [&](int k) {
    return aligned ? std::abs(lambda[k] - lambda[normal])
                   : std::abs(std::abs(lambda[k]) - std::abs(lambda[normal]));
  };
  if (gap(tangent[1]) < gap(tangent[0])) std::swap(tangent[0], tangent[1]);
  const bool small_pair_equal = gap(tangent[0]) <= tolerance;
  // Eigen pairs (value, vector): the normal one, the tangent one paired with it if cylindric
  // (`small`), and the other tangent one (`distinct`).
  double normal_value = lambda[normal];
  Eigen::Vector3d normal_vector = u.col(normal);
  double small_value = lambda[tangent[0]];
  Eigen::Vector3d small_vector = u.col(tangent[0]);
  if (small_pair_equal && has_hint) {
    // Cylindric: the pair is (nearly) one double eigenvalue, and the solver's basis of its
    // eigenspace is arbitrary (on an exact cylinder it returns 45 degree mixtures of the normal
    // and the circumferential tangent). Rotate the basis within that plane so that one vector
    // is the hint's projection: the values change by at most the tolerance (Rayleigh quotients
    // inside the pair), the directions become the right ones.
    const Eigen::Vector3d a = u.col(normal), b = u.col(tangent[0]);
    const double ha = hint.dot(a), hb = hint.dot(b);
    const double length = std::hypot(ha, hb);
    if (length > 0) {
      normal_vector = (ha * a + hb * b) / length;
      small_vector = (-hb * a + ha * b) / length;
      normal_value = normal_vector.dot(symmetric * normal_vector);
      small_value = small_vector.dot(symmetric * small_vector);
    }
  }
  const double distinct_value = lambda[tangent[1]];
  const Eigen::Vector3d distinct_vector = u.col(tangent[1]);
  const bool distinct_is_first = distinct_value >= small_value;
  result.kappa1 = distinct_is_first ? distinct_value : small_value;
  result.kappa2 = distinct_is_first ? small_value : distinct_value;
  result.eigenvector1 = distinct_is_first ? distinct_vector : small_vector;
  result.eigenvector2 = distinct_is_first ? small_vector : distinct_vector;
  result.normal_eigenvalue = normal_value;
  result.normal = normal_vector;
  // The swap of THESIS-NOTES.md: the CSM eigenvector of kappa_i lies along the other direction.
  result.direction1 = result.eigenvector2;
  result.direction2 = result.eigenvector1;
  if (result.kappa1 - result.kappa2 <= tolerance) {
    result.point = CurvaturePoint::kUmbilic;
  } else if (small_pair_equal) {
    result.point = CurvaturePoint::kCylindric;
    result.distinct = distinct_is_first ? 1 : 2;  // the curvature outside the small pair
  } else {
    result.point = CurvaturePoint::kGeneric;
  }
  return result;
}

Eigen::Vector2d PrincipalCurvatureDerivative(const PrincipalCurvatures& curvatures,
                                             const Eigen::Matrix3d& tensor_derivative,
                                             UmbilicDerivative umbilic,
                                             CylindricDerivative cylindric) {
  const Eigen::Matrix3d& d = tensor_derivative;
  const double d1 = curvatures.eigenvector1.dot(d * curvatures.eigenvector1);  // (A.4)
  const double d2 = curvatures.eigenvector2.dot(d * curvatures.eigenvector2);
  switch (curvatures.point) {
    case CurvaturePoint::kGeneric:
      return {d1, d2};
    case CurvaturePoint::kCylindric: {
      if (cylindric == CylindricDerivative::kRotatedVector) {
        // The other curvature is the Rayleigh quotient of the basis vector that
        // SelectPrincipalCurvatures rotated away from the normal hint; K is a multiple of the
        // identity on the pair's plane, so the rotation adds nothing to first order.
        return {d1, d2};
      }
      // (A.5): d kappa_other = 2 dH - d kappa_distinct = trace(dK) - d kappa_distinct.
      const double trace = d.trace();
      return curvatures.distinct == 1 ? Eigen::Vector2d(d1, trace - d1)
                                      : Eigen::Vector2d(trace - d2, d2);
    }
    case CurvaturePoint::kUmbilic: {
      const double average = umbilic == UmbilicDerivative::kMeanCurvature
                                 ? 0.5 * d.trace()       // (A.6) as printed
                                 : 0.5 * (d1 + d2);      // average over the tangent eigenspace
      return {average, average};
    }
  }
  return {d1, d2};
}

PrincipalCurvatureField EstimatePrincipalCurvatures(const Mesh& mesh,
                                                    const CurvatureOptions& options) {
  const int n = mesh.num_vertices();
  PrincipalCurvatureField field;
  field.kappa1 = Eigen::VectorXd::Zero(n);
  field.kappa2 = Eigen::VectorXd::Zero(n);
  field.direction1 = Positions::Zero(n, 3);
  field.direction2 = Positions::Zero(n, 3);
  field.normal = Positions::Zero(n, 3);
  field.area = Eigen::VectorXd::Zero(n);
  field.flags = Eigen::VectorXi::Zero(n);
  field.points.assign(n, CurvaturePoint::kUmbilic);
  field.tensors.assign(n, Eigen::Matrix3d::Zero());
  const Positions positions = mesh.positions();
  const std::vector<std::vector<int>> regions = CurvatureRegions(mesh, options.radius);
  std::vector<const double*> pointers;
  CurvatureTensorValue value;
  for (int v = 0; v < n; ++v) {
    const CurvatureStencil stencil = BuildCurvatureStencil(mesh, v, regions[v]);
    pointers.clear();
    for (int g : stencil.vertices) pointers.push_back(positions.data() + 3 * g);
    EvaluateCurvatureTensor(stencil, pointers.data(), false, &value);
    const PrincipalCurvatures pc =
        SelectPrincipalCurvatures(value.tensor, value.normal, options.normal_rule);
    field.kappa1[v] = pc.kappa1;
    field.kappa2[v] = pc.kappa2;
    field.direction1.row(v) = pc.direction1.transpose();
    field.direction2.row(v) = pc.direction2.transpose();
    field.normal.row(v) = pc.normal.transpose();
    field.area[v] = value.area;
    field.points[v] = pc.point;
    field.tensors[v] = value.tensor;
    field.flags[v] = (stencil.boundary ? kCurvatureBoundary : 0) |
                     (stencil.isolated ? kCurvatureIsolated : 0);
  }
  return field;
}

double AverageEdgeLength(const Mesh& mesh) {
  if (mesh.num_edges() == 0) return 0;
  return EdgeLengths(mesh).mean();
}

}  // namespace formwork
