// SPDX-License-Identifier: MIT
// The quadratic start of a line-straightening image deformation (image_straight_start.h). The
// model is kept as residual rows, so Energy and the normal equations read the same numbers; the
// normal equations go to the Gauss-Newton solver's own CHOLMOD wrapper.
#include "formwork/image_straight_start.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <fmt/format.h>

#include "cholmod_normal_equations.h"
#include "formwork/error.h"
#include "formwork/geometry.h"

namespace formwork {
namespace {

// The smallest area ratio a start may give a face: smaller ones would start the solve where the
// areal and conformal energies are steep (they grow without bound as a face collapses).
constexpr double kMinStartAreaRatio = 0.2;
// Halvings of the displacement tried before giving up on the start.
constexpr int kMaxStartHalvings = 4;
// The largest diagonal shift (relative to the scaled model's unit diagonal) a start may need.
constexpr double kMaxStartShift = 1e-10;
// The largest path-curvature weight the model's line distances follow. A start needs its lines
// straight to a small fraction of a pixel, which weight 10 gives with a wide margin (fisheye
// case: 0.001 px RMS at the default 5); stiffer lines only make the normal equations
// ill-conditioned against the nearly free similarity modes (at 300, CHOLMOD had to regularize
// and the start was useless).
constexpr double kMaxModelLineWeight = 10.0;
// The model's position weight when the setup has none: the model must determine the shape, and
// this is the images' default (ImageDeformationSetup).
constexpr double kModelPositionWeight = 1e-3;

double SignedDoubleArea(const Positions& p, int a, int b, int c) {
  return (p(b, 0) - p(a, 0)) * (p(c, 1) - p(a, 1)) - (p(c, 0) - p(a, 0)) * (p(b, 1) - p(a, 1));
}

double VertexWeight(const Eigen::VectorXd* weights, int v) { return weights ? (*weights)[v] : 1.0; }

}  // namespace

StraightLineModel::StraightLineModel(const Mesh& mesh, const DeformationSetup& setup,
                                     const std::vector<StraightChain>& chains)
    : rest_(mesh.positions()) {
  const DeformationWeights& w = setup.weights;
  const FaceIndices& faces = mesh.faces();
  const int num_vertices = mesh.num_vertices();
  for (size_t k = 0; k < chains.size(); ++k) {
    if (chains[k].vertices.size() < 3) {
      throw Error("straight line start", fmt::format("chain {} has {} vertices; a straight line needs 3", k,
                                                     chains[k].vertices.size()));
    }
    for (int v : chains[k].vertices) {
      if (v < 0 || v >= num_vertices) {
        throw Error("straight line start", fmt::format("chain {}: vertex {} is out of range", k, v));
      }
    }
  }
  const Eigen::VectorXd* vertex_weights = w.vertex_weights ? &*w.vertex_weights : nullptr;
  if (vertex_weights != nullptr && vertex_weights->size() != num_vertices) vertex_weights = nullptr;
  const Eigen::VectorXd face_areas = FaceAreas(mesh);
  const double total_area = face_areas.sum();
  if (!(total_area > 0)) throw Error("straight line start", "the mesh has no area");

  // Hard vertices and their displacements; soft pins and their targets (as displacements).
  std::vector<char> hard(static_cast<size_t>(num_vertices), 0);
  held_ = Eigen::MatrixX2d::Zero(num_vertices, 2);
  for (int v : setup.fixed) {
    if (v >= 0 && v < num_vertices) hard[v] = 1;
  }
  struct SoftPin {
    int vertex;
    double weight;
    Eigen::Vector2d displacement;
  };
  std::vector<SoftPin> soft_pins;
  for (const DeformationConstraint& c : setup.constraints) {
    if (c.type != "position") continue;
    for (int v : c.vertices) {
      if (v < 0 || v >= num_vertices) continue;  // Deform reports it
      if (c.soft) {
        soft_pins.push_back({v, c.weight ? *c.weight : (w.position > 0 ? w.position : 1.0), c.translate.head<2>()});
      } else {
        hard[v] = 1;
        held_.row(v) = c.translate.head<2>().transpose();
      }
    }
  }
  column_.assign(static_cast<size_t>(num_vertices), -1);
  for (int v = 0; v < num_vertices; ++v) {
    if (!hard[v]) {
      column_[v] = num_unknowns_;
      num_unknowns_ += 2;
    }
  }
  const int first_line_column = num_unknowns_;
  num_unknowns_ += 2 * static_cast<int>(chains.size());

  // Fills the local unknowns of vertex v (2 of them) into a term from position `at`.
  auto vertex_unknowns = [&](int v, Term& term, int at) {
    for (int c = 0; c < 2; ++c) {
      term.columns[at + c] = column_[v] < 0 ? -1 : column_[v] + c;
      term.held[at + c] = held_(v, c);
    }
  };
  size_t chain_vertices = 0;
  for (const StraightChain& chain : chains) chain_vertices += chain.vertices.size();
  terms_.reserve(static_cast<size_t>(faces.rows()) + num_vertices + soft_pins.size() + chain_vertices);

  // Faces: the Cauchy-Riemann residuals (conformal) and the divergence (areal) of H.
  for (int f = 0; f < faces.rows(); ++f) {
    const int corner[3] = {faces(f, 0), faces(f, 1), faces(f, 2)};
    if (!(face_areas[f] > 0)) continue;
    Eigen::Matrix2d edges;
    edges.col(0) = (rest_.row(corner[1]) - rest_.row(corner[0])).head<2>().transpose();
    edges.col(1) = (rest_.row(corner[2]) - rest_.row(corner[0])).head<2>().transpose();
    // The rows of edges^-1 are the gradients of the barycentric coordinates of corners 1 and 2.
    const Eigen::Matrix2d inverse = edges.inverse();
    const Eigen::Vector2d g[3] = {-(inverse.row(0) + inverse.row(1)).transpose(), inverse.row(0).transpose(),
                                  inverse.row(1).transpose()};
    const double face_weight = (VertexWeight(vertex_weights, corner[0]) + VertexWeight(vertex_weights, corner[1]) +
                                VertexWeight(vertex_weights, corner[2])) / 3.0 * face_areas[f] / total_area;
    const double sc = std::sqrt(w.conformal * face_weight), sa = std::sqrt(std::max(0.0, w.areal) * face_weight);
    // Local unknowns (u0.x, u0.y, u1.x, u1.y, u2.x, u2.y); H(r, s) = sum_i u_i[r] g_i[s].
    Term term;
    term.rows.resize(3, 6);
    term.offset = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      term.rows.block<1, 2>(0, 2 * i) << sc * g[i].x(), -sc * g[i].y();  // H00 - H11
      term.rows.block<1, 2>(1, 2 * i) << sc * g[i].y(), sc * g[i].x();   // H01 + H10
      term.rows.block<1, 2>(2, 2 * i) << sa * g[i].x(), sa * g[i].y();   // H00 + H11
      vertex_unknowns(corner[i], term, 2 * i);
    }
    AddTerm(std::move(term));
  }

