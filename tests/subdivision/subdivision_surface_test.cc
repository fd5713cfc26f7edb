// SPDX-License-Identifier: MIT
// The limit surface of subdivision cages (subdivision_surface.h) and closest points on it
// (reference_surface.h): points sampled on the limit surface by OpenSubdiv's limit stencils (a
// different route through OpenSubdiv than the engine's patch evaluation) are found at distance
// ~0 while the cage is far from them; derivatives against finite differences; the global
// closest point against brute force; the cage checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "formwork/error.h"
#include "formwork/reference_surface.h"
#include "formwork/subdivision_surface.h"

namespace formwork {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// A roof-like Catmull-Clark cage over 5 x 4 cells (20 m x 16 m), heights from a saddle and a
// bump, with one cell replaced by a triangle and a pentagon pair: extraordinary vertices inside,
// a boundary with corners.
SubdivisionCage RoofCage() {
  SubdivisionCage cage;
  cage.path = "roof cage";
  const int nx = 5, ny = 4;
  std::vector<Eigen::Vector3d> points;
  auto height = [](double x, double y) {
    return 3.0 + 0.02 * (x * x - y * y) + 2.0 * std::exp(-((x - 3) * (x - 3) + (y + 1) * (y + 1)) / 20.0);
  };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = -10.0 + 4.0 * i, y = -8.0 + 4.0 * j;
      points.emplace_back(x, y, height(x, y));
    }
  }
  auto at = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (i == 2 && j == 1) continue;  // replaced below
      cage.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  // The cell (2, 1) split by a new vertex on its bottom edge's midpoint into a triangle and a
  // pentagon: valence-3 and valence-5-like vertices, an n-gon with 5 ptex faces.
  const int mid = static_cast<int>(points.size());
  points.emplace_back(0.5 * (points[at(2, 1)] + points[at(3, 1)]) + Eigen::Vector3d(0.3, 0.8, 0.2));
  // The neighbour below (2, 0) shares the edge at(2,1)-at(3,1): split it there too (a pentagon).
  for (auto& face : cage.faces) {
    if (face == std::vector<int>{at(2, 0), at(3, 0), at(3, 1), at(2, 1)}) face = {at(2, 0), at(3, 0), at(3, 1), mid, at(2, 1)};
  }
  cage.faces.push_back({at(2, 1), mid, at(2, 2)});
  cage.faces.push_back({mid, at(3, 1), at(3, 2), at(2, 2)});
  cage.positions.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) cage.positions.row(v) = points[v].transpose();
  return cage;
}

// A triangle cage for Loop: a 4 x 4 grid of cells, each split along a diagonal, on a dome.
SubdivisionCage TriangleCage() {
  SubdivisionCage cage;
  cage.path = "triangle cage";
  const int n = 4;
  cage.positions.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = i - 2.0, y = j - 2.0;
      cage.positions.row(j * (n + 1) + i) << x, y, 1.5 - 0.2 * (x * x + y * y);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      cage.faces.push_back({a, b, c});
      cage.faces.push_back({a, c, d});
    }
  }
  return cage;
}

// Limit points and first derivatives at random ptex parameters, by OpenSubdiv's limit stencil
// table on a refiner of its own (not the engine's patch table and local points).
struct Samples {
  std::vector<int> faces;
  std::vector<double> u, v;
  std::vector<Eigen::Vector3d> points, du, dv;
};

