// SPDX-License-Identifier: MIT
// The limit surface of a subdivision cage with OpenSubdiv (Far::TopologyRefiner, PatchTable,
// PatchMap, PrimvarRefiner). OpenSubdiv stays inside this file.
#include "formwork/subdivision_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <tbb/parallel_for.h>

#include "formwork/error.h"

namespace formwork {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

const char* SubdivisionSchemeName(SubdivisionScheme scheme) {
  return scheme == SubdivisionScheme::kLoop ? "loop" : "catmull-clark";
}

namespace {

// A point for OpenSubdiv's primvar interpolation (the interface PrimvarRefiner and
// PatchTable::ComputeLocalPointValues expect).
struct Point3 {
  double x[3] = {0.0, 0.0, 0.0};
  void Clear(void* = nullptr) { x[0] = x[1] = x[2] = 0.0; }
  void AddWithWeight(const Point3& src, double weight) {
    for (int k = 0; k < 3; ++k) x[k] += weight * src.x[k];
  }
  Eigen::Vector3d vector() const { return {x[0], x[1], x[2]}; }
};

// The topology refiner for the cage (checked before: CheckSubdivisionCage).
std::unique_ptr<Far::TopologyRefiner> MakeRefiner(const SubdivisionCage& cage, SubdivisionScheme scheme) {
  std::vector<int> sizes, indices;
  for (const auto& face : cage.faces) {
    sizes.push_back(static_cast<int>(face.size()));
    indices.insert(indices.end(), face.begin(), face.end());
  }
  std::vector<int> crease_pairs;
  std::vector<float> crease_weights;
  for (const auto& crease : cage.creases) {
    crease_pairs.push_back(crease.a);
    crease_pairs.push_back(crease.b);
    crease_weights.push_back(static_cast<float>(crease.sharpness));
  }
  std::vector<int> corner_vertices;
  std::vector<float> corner_weights;
  for (const auto& corner : cage.corners) {
    corner_vertices.push_back(corner.vertex);
    corner_weights.push_back(static_cast<float>(corner.sharpness));
  }
  Far::TopologyDescriptor descriptor;
  descriptor.numVertices = static_cast<int>(cage.positions.rows());
  descriptor.numFaces = static_cast<int>(cage.faces.size());
  descriptor.numVertsPerFace = sizes.data();
  descriptor.vertIndicesPerFace = indices.data();
  descriptor.numCreases = static_cast<int>(cage.creases.size());
  descriptor.creaseVertexIndexPairs = crease_pairs.empty() ? nullptr : crease_pairs.data();
  descriptor.creaseWeights = crease_weights.empty() ? nullptr : crease_weights.data();
  descriptor.numCorners = static_cast<int>(cage.corners.size());
  descriptor.cornerVertexIndices = corner_vertices.empty() ? nullptr : corner_vertices.data();
  descriptor.cornerWeights = corner_weights.empty() ? nullptr : corner_weights.data();

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  const Sdc::SchemeType type = scheme == SubdivisionScheme::kLoop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(descriptor, Factory::Options(type, sdc)));
  if (!refiner) throw Error(cage.path, "OpenSubdiv could not build the topology of the cage");
  return refiner;
}

void CheckLevel(int level, const char* what) {
  if (level < 0 || level > 8) throw Error("subdivision surface", fmt::format("{} must be in [0, 8], got {}", what, level));
}

}  // namespace