  // Position energies: s (u - t) with s = sqrt(k A_i) / A_M, as energy.position has them.
  const Eigen::VectorXd vertex_areas = BarycentricVertexAreas(mesh);
  auto add_position = [&](int v, double weight, const Eigen::Vector2d& target) {
    if (!(vertex_areas[v] > 0) || !(weight > 0)) return;
    const double s = std::sqrt(weight * vertex_areas[v]) / total_area;
    Term term;
    term.rows = s * Eigen::Matrix2d::Identity();
    term.offset = -s * target;
    vertex_unknowns(v, term, 0);
    AddTerm(std::move(term));
  };
  const double position_weight = w.position > 0 ? w.position : kModelPositionWeight;
  for (int v = 0; v < num_vertices; ++v) add_position(v, position_weight, Eigen::Vector2d::Zero());
  for (const SoftPin& pin : soft_pins) add_position(pin.vertex, pin.weight, pin.displacement);

  // Chains: distance from the line n(phi0 + dphi) . (x - c0) = dd, linearized in dphi at the
  // rest TLS line (n0, c0): n0 . (x0 + u - c0) + dphi t0 . (x0 - c0) - dd, t0 = dn/dphi.
  const double root_area = std::sqrt(total_area);
  for (size_t k = 0; k < chains.size(); ++k) {
    const std::vector<int>& chain = chains[k].vertices;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int v : chain) centroid += rest_.row(v).head<2>().transpose();
    centroid /= static_cast<double>(chain.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    double length = 0;
    for (size_t j = 0; j < chain.size(); ++j) {
      const Eigen::Vector2d d = rest_.row(chain[j]).head<2>().transpose() - centroid;
      scatter += d * d.transpose();
      if (j > 0) length += (rest_.row(chain[j]) - rest_.row(chain[j - 1])).head<2>().norm();
    }
    const double h = length / static_cast<double>(chain.size() - 1);
    if (!(h > 0)) continue;
    // The normal is the eigenvector of the smallest eigenvalue (total least squares).
    const Eigen::Vector2d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(0);
    const Eigen::Vector2d tangent(-normal.y(), normal.x());
    const double base_weight = 6.0 * std::min(chains[k].weight, kMaxModelLineWeight) * root_area / (h * h * h);
    for (int v : chain) {
      const Eigen::Vector2d d = rest_.row(v).head<2>().transpose() - centroid;
      const double s = std::sqrt(base_weight * VertexWeight(vertex_weights, v));
      // Local unknowns (u.x, u.y, dphi, dd).
      Term term;
      term.rows.resize(1, 4);
      term.rows << s * normal.x(), s * normal.y(), s * tangent.dot(d), -s;
      term.offset.resize(1);
      term.offset[0] = s * normal.dot(d);
      vertex_unknowns(v, term, 0);
      term.columns[2] = first_line_column + 2 * static_cast<int>(k);
      term.columns[3] = term.columns[2] + 1;
      term.held[2] = term.held[3] = 0;
      AddTerm(std::move(term));
    }
  }
}