Samples LimitStencilSamples(const SubdivisionCage& cage, SubdivisionScheme scheme, int ptex_faces, int count,
                            unsigned seed) {
  std::vector<int> sizes, indices;
  for (const auto& face : cage.faces) {
    sizes.push_back(static_cast<int>(face.size()));
    indices.insert(indices.end(), face.begin(), face.end());
  }
  std::vector<int> crease_pairs;
  std::vector<float> crease_weights;
  for (const auto& crease : cage.creases) {
    crease_pairs.insert(crease_pairs.end(), {crease.a, crease.b});
    crease_weights.push_back(static_cast<float>(crease.sharpness));
  }
  Far::TopologyDescriptor descriptor;
  descriptor.numVertices = static_cast<int>(cage.positions.rows());
  descriptor.numFaces = static_cast<int>(cage.faces.size());
  descriptor.numVertsPerFace = sizes.data();
  descriptor.vertIndicesPerFace = indices.data();
  descriptor.numCreases = static_cast<int>(cage.creases.size());
  descriptor.creaseVertexIndexPairs = crease_pairs.data();
  descriptor.creaseWeights = crease_weights.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(
      descriptor, Factory::Options(scheme == SubdivisionScheme::kLoop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, sdc)));
  Far::TopologyRefiner::AdaptiveOptions adaptive(6);
  adaptive.useInfSharpPatch = true;
  refiner->RefineAdaptive(adaptive);

  Samples s;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> face(0, ptex_faces - 1);
  std::vector<std::vector<double>> us(ptex_faces), vs(ptex_faces);
  for (int k = 0; k < count; ++k) {
    const int f = face(random);
    double u = unit(random), v = unit(random);
    if (scheme == SubdivisionScheme::kLoop && u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    us[f].push_back(u);
    vs[f].push_back(v);
  }
  using StencilFactory = Far::LimitStencilTableFactoryReal<double>;
  StencilFactory::LocationArrayVec locations;
  for (int f = 0; f < ptex_faces; ++f) {
    if (us[f].empty()) continue;
    StencilFactory::LocationArray location;
    location.ptexIdx = f;
    location.numLocations = static_cast<int>(us[f].size());
    location.s = us[f].data();
    location.t = vs[f].data();
    locations.push_back(location);
    for (size_t k = 0; k < us[f].size(); ++k) {
      s.faces.push_back(f);
      s.u.push_back(us[f][k]);
      s.v.push_back(vs[f][k]);
    }
  }
  std::unique_ptr<const Far::LimitStencilTableReal<double>> table(StencilFactory::Create(*refiner, locations));
  EXPECT_EQ(table->GetNumStencils(), static_cast<int>(s.faces.size()));
  for (int k = 0; k < table->GetNumStencils(); ++k) {
    const auto stencil = table->GetLimitStencil(k);
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), du = p, dv = p;
    for (int j = 0; j < stencil.GetSize(); ++j) {
      const Eigen::Vector3d c = cage.positions.row(stencil.GetVertexIndices()[j]).transpose();
      p += stencil.GetWeights()[j] * c;
      du += stencil.GetDuWeights()[j] * c;
      dv += stencil.GetDvWeights()[j] * c;
    }
    s.points.push_back(p);
    s.du.push_back(du);
    s.dv.push_back(dv);
  }
  return s;
}

Mesh TriangulatedCage(const SubdivisionCage& cage) {
  std::vector<Eigen::Vector3i> triangles;
  for (const auto& face : cage.faces) {
    for (size_t k = 1; k + 1 < face.size(); ++k) triangles.emplace_back(face[0], face[k], face[k + 1]);
  }
  FaceIndices faces(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t k = 0; k < triangles.size(); ++k) faces.row(k) = triangles[k].transpose();
  return Mesh::FromArrays(cage.positions, faces, "cage");
}

// Limit samples are at distance ~0 of F (relative to the size), far from the cage, and the
// foot is the sample itself; offsets along the limit normal come back as the offset.
void CheckClosestOnLimit(const SubdivisionCage& cage, SubdivisionScheme scheme, const char* name, bool offsets = true) {
  auto surface = std::make_shared<const SubdivisionSurface>(cage, scheme);
  const ReferenceSurface reference(surface);
  const ReferenceSurface cage_mesh(TriangulatedCage(cage));
  const Samples samples = LimitStencilSamples(cage, scheme, surface->num_ptex_faces(), 300, 7);
  const double size = surface->diagonal();
  double max_limit = 0, max_foot = 0, max_cage = 0, mean_cage = 0, max_tessellation = 0, max_offset_error = 0;
  double max_normal_error = 0;
  for (size_t k = 0; k < samples.points.size(); ++k) {
    const Eigen::Vector3d p = samples.points[k];
    const SurfaceFoot foot = reference.Closest(p);
    max_limit = std::max(max_limit, foot.distance);
    max_foot = std::max(max_foot, (foot.point - p).norm());
    const double to_cage = cage_mesh.Closest(p).distance;
    max_cage = std::max(max_cage, to_cage);
    mean_cage += to_cage / samples.points.size();
    // The distance to the tessellation alone (the AABB start, before Newton).
    const Eigen::Vector3d n = samples.du[k].cross(samples.dv[k]).normalized();
    max_normal_error = std::max(max_normal_error, (foot.normal - n).norm());
    // (Near a sharp crease an offset point may be closer to the other side: no offsets there.)
    for (double offset : {-0.01 * size, 0.01 * size}) {
      if (!offsets) break;
      const SurfaceFoot off = reference.Closest(p + offset * n);
      max_offset_error = std::max({max_offset_error, std::abs(off.distance - std::abs(offset)), (off.point - p).norm()});
    }
  }
  {
    const ReferenceSurface tessellation(surface->tessellation().mesh);
    for (const Eigen::Vector3d& p : samples.points) max_tessellation = std::max(max_tessellation, tessellation.Closest(p).distance);
  }
  std::printf("%s: %zu limit samples, size %.4g m: distance to F max %.3g (%.3g of the size), foot to sample max "
              "%.3g; to the tessellation max %.3g (its estimated deviation %.3g); to the cage max %.4g mean %.4g; "
              "normal error max %.3g; +-1%% offsets: distance/foot error max %.3g\n",
              name, samples.points.size(), size, max_limit, max_limit / size, max_foot, max_tessellation,
              surface->tessellation().max_deviation, max_cage, mean_cage, max_normal_error, max_offset_error);
  EXPECT_LT(max_limit, 1e-6 * size);
  EXPECT_LT(max_foot, 1e-6 * size);
  EXPECT_GT(max_cage, 1e-3 * size);           // the cage is not the surface
  EXPECT_GT(max_cage, 1e4 * max_limit);
  EXPECT_GT(max_tessellation, 100 * max_limit);  // Newton, not the AABB start, gives the foot
  EXPECT_LT(max_normal_error, 1e-6);
  EXPECT_LT(max_offset_error, 1e-6 * size);
}