void CheckSubdivisionCage(const SubdivisionCage& cage, SubdivisionScheme scheme) {
  const std::string& where = cage.path.empty() ? std::string("cage") : cage.path;
  const int num_vertices = static_cast<int>(cage.positions.rows());
  if (cage.faces.empty()) throw Error(where, "the cage has no faces");
  if (!cage.positions.allFinite()) throw Error(where, "the cage has a non-finite coordinate");
  std::vector<int> uses(num_vertices, 0);
  // Directed edge (a, b) -> the face using it; an undirected edge -> its faces.
  std::map<std::pair<int, int>, int> directed;
  std::map<std::pair<int, int>, std::vector<int>> undirected;
  for (size_t f = 0; f < cage.faces.size(); ++f) {
    const std::vector<int>& face = cage.faces[f];
    if (face.size() < 3) throw Error(where, fmt::format("face {} has {} vertices (at least 3 needed)", f, face.size()));
    if (scheme == SubdivisionScheme::kLoop && face.size() != 3) {
      throw Error(where, fmt::format("face {} has {} vertices: the loop scheme needs a triangle cage "
                                     "(use catmull-clark, or triangulate the cage)", f, face.size()));
    }
    for (size_t k = 0; k < face.size(); ++k) {
      const int a = face[k];
      if (a < 0 || a >= num_vertices) {
        throw Error(where, fmt::format("face {} references vertex {}, but the cage has {} vertices", f, a, num_vertices));
      }
    }
    std::set<int> distinct(face.begin(), face.end());
    if (distinct.size() != face.size()) throw Error(where, fmt::format("face {} repeats a vertex", f));
    for (size_t k = 0; k < face.size(); ++k) {
      const int a = face[k], b = face[(k + 1) % face.size()];
      ++uses[a];
      std::vector<int>& faces = undirected[{std::min(a, b), std::max(a, b)}];
      faces.push_back(static_cast<int>(f));
      if (faces.size() > 2) {
        throw Error(where, fmt::format("non-manifold cage: edge {}-{} is shared by {} faces ({}, {}, {}, ...)",
                                       std::min(a, b), std::max(a, b), faces.size(), faces[0], faces[1], faces[2]));
      }
      const auto [it, inserted] = directed.emplace(std::make_pair(a, b), static_cast<int>(f));
      if (!inserted) {
        throw Error(where, fmt::format("non-manifold cage: edge {}-{} is used in the same direction by faces {} and "
                                       "{} (duplicate faces or inconsistent orientation)", a, b, it->second, f));
      }
    }
  }
  for (int v = 0; v < num_vertices; ++v) {
    if (uses[v] == 0) throw Error(where, fmt::format("vertex {} is used by no face", v));
  }
  // A manifold vertex has one fan of faces: the faces around it, connected through the edges at
  // it, form one component. Union-find over (vertex, face) incidences joined by shared edges.
  std::map<std::pair<int, int>, std::pair<int, int>> parent;  // (vertex, face) -> parent
  std::function<std::pair<int, int>(std::pair<int, int>)> find = [&](std::pair<int, int> x) {
    auto it = parent.find(x);
    if (it == parent.end()) {
      parent[x] = x;
      return x;
    }
    if (it->second == x) return x;
    const auto root = find(it->second);
    parent[x] = root;
    return root;
  };
  for (const auto& [edge, faces] : undirected) {
    for (int f : faces) {
      find({edge.first, f});
      find({edge.second, f});
    }
    if (faces.size() == 2) {
      for (int end : {edge.first, edge.second}) {
        parent[find({end, faces[0]})] = find({end, faces[1]});
      }
    }
  }
  std::vector<std::set<std::pair<int, int>>> fans(num_vertices);
  for (const auto& [incidence, unused] : parent) fans[incidence.first].insert(find(incidence));
  for (int v = 0; v < num_vertices; ++v) {
    if (fans[v].size() > 1) {
      throw Error(where, fmt::format("non-manifold cage: the faces at vertex {} form {} separate fans", v, fans[v].size()));
    }
  }
  for (size_t k = 0; k < cage.creases.size(); ++k) {
    const auto& crease = cage.creases[k];
    if (undirected.count({std::min(crease.a, crease.b), std::max(crease.a, crease.b)}) == 0) {
      throw Error(where, fmt::format("crease {}: {}-{} is not an edge of the cage", k, crease.a, crease.b));
    }
    if (!(crease.sharpness >= 0) || !std::isfinite(crease.sharpness)) {
      throw Error(where, fmt::format("crease {}: sharpness must be finite and >= 0, got {}", k, crease.sharpness));
    }
  }
  for (size_t k = 0; k < cage.corners.size(); ++k) {
    const auto& corner = cage.corners[k];
    if (corner.vertex < 0 || corner.vertex >= num_vertices) {
      throw Error(where, fmt::format("corner {}: vertex {} is out of range (the cage has {} vertices)", k,
                                     corner.vertex, num_vertices));
    }
    if (!(corner.sharpness >= 0) || !std::isfinite(corner.sharpness)) {
      throw Error(where, fmt::format("corner {}: sharpness must be finite and >= 0, got {}", k, corner.sharpness));
    }
  }
}