double StraightLineModel::Energy(const Eigen::VectorXd& z) const {
  double energy = 0;
  for (const Term& term : terms_) {
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> local(term.rows.cols());
    for (int i = 0; i < term.rows.cols(); ++i) local[i] = term.columns[i] < 0 ? term.held[i] : z[term.columns[i]];
    energy += (term.rows * local + term.offset).squaredNorm();
  }
  return energy;
}

std::optional<Eigen::VectorXd> StraightLineModel::Minimize(int num_threads) const {
  // Normal equations A z = b with A = sum R^T R over the free unknowns (upper triangle) and
  // b = -sum R^T (offset + R_held held).
  const int n = num_unknowns_;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  // The terms of each column (CSR: term index and the column's place in the term), so that A
  // is summed column by column straight into CHOLMOD's compressed upper triangle. (Triplets
  // sorted and summed by Eigen, then copied, were a third of the start's time on the fisheye
  // case: 840k of them for 10k vertices.)
  std::vector<int> term_start(static_cast<size_t>(n) + 1, 0);
  for (const Term& term : terms_) {
    const int m = static_cast<int>(term.rows.cols());
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> constant = term.offset;
    for (int i = 0; i < m; ++i) {
      if (term.columns[i] < 0) constant += term.rows.col(i) * term.held[i];
    }
    for (int i = 0; i < m; ++i) {
      const int ci = term.columns[i];
      if (ci < 0) continue;
      rhs[ci] -= term.rows.col(i).dot(constant);
      ++term_start[static_cast<size_t>(ci) + 1];
    }
  }
  for (int c = 0; c < n; ++c) term_start[c + 1] += term_start[c];
  std::vector<std::pair<int, int>> column_terms(static_cast<size_t>(term_start[n]));
  {
    std::vector<int> fill(term_start.begin(), term_start.end() - 1);
    for (size_t t = 0; t < terms_.size(); ++t) {
      const Term& term = terms_[t];
      for (int i = 0; i < static_cast<int>(term.rows.cols()); ++i) {
        if (term.columns[i] >= 0) column_terms[fill[term.columns[i]]++] = {static_cast<int>(t), i};
      }
    }
  }
  std::vector<int> starts(static_cast<size_t>(n) + 1, 0), rows;
  std::vector<double> values;
  rows.reserve(8 * static_cast<size_t>(n));
  values.reserve(rows.capacity());
  std::vector<int> position(static_cast<size_t>(n), -1);  // of row r in the current column
  std::vector<std::pair<int, double>> column_entries;
  for (int j = 0; j < n; ++j) {
    column_entries.clear();
    auto add = [&](int row, double value) {
      int& at = position[row];
      if (at >= 0 && at < static_cast<int>(column_entries.size()) && column_entries[at].first == row) {
        column_entries[at].second += value;
      } else {
        at = static_cast<int>(column_entries.size());
        column_entries.emplace_back(row, value);
      }
    };
    add(j, 0.0);  // every diagonal entry is in the pattern, as CholmodNormalEquations requires
    for (int e = term_start[j]; e < term_start[j + 1]; ++e) {
      const Term& term = terms_[static_cast<size_t>(column_terms[e].first)];
      const int q = column_terms[e].second;
      for (int p = 0; p < static_cast<int>(term.rows.cols()); ++p) {
        const int ci = term.columns[p];
        if (ci < 0 || ci > j) continue;
        const double value = term.rows.col(p).dot(term.rows.col(q));
        if (value != 0.0) add(ci, value);
      }
    }
    std::sort(column_entries.begin(), column_entries.end());
    for (const auto& [row, value] : column_entries) {
      rows.push_back(row);
      values.push_back(value);
    }
    starts[static_cast<size_t>(j) + 1] = static_cast<int>(rows.size());
  }
  // Symmetric diagonal scaling, D^-1/2 A D^-1/2 y = D^-1/2 b with z = D^-1/2 y. The unknowns'
  // scales differ by twenty orders of magnitude: a line's angle and offset carry its whole
  // kink weight, while a rigid motion of the photo is held only by k_pos times a vertex's
  // share of the area. Unscaled, a fine mesh (34k vertices, curve edges of 5 px on the
  // fisheye case) put that soft mode below the rounding of the stiff entries, CHOLMOD found
  // the matrix indefinite, and the start was dropped (17 steps instead of 2). Scaled, its
  // stiffness relative to the conformal entries is about 1e-10, well within double precision.
  Eigen::VectorXd inverse_root(n);
  for (int i = 0; i < n; ++i) {
    const double d = values[static_cast<size_t>(starts[i + 1]) - 1];  // the diagonal: last in its column
    inverse_root[i] = d > 0 ? 1.0 / std::sqrt(d) : 1.0;
  }
  for (int column = 0; column < n; ++column) {
    for (int k = starts[column]; k < starts[column + 1]; ++k) {
      values[k] *= inverse_root[rows[k]] * inverse_root[column];
    }
  }
  rhs = rhs.cwiseProduct(inverse_root);
  // A single factorization of this pattern: no block starts, so CHOLMOD orders with AMD, whose
  // analysis took a third of METIS's on the fisheye case for the same factorization time
  // (BENCHMARKS.md, issue 5).
  internal::CholmodNormalEquations cholmod(std::max(1, num_threads));
  cholmod.SetPattern(n, starts, rows);
  Eigen::VectorXd z(n);
  const internal::CholmodNormalEquations::Result result = cholmod.Solve(values.data(), rhs.data(), z.data());
  // The scaled matrix has a unit diagonal. A shift of at most kMaxStartShift times it only
  // moves the modes softer than that, the rigid motions that k_pos alone holds, and moves them
  // towards the photo's position, where k_pos wants them anyway (the fine fisheye mesh needs
  // 1e-12). A larger shift solved another problem: its minimizer is no start.
  if (!result.ok || result.regularization > kMaxStartShift || !z.allFinite()) return std::nullopt;
  return Eigen::VectorXd(z.cwiseProduct(inverse_root));
}