TEST(SubdivisionSurface, CatmullClarkClosestPointsAreOnTheLimitSurface) {
  CheckClosestOnLimit(RoofCage(), SubdivisionScheme::kCatmullClark, "catmull-clark");
}

TEST(SubdivisionSurface, LoopClosestPointsAreOnTheLimitSurface) {
  CheckClosestOnLimit(TriangleCage(), SubdivisionScheme::kLoop, "loop");
}

TEST(SubdivisionSurface, CreasedCageClosestPointsAreOnTheLimitSurface) {
  SubdivisionCage cage = RoofCage();
  // An infinitely sharp ridge along the row j = 2 and a semi-sharp edge.
  for (int i = 0; i < 5; ++i) cage.creases.push_back({2 * 6 + i, 2 * 6 + i + 1, 10.0});
  cage.creases.push_back({1, 7, 1.5});
  CheckClosestOnLimit(cage, SubdivisionScheme::kCatmullClark, "catmull-clark with creases", false);
  // The sharp crease is honoured: the surface differs from the smooth one.
  const SubdivisionSurface smooth(RoofCage(), SubdivisionScheme::kCatmullClark);
  const SubdivisionSurface creased(cage, SubdivisionScheme::kCatmullClark);
  double differ = 0;
  for (int f = 0; f < smooth.num_ptex_faces(); ++f) {
    differ = std::max(differ, (smooth.Evaluate(f, 0.0, 0.0).position - creased.Evaluate(f, 0.0, 0.0).position).norm());
  }
  std::printf("creases move the limit surface by up to %.4g m\n", differ);
  EXPECT_GT(differ, 1e-3);
}