struct SubdivisionSurface::Patches {
  std::unique_ptr<Far::PatchTable> table;
  std::unique_ptr<Far::PatchMap> map;
  std::vector<Point3> points;  // refined vertices of all levels, then the local points
  int num_ptex_faces = 0;
  std::vector<bool> subface;   // per ptex face: a corner of a non-quad face
};

SubdivisionSurface::SubdivisionSurface(SubdivisionCage cage, SubdivisionScheme scheme, Options options)
    : cage_(std::move(cage)), scheme_(scheme), options_(options), patches_(std::make_unique<Patches>()) {
  if (cage_.path.empty()) cage_.path = "cage";
  CheckSubdivisionCage(cage_, scheme_);
  if (options_.isolation_level < 1 || options_.isolation_level > 10) {
    throw Error(cage_.path, fmt::format("isolation level must be in [1, 10], got {}", options_.isolation_level));
  }
  std::unique_ptr<Far::TopologyRefiner> refiner = MakeRefiner(cage_, scheme_);
  Far::PatchTableFactory::Options patch_options(options_.isolation_level);
  patch_options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  patch_options.useInfSharpPatch = true;
  patch_options.generateVaryingTables = false;
  patch_options.SetPatchPrecision<double>();
  // Adaptive refinement with the same options the factory derives, as OpenSubdiv requires.
  refiner->RefineAdaptive(patch_options.GetRefineAdaptiveOptions());
  Patches& p = *patches_;
  p.table.reset(Far::PatchTableFactory::Create(*refiner, patch_options));
  if (!p.table) throw Error(cage_.path, "OpenSubdiv could not build the patch table");
  const int num_refined = refiner->GetNumVerticesTotal();
  p.points.resize(num_refined + p.table->GetNumLocalPoints());
  for (Eigen::Index v = 0; v < cage_.positions.rows(); ++v) {
    for (int k = 0; k < 3; ++k) p.points[v].x[k] = cage_.positions(v, k);
  }
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  Point3* source = p.points.data();
  for (int level = 1; level <= refiner->GetMaxLevel(); ++level) {
    Point3* destination = source + refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, source, destination);
    source = destination;
  }
  // The local points (Gregory end caps, sharp-corner patches) from their stencils. Not through
  // PatchTable::ComputeLocalPointValues: it always reads the float stencil table (an assertion
  // in debug builds, garbage points in release ones once the precision is double).
  if (const auto* stencils = p.table->GetLocalPointStencilTable<double>(); stencils && p.table->GetNumLocalPoints() > 0) {
    stencils->UpdateValues(p.points.data(), p.points.data() + num_refined);
  }
  p.map = std::make_unique<Far::PatchMap>(*p.table);
  const Far::PtexIndices ptex(*refiner);
  p.num_ptex_faces = ptex.GetNumFaces();
  // Which ptex faces are the corners of a non-quad Catmull-Clark face (one base face, several
  // ptex faces): they cover half of each of their two cage edges.
  p.subface.assign(p.num_ptex_faces, false);
  if (scheme_ == SubdivisionScheme::kCatmullClark) {
    for (size_t f = 0; f < cage_.faces.size(); ++f) {
      if (cage_.faces[f].size() == 4) continue;
      const int first = ptex.GetFaceId(static_cast<int>(f));
      for (size_t k = 0; k < cage_.faces[f].size(); ++k) p.subface[first + k] = true;
    }
  }
  diagonal_ = (cage_.positions.colwise().maxCoeff() - cage_.positions.colwise().minCoeff()).norm();
  tessellation_ = std::make_unique<LimitTessellation>(Tessellate(options_.tessellation_level));
}

SubdivisionSurface::~SubdivisionSurface() = default;

int SubdivisionSurface::num_ptex_faces() const { return patches_->num_ptex_faces; }

namespace {

// Nearest parameters in the domain: [0, 1]^2, or the triangle u, v >= 0, u + v <= 1.
Eigen::Vector2d ClampToDomain(Eigen::Vector2d x, bool triangular) {
  x = x.cwiseMax(0.0).cwiseMin(1.0);
  if (triangular && x.sum() > 1.0) {
    const double excess = 0.5 * (x.sum() - 1.0);
    x.array() -= excess;
    x = x.cwiseMax(0.0);
    if (x.sum() > 1.0) x /= x.sum();
  }
  return x;
}

}  // namespace