Positions StraightLineModel::PositionsAt(const Eigen::VectorXd& z, double scale) const {
  Positions positions = rest_;
  for (Eigen::Index v = 0; v < positions.rows(); ++v) {
    const int c = column_[static_cast<size_t>(v)];
    if (c < 0) {
      positions.row(v).head<2>() += held_.row(v);
    } else {
      positions(v, 0) += scale * z[c];
      positions(v, 1) += scale * z[c + 1];
    }
  }
  return positions;
}

std::optional<Positions> StraightLineStart(const Mesh& mesh, const DeformationSetup& setup,
                                           const std::vector<StraightChain>& chains) {
  if (chains.empty() || !(setup.weights.conformal > 0)) return std::nullopt;
  const StraightLineModel model(mesh, setup, chains);
  const std::optional<Eigen::VectorXd> z = model.Minimize(setup.solver.num_threads);
  if (!z) return std::nullopt;
  const Positions& rest = mesh.positions();
  const FaceIndices& faces = mesh.faces();
  double scale = 1.0;
  for (int attempt = 0; attempt <= kMaxStartHalvings; ++attempt, scale *= 0.5) {
    const Positions start = model.PositionsAt(*z, scale);
    bool valid = start.allFinite();
    for (int f = 0; valid && f < faces.rows(); ++f) {
      const double before = SignedDoubleArea(rest, faces(f, 0), faces(f, 1), faces(f, 2));
      const double after = SignedDoubleArea(start, faces(f, 0), faces(f, 1), faces(f, 2));
      valid = before == 0 || after / before >= kMinStartAreaRatio;
    }
    if (valid) return start;
  }
  return std::nullopt;
}

}  // namespace formwork