TEST(SubdivisionSurface, EvaluationMatchesLimitStencilsAndFiniteDifferences) {
  for (SubdivisionScheme scheme : {SubdivisionScheme::kCatmullClark, SubdivisionScheme::kLoop}) {
    const SubdivisionCage cage = scheme == SubdivisionScheme::kLoop ? TriangleCage() : RoofCage();
    const SubdivisionSurface surface(cage, scheme);
    const Samples samples = LimitStencilSamples(cage, scheme, surface.num_ptex_faces(), 200, 11);
    double position = 0, first = 0, fd_first = 0, fd_second = 0, scale = 0;
    int stencils_doubled = 0;
    const double h = 1e-5;
    for (size_t k = 0; k < samples.points.size(); ++k) {
      // Keep the central differences inside the domain.
      const double u = std::clamp(samples.u[k], 2 * h, 1 - 4 * h), v = std::clamp(samples.v[k], 2 * h, 1 - 4 * h);
      const int f = samples.faces[k];
      const LimitEvaluation at_sample = surface.Evaluate(f, samples.u[k], samples.v[k]);
      position = std::max(position, (at_sample.position - samples.points[k]).norm());
      // The limit stencils carry OpenSubdiv 3.5's derivative scale under non-quad faces (twice
      // the true derivative, see SubdivisionSurface::Evaluate): either agreement or exactly that.
      const double agree = std::max((at_sample.du - samples.du[k]).norm(), (at_sample.dv - samples.dv[k]).norm());
      const double doubled = std::max((2 * at_sample.du - samples.du[k]).norm(), (2 * at_sample.dv - samples.dv[k]).norm());
      if (doubled < agree) ++stencils_doubled;
      first = std::max(first, std::min(agree, doubled));
      const LimitEvaluation e = surface.Evaluate(f, u, v);
      const LimitEvaluation up = surface.Evaluate(f, u + h, v), um = surface.Evaluate(f, u - h, v);
      const LimitEvaluation vp = surface.Evaluate(f, u, v + h), vm = surface.Evaluate(f, u, v - h);
      scale = std::max({scale, e.du.norm(), e.dv.norm()});
      fd_first = std::max({fd_first, ((up.position - um.position) / (2 * h) - e.du).norm(),
                           ((vp.position - vm.position) / (2 * h) - e.dv).norm()});
      fd_second = std::max({fd_second, ((up.du - um.du) / (2 * h) - e.duu).norm(),
                            ((vp.du - vm.du) / (2 * h) - e.duv).norm(), ((up.dv - um.dv) / (2 * h) - e.duv).norm(),
                            ((vp.dv - vm.dv) / (2 * h) - e.dvv).norm()});
    }
    std::printf("%s: patch evaluation vs limit stencils: position %.3g m, du/dv %.3g (%d of %zu stencils at twice "
                "the derivative, under non-quad faces); finite differences (h = %g): first %.3g, second %.3g (|dS| up "
                "to %.3g)\n",
                SubdivisionSchemeName(scheme), position, first, stencils_doubled, samples.points.size(), h, fd_first,
                fd_second, scale);
    EXPECT_LT(position, 1e-9 * surface.diagonal());
    EXPECT_LT(first, 1e-9 * scale);
    EXPECT_LT(fd_first, 1e-6 * scale);
    EXPECT_LT(fd_second, 1e-4 * scale);
  }
}

TEST(SubdivisionSurface, ClosestPointIsGlobalAgainstBruteForce) {
  auto surface = std::make_shared<const SubdivisionSurface>(RoofCage(), SubdivisionScheme::kCatmullClark);
  const ReferenceSurface reference(surface);
  // Brute force: the nearest of a dense tessellation's points (level 6: 64 x 64 per ptex face).
  const LimitTessellation dense = surface->Tessellate(6);
  const Positions points = dense.mesh.positions();
  std::mt19937 random(3);
  std::uniform_real_distribution<double> x(-11.0, 11.0), y(-9.0, 9.0), z(-1.0, 8.0);
  int worse = 0;
  double max_gain = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d q(x(random), y(random), z(random));
    const SurfaceFoot foot = reference.Closest(q);
    const double brute = (points.rowwise() - q.transpose()).rowwise().norm().minCoeff();
    if (foot.distance > brute + 1e-9) ++worse;
    max_gain = std::max(max_gain, brute - foot.distance);
    // The foot lies on the surface at its reported parameters.
    EXPECT_LT((surface->Evaluate(foot.ptex_face, foot.u, foot.v).position - foot.point).norm(), 1e-12 * surface->diagonal());
  }
  std::printf("200 queries up to 5 m off F: Newton foot beats the level-6 point cloud by up to %.3g m, never worse "
              "(worse: %d)\n", max_gain, worse);
  EXPECT_EQ(worse, 0);
}

TEST(SubdivisionSurface, RefinedCageVerticesLieOnTheLimitSurface) {
  auto surface = std::make_shared<const SubdivisionSurface>(RoofCage(), SubdivisionScheme::kCatmullClark);
  const ReferenceSurface reference(surface);
  const int cage_sides = [&] {
    int sides = 0;
    for (const auto& face : surface->cage().faces) sides += static_cast<int>(face.size());
    return sides;
  }();
  for (int level : {0, 1, 2, 3}) {
    const PolygonLayout layout = surface->RefinedCage(level);
    double worst = 0;
    for (Eigen::Index v = 0; v < layout.positions.rows(); ++v) {
      worst = std::max(worst, reference.Closest(layout.positions.row(v).transpose()).distance);
    }
    // Catmull-Clark: an n-gon gives n quads at level 1, and each quad 4 per level after.
    const size_t expected = level == 0 ? surface->cage().faces.size() : cage_sides * (size_t(1) << (2 * (level - 1)));
    std::printf("level %d: %zu faces, %lld vertices, max distance of a vertex to F %.3g m\n", level, layout.faces.size(),
                static_cast<long long>(layout.positions.rows()), worst);
    EXPECT_EQ(layout.faces.size(), expected);
    EXPECT_LT(worst, 1e-9 * surface->diagonal());
  }
}