namespace {

// Position and first derivatives (and OpenSubdiv's second derivatives) at clamped parameters.
LimitEvaluation EvaluatePatch(const Far::PatchTable& table, const Far::PatchMap& map, const std::vector<Point3>& points,
                              bool subface, const std::string& where, int ptex_face, const Eigen::Vector2d& x) {
  const Far::PatchTable::PatchHandle* handle = map.FindPatch(ptex_face, x[0], x[1]);
  if (!handle) throw Error(where, fmt::format("no limit patch at ptex face {} ({}, {})", ptex_face, x[0], x[1]));
  double w[20], wu[20], wv[20], wuu[20], wuv[20], wvv[20];
  table.EvaluateBasis(*handle, x[0], x[1], w, wu, wv, wuu, wuv, wvv);
  const Far::ConstIndexArray vertices = table.GetPatchVertices(*handle);
  LimitEvaluation e;
  for (int k = 0; k < vertices.size(); ++k) {
    const Eigen::Vector3d c = points[vertices[k]].vector();
    e.position += w[k] * c;
    e.du += wu[k] * c;
    e.dv += wv[k] * c;
    e.duu += wuu[k] * c;
    e.duv += wuv[k] * c;
    e.dvv += wvv[k] * c;
  }
  if (subface) {
    // OpenSubdiv 3.5 scales the derivatives of patches under a non-quad face as if the ptex
    // face were one level finer: first derivatives twice, second ones four times the finite
    // differences (tests/subdivision measures it).
    e.du *= 0.5;
    e.dv *= 0.5;
    e.duu *= 0.25;
    e.duv *= 0.25;
    e.dvv *= 0.25;
  }
  return e;
}

}  // namespace

LimitEvaluation SubdivisionSurface::Evaluate(int ptex_face, double u, double v) const {
  const Patches& p = *patches_;
  if (ptex_face < 0 || ptex_face >= p.num_ptex_faces) {
    throw Error(cage_.path, fmt::format("ptex face {} is out of range (the limit surface has {})", ptex_face,
                                        p.num_ptex_faces));
  }
  const bool triangular = triangular_domain();
  const Eigen::Vector2d x = ClampToDomain({u, v}, triangular);
  LimitEvaluation e = EvaluatePatch(*p.table, *p.map, p.points, p.subface[ptex_face], cage_.path, ptex_face, x);
  if (triangular) {
    // OpenSubdiv 3.5's second-derivative weights of Loop patches have the wrong sign on some
    // patches (tests/subdivision): central differences of the exact first derivatives instead,
    // one-sided where the domain ends.
    const double h = 1e-6;
    auto first = [&](double a, double b) {
      return EvaluatePatch(*p.table, *p.map, p.points, false, cage_.path, ptex_face, ClampToDomain({a, b}, true));
    };
    const double u0 = x[0] - h < 0 ? x[0] : x[0] - h, u1 = x[0] + h + x[1] > 1 ? x[0] : x[0] + h;
    const double v0 = x[1] - h < 0 ? x[1] : x[1] - h, v1 = x[1] + h + x[0] > 1 ? x[1] : x[1] + h;
    if (u1 > u0 && v1 > v0) {
      const LimitEvaluation a = first(u0, x[1]), b = first(u1, x[1]), c = first(x[0], v0), d = first(x[0], v1);
      e.duu = (b.du - a.du) / (u1 - u0);
      e.duv = 0.5 * ((b.dv - a.dv) / (u1 - u0) + (d.du - c.du) / (v1 - v0));
      e.dvv = (d.dv - c.dv) / (v1 - v0);
    }
  }
  return e;
}

namespace {

Eigen::Vector3d UnitNormal(const SubdivisionSurface& surface, int face, const Eigen::Vector2d& x,
                           const LimitEvaluation& e) {
  Eigen::Vector3d n = e.du.cross(e.dv);
  if (n.norm() > 1e-12 * e.du.norm() * e.dv.norm() && n.norm() > 0) return n.normalized();
  // A degenerate parametrization (a corner of a ptex face at an extraordinary vertex may have
  // parallel or vanishing partials): the normal of a point a little inside the face, which is
  // the limit normal up to the offset.
  const Eigen::Vector2d centre = surface.triangular_domain() ? Eigen::Vector2d(1.0 / 3, 1.0 / 3) : Eigen::Vector2d(0.5, 0.5);
  for (double t : {1e-6, 1e-4, 1e-2}) {
    const Eigen::Vector2d y = x + t * (centre - x);
    const LimitEvaluation f = surface.Evaluate(face, y[0], y[1]);
    n = f.du.cross(f.dv);
    if (n.norm() > 0) return n.normalized();
  }
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

LimitFoot SubdivisionSurface::ClosestOnFace(const Eigen::Vector3d& query, int ptex_face, double u0, double v0) const {
  const bool triangular = triangular_domain();
  Eigen::Vector2d x = ClampToDomain({u0, v0}, triangular);
  LimitEvaluation e = Evaluate(ptex_face, x[0], x[1]);
  Eigen::Vector3d r = e.position - query;
  double energy = 0.5 * r.squaredNorm();
  const double stop = options_.tolerance * std::max(diagonal_, 1e-300);
  int iteration = 0;
  for (; iteration < options_.max_newton_iterations; ++iteration) {
    const Eigen::Vector2d g(e.du.dot(r), e.dv.dot(r));
    Eigen::Matrix2d gauss_newton;
    gauss_newton << e.du.dot(e.du), e.du.dot(e.dv), e.du.dot(e.dv), e.dv.dot(e.dv);
    Eigen::Matrix2d hessian = gauss_newton;
    hessian(0, 0) += r.dot(e.duu);
    hessian(0, 1) += r.dot(e.duv);
    hessian(1, 0) += r.dot(e.duv);
    hessian(1, 1) += r.dot(e.dvv);
    // Free directions: a coordinate at a bound whose descent direction (-g) leaves the domain
    // is held; on the diagonal u + v = 1 of a triangle, only the direction along it stays.
    std::vector<Eigen::Vector2d> constraints;  // outward normals of the active bounds
    const double eps = 1e-15;
    if (x[0] <= eps && g[0] > 0) constraints.emplace_back(-1.0, 0.0);
    if (x[1] <= eps && g[1] > 0) constraints.emplace_back(0.0, -1.0);
    if (!triangular && x[0] >= 1 - eps && g[0] < 0) constraints.emplace_back(1.0, 0.0);
    if (!triangular && x[1] >= 1 - eps && g[1] < 0) constraints.emplace_back(0.0, 1.0);
    if (triangular && x.sum() >= 1 - eps && g.sum() < 0) constraints.emplace_back(1.0, 1.0);
    Eigen::MatrixXd basis;
    if (constraints.empty()) {
      basis = Eigen::Matrix2d::Identity();
    } else if (constraints.size() == 1) {
      const Eigen::Vector2d n = constraints[0].normalized();
      basis = Eigen::Vector2d(-n[1], n[0]);
    } else {
      break;  // a corner where every descent direction leaves the domain: a constrained minimum
    }
    const Eigen::VectorXd reduced_g = basis.transpose() * g;
    if (reduced_g.norm() * 1.0 <= 1e-300) break;
    Eigen::MatrixXd reduced_h = basis.transpose() * hessian * basis;
    Eigen::LLT<Eigen::MatrixXd> llt(reduced_h);
    if (llt.info() != Eigen::Success) {
      // Away from a local minimum (or at a saddle of the distance): Gauss-Newton, which is
      // positive definite wherever the parametrization is regular.
      reduced_h = basis.transpose() * gauss_newton * basis;
      reduced_h.diagonal().array() += 1e-12 * reduced_h.diagonal().array().abs().maxCoeff() + 1e-300;
      llt.compute(reduced_h);
      if (llt.info() != Eigen::Success) break;
    }
    const Eigen::Vector2d step = -(basis * llt.solve(reduced_g));
    // Backtracking: the distance must not grow.
    bool accepted = false;
    double t = 1.0;
    Eigen::Vector2d next;
    LimitEvaluation next_e;
    for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
      next = ClampToDomain(x + t * step, triangular);
      next_e = Evaluate(ptex_face, next[0], next[1]);
      const double next_energy = 0.5 * (next_e.position - query).squaredNorm();
      if (next_energy <= energy) {
        accepted = true;
        energy = next_energy;
        break;
      }
    }
    if (!accepted) break;
    const Eigen::Vector2d moved = next - x;
    x = next;
    e = next_e;
    r = e.position - query;
    if (std::abs(moved[0]) * e.du.norm() + std::abs(moved[1]) * e.dv.norm() <= stop) {
      ++iteration;
      break;
    }
  }
  LimitFoot foot;
  foot.ptex_face = ptex_face;
  foot.u = x[0];
  foot.v = x[1];
  foot.point = e.position;
  foot.normal = UnitNormal(*this, ptex_face, x, e);
  foot.distance = r.norm();
  foot.iterations = iteration;
  return foot;
}

LimitTessellation SubdivisionSurface::Tessellate(int level) const {
  if (level < 1 || level > 8) throw Error(cage_.path, fmt::format("the tessellation level must be in [1, 8], got {}", level));
  const bool triangular = triangular_domain();
  // One grid of parameters and triangles per face kind: 2^level intervals per side for a quad or
  // a Loop triangle, 2^(level - 1) for a corner of a non-quad face (it spans half a cage edge),
  // so grids of neighbouring faces meet point to point.
  struct Grid {
    std::vector<Eigen::Vector2d> points;
    std::vector<std::array<int, 3>> cells;
  };
  auto make_grid = [triangular](int n) {
    Grid g;
    if (triangular) {
      std::vector<std::vector<int>> index(n + 1, std::vector<int>(n + 1, -1));
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          index[i][j] = static_cast<int>(g.points.size());
          g.points.emplace_back(double(i) / n, double(j) / n);
        }
      }
      for (int i = 0; i < n; ++i) {
        for (int j = 0; i + j < n; ++j) {
          g.cells.push_back({index[i][j], index[i + 1][j], index[i][j + 1]});
          if (i + j + 1 < n) g.cells.push_back({index[i + 1][j], index[i + 1][j + 1], index[i][j + 1]});
        }
      }
    } else {
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) g.points.emplace_back(double(i) / n, double(j) / n);
      }
      auto at = [n](int i, int j) { return i * (n + 1) + j; };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          g.cells.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          g.cells.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
      }
    }
    return g;
  };
  const Grid full = make_grid(1 << level), half = make_grid(1 << (level - 1));
  const Patches& p = *patches_;
  const int faces = num_ptex_faces();
  std::vector<Eigen::Index> point_start(faces + 1, 0), triangle_start(faces + 1, 0);
  for (int f = 0; f < faces; ++f) {
    const Grid& g = p.subface[f] ? half : full;
    point_start[f + 1] = point_start[f] + static_cast<Eigen::Index>(g.points.size());
    triangle_start[f + 1] = triangle_start[f] + static_cast<Eigen::Index>(g.cells.size());
  }
  const Eigen::Index num_points = point_start[faces];
  const Eigen::Index num_triangles = triangle_start[faces];
  Eigen::MatrixX3d points(num_points, 3);
  LimitTessellation t;
  t.triangle_faces.resize(num_triangles);
  t.triangle_parameters.resize(num_triangles, 6);
  std::vector<double> deviation(faces, 0.0);
  tbb::parallel_for(0, faces, [&](int f) {
    const Grid& g = p.subface[f] ? half : full;
    const Eigen::Index base = point_start[f];
    for (size_t k = 0; k < g.points.size(); ++k) {
      points.row(base + k) = Evaluate(f, g.points[k][0], g.points[k][1]).position.transpose();
    }
    for (size_t c = 0; c < g.cells.size(); ++c) {
      const auto& cell = g.cells[c];
      const Eigen::Index triangle = triangle_start[f] + static_cast<Eigen::Index>(c);
      t.triangle_faces[triangle] = f;
      for (int k = 0; k < 3; ++k) t.triangle_parameters.block<1, 2>(triangle, 2 * k) = g.points[cell[k]].transpose();
      // The planar triangle against the limit at its centroid and edge midpoints.
      for (const Eigen::Vector3d& b : {Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3), Eigen::Vector3d(0.5, 0.5, 0),
                                       Eigen::Vector3d(0, 0.5, 0.5), Eigen::Vector3d(0.5, 0, 0.5)}) {
        Eigen::Vector2d uv = Eigen::Vector2d::Zero();
        Eigen::Vector3d planar = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) {
          uv += b[k] * g.points[cell[k]];
          planar += b[k] * points.row(base + cell[k]).transpose();
        }
        deviation[f] = std::max(deviation[f], (Evaluate(f, uv[0], uv[1]).position - planar).norm());
      }
    }
  });
  t.max_deviation = *std::max_element(deviation.begin(), deviation.end());

  // Weld the grid points that several ptex faces share. They are the same limit point evaluated
  // on different patches, equal up to rounding, while distinct grid points are a grid spacing
  // apart: points within `weld` of each other are one vertex. Cells of size `weld` and a look at
  // the 27 cells around each point find every such pair.
  const double weld = 1e-9 * std::max(diagonal_, 1e-300);
  using Cell = std::array<long long, 3>;
  struct CellHash {
    size_t operator()(const Cell& c) const {
      return std::hash<long long>()(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
    }
  };
  std::unordered_map<Cell, std::vector<int>, CellHash> cells_of_vertices;
  std::vector<int> vertex_of_point(num_points, -1);
  std::vector<Eigen::Vector3d> vertices;
  for (Eigen::Index q = 0; q < num_points; ++q) {
    const Eigen::Vector3d x = points.row(q).transpose();
    const Cell cell = {static_cast<long long>(std::floor(x[0] / weld)), static_cast<long long>(std::floor(x[1] / weld)),
                       static_cast<long long>(std::floor(x[2] / weld))};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = cells_of_vertices.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == cells_of_vertices.end()) continue;
          for (int v : it->second) {
            if ((vertices[v] - x).norm() <= weld) {
              found = v;
              break;
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(vertices.size());
      vertices.push_back(x);
      cells_of_vertices[cell].push_back(found);
    }
    vertex_of_point[q] = found;
  }
  Positions positions(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t v = 0; v < vertices.size(); ++v) positions.row(v) = vertices[v].transpose();
  FaceIndices triangles(num_triangles, 3);
  for (int f = 0; f < faces; ++f) {
    const Grid& g = p.subface[f] ? half : full;
    for (size_t c = 0; c < g.cells.size(); ++c) {
      for (int k = 0; k < 3; ++k) {
        triangles(triangle_start[f] + static_cast<Eigen::Index>(c), k) = vertex_of_point[point_start[f] + g.cells[c][k]];
      }
    }
  }
  t.mesh = Mesh::FromArrays(positions, triangles, fmt::format("{}: limit surface tessellation", cage_.path));
  return t;
}