TEST(SubdivisionSurface, TessellationIsOneConnectedMesh) {
  const SubdivisionSurface surface(RoofCage(), SubdivisionScheme::kCatmullClark);
  const LimitTessellation& t = surface.tessellation();
  // Welded: V - E + F = 1 for a disk (the roof has no hole); unwelded ptex grids would give one
  // component per ptex face.
  const int euler = t.mesh.num_vertices() - t.mesh.num_edges() + t.mesh.num_faces();
  std::printf("tessellation: %d vertices, %d triangles, %d ptex faces, Euler characteristic %d, deviation %.3g m\n",
              t.mesh.num_vertices(), t.mesh.num_faces(), surface.num_ptex_faces(), euler, t.max_deviation);
  EXPECT_EQ(euler, 1);
  EXPECT_EQ(t.mesh.num_faces(), static_cast<int>(t.triangle_faces.size()));
  EXPECT_GT(t.max_deviation, 0.0);
  EXPECT_LT(t.max_deviation, 0.1);
}

std::string CageError(SubdivisionCage cage, SubdivisionScheme scheme) {
  try {
    CheckSubdivisionCage(cage, scheme);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

SubdivisionCage Quads(std::vector<std::vector<int>> faces, int num_vertices) {
  SubdivisionCage cage;
  cage.path = "bad.obj";
  cage.positions = Eigen::MatrixX3d::Random(num_vertices, 3);
  cage.faces = std::move(faces);
  return cage;
}

TEST(SubdivisionSurface, CageChecksNameTheProblem) {
  const auto cc = SubdivisionScheme::kCatmullClark;
  // Three quads on the edge 0-1.
  EXPECT_NE(CageError(Quads({{0, 1, 2, 3}, {0, 1, 4, 5}}, 6), cc).find("edge 0-1 is used in the same direction"),
            std::string::npos);
  EXPECT_NE(CageError(Quads({{0, 1, 2, 3}, {1, 0, 4, 5}, {7, 6, 1, 0}}, 8), cc).find("edge 0-1 is shared by 3 faces"),
            std::string::npos);
  // Two quads touching at vertex 0 only.
  EXPECT_NE(CageError(Quads({{0, 1, 2, 3}, {0, 4, 5, 6}}, 7), cc).find("vertex 0 form 2 separate fans"), std::string::npos);
  EXPECT_NE(CageError(Quads({{0, 1, 2, 3}}, 4), SubdivisionScheme::kLoop).find("loop scheme needs a triangle cage"),
            std::string::npos);
  EXPECT_NE(CageError(Quads({{0, 1, 2, 3}}, 5), cc).find("vertex 4 is used by no face"), std::string::npos);
  EXPECT_NE(CageError(Quads({{0, 1, 2, 9}}, 4), cc).find("references vertex 9"), std::string::npos);
  EXPECT_NE(CageError(Quads({{0, 1, 1, 2}}, 3), cc).find("repeats a vertex"), std::string::npos);
  SubdivisionCage crease = Quads({{0, 1, 2, 3}}, 4);
  crease.creases.push_back({0, 2, 10.0});
  EXPECT_NE(CageError(crease, cc).find("0-2 is not an edge"), std::string::npos);
  crease.creases = {{0, 1, -1.0}};
  EXPECT_NE(CageError(crease, cc).find("sharpness must be finite and >= 0"), std::string::npos);
  SubdivisionCage nan = Quads({{0, 1, 2, 3}}, 4);
  nan.positions(2, 1) = std::nan("");
  EXPECT_NE(CageError(nan, cc).find("non-finite"), std::string::npos);
  EXPECT_EQ(CageError(Quads({{0, 1, 2, 3}, {1, 4, 5, 2}}, 6), cc), "");
  for (const std::string& message : {CageError(Quads({{0, 1, 2, 3}, {0, 4, 5, 6}}, 7), cc)}) {
    EXPECT_EQ(message.find('\n'), std::string::npos);
    EXPECT_EQ(message.rfind("bad.obj: ", 0), 0u) << message;
  }
  // The constructor checks too: no OpenSubdiv assertion on bad input.
  EXPECT_THROW(SubdivisionSurface(Quads({{0, 1, 2, 3}, {0, 4, 5, 6}}, 7), cc), Error);
}

}  // namespace
}  // namespace formwork