PolygonLayout SubdivisionSurface::RefinedCage(int level) const {
  CheckLevel(level, "the refinement level");
  std::unique_ptr<Far::TopologyRefiner> refiner = MakeRefiner(cage_, scheme_);
  // Limit positions need the full topology of the last level (DEPENDENCIES.md), and at least one
  // refinement: the limit masks of the cage itself are not exact next to non-quad faces, so
  // level 0 takes the limit positions of the cage vertices' children at level 1.
  const int refined = std::max(level, 1);
  Far::TopologyRefiner::UniformOptions uniform(refined);
  uniform.fullTopologyInLastLevel = true;
  refiner->RefineUniform(uniform);
  std::vector<Point3> points(refiner->GetNumVerticesTotal());
  for (Eigen::Index v = 0; v < cage_.positions.rows(); ++v) {
    for (int k = 0; k < 3; ++k) points[v].x[k] = cage_.positions(v, k);
  }
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  Point3* source = points.data();
  for (int l = 1; l <= refined; ++l) {
    Point3* destination = source + refiner->GetLevel(l - 1).GetNumVertices();
    primvar.Interpolate(l, source, destination);
    source = destination;
  }
  const Far::TopologyLevel& last = refiner->GetLevel(refined);
  std::vector<Point3> limit(last.GetNumVertices());
  Point3* limit_points = limit.data();
  primvar.Limit(source, limit_points);
  PolygonLayout layout;
  layout.path = fmt::format("{} refined {} times", cage_.path, level);
  if (level == 0) {
    const Far::TopologyLevel& base = refiner->GetLevel(0);
    layout.positions.resize(base.GetNumVertices(), 3);
    for (int v = 0; v < base.GetNumVertices(); ++v) {
      layout.positions.row(v) = limit[base.GetVertexChildVertex(v)].vector().transpose();
    }
    layout.faces = cage_.faces;
  } else {
    layout.positions.resize(last.GetNumVertices(), 3);
    for (int v = 0; v < last.GetNumVertices(); ++v) layout.positions.row(v) = limit[v].vector().transpose();
    layout.faces.resize(last.GetNumFaces());
    for (int f = 0; f < last.GetNumFaces(); ++f) {
      const Far::ConstIndexArray corners = last.GetFaceVertices(f);
      layout.faces[f].assign(corners.begin(), corners.end());
    }
  }
  layout.face_lines.assign(layout.faces.size(), 0);
  return layout;
}

}  // namespace formwork
