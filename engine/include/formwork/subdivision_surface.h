// SPDX-License-Identifier: MIT
// A Catmull-Clark or Loop control cage and its limit surface, evaluated with OpenSubdiv: the
// reference surface F of paneling when a design gives a cage instead of a triangle mesh
// (docs/paneling.md, "reference": {"cage": ...}), and the layouts made by refining that cage.
//
// The limit surface is parametrized per ptex face (OpenSubdiv's face-local parameter domains):
// a Catmull-Clark quad is one ptex face with (u, v) in [0, 1]^2, an n-gon is n of them (one per
// corner); a Loop triangle is one ptex face with u, v >= 0, u + v <= 1. Evaluation goes through
// a Far::PatchTable built by feature-adaptive refinement (regular B-spline or box-spline
// patches, Gregory end caps within 2^-isolation_level of extraordinary vertices: OpenSubdiv's own
// limit evaluation) and a Far::PatchMap. Boundaries interpolate edges and corners
// (Sdc VTX_BOUNDARY_EDGE_AND_CORNER).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"
#include "formwork/paneling_design.h"

namespace formwork {

enum class SubdivisionScheme { kCatmullClark, kLoop };

/// "catmull-clark" or "loop".
const char* SubdivisionSchemeName(SubdivisionScheme scheme);

/// A control cage: polygons (any number of sides for Catmull-Clark, triangles for Loop) with
/// optional sharp edges and vertices (OpenSubdiv sharpness: 0 smooth, >= 10 infinitely sharp,
/// in between semi-sharp, decaying by one per refinement).
struct SubdivisionCage {
  std::string path;                      ///< names the cage in messages
  Eigen::MatrixX3d positions;            ///< #V x 3, finite
  std::vector<std::vector<int>> faces;   ///< #F vertex loops, consistently oriented
  struct Crease {
    int a = 0, b = 0;                    ///< the edge's two vertices (an edge of the cage)
    double sharpness = 0.0;              ///< >= 0, finite
  };
  struct Corner {
    int vertex = 0;
    double sharpness = 0.0;              ///< >= 0, finite
  };
  std::vector<Crease> creases;
  std::vector<Corner> corners;
};

/// Checks what OpenSubdiv's topology refiner needs, before it is given the cage (it asserts or
/// misbehaves on some of these rather than reporting them). Throws formwork::Error
/// "<cage.path>: problem" for: no faces, a non-finite coordinate, an out-of-range index, a face
/// with fewer than 3 vertices or a repeated vertex, a non-triangle face under Loop, a vertex used
/// by no face, an edge shared by more than two faces or by two faces of opposite orientation (the
/// same direction twice), a vertex whose faces form more than one fan (non-manifold vertex), a
/// crease that is not an edge of the cage, a negative or non-finite sharpness.
void CheckSubdivisionCage(const SubdivisionCage& cage, SubdivisionScheme scheme);

/// Position and first and second partial derivatives of the limit surface with respect to the
/// ptex face parameters (u, v).
struct LimitEvaluation {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d du = Eigen::Vector3d::Zero(), dv = Eigen::Vector3d::Zero();
  Eigen::Vector3d duu = Eigen::Vector3d::Zero(), duv = Eigen::Vector3d::Zero(),
                  dvv = Eigen::Vector3d::Zero();
};

/// A point of the limit surface closest to a query, found on one ptex face.
struct LimitFoot {
  int ptex_face = -1;
  double u = 0.0, v = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// Unit normal du x dv (the orientation of the cage's faces).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0.0;   ///< |query - point|
  int iterations = 0;      ///< Newton iterations taken
};

/// Triangles in parameter space: every ptex face sampled on a regular grid of 2^level
/// intervals per side (2^(level - 1) for the corners of a non-quad Catmull-Clark face, which
/// span half a cage edge, so that neighbouring grids meet point to point; a square grid split
/// into two triangles per cell, a triangular grid for Loop), each grid point evaluated on the
/// limit surface. `mesh` is that tessellation
/// with the points that several ptex faces share (their boundaries) welded into one vertex;
/// triangle t of `mesh` is the grid triangle whose corner parameters are row t of
/// `triangle_parameters`, so a foot point on a triangle gives a start for the Newton iteration
/// on the limit patch.
struct LimitTessellation {
  Mesh mesh;                                     ///< #V vertices on F, #T triangles (du x dv)
  std::vector<int> triangle_faces;               ///< #T ptex faces
  /// #T x 6: (u, v) of the three corners of each triangle, in its ptex face.
  Eigen::Matrix<double, Eigen::Dynamic, 6> triangle_parameters;
  /// Largest distance seen between a triangle and the limit surface, measured at the triangle
  /// centroids and edge midpoints (the limit point of the same parameters against the planar
  /// point): an estimate of the tessellation's deviation from F.
  double max_deviation = 0.0;
};

class SubdivisionSurface {
 public:
  struct Options {
    /// Feature-adaptive isolation depth around extraordinary vertices and creases: the Gregory
    /// end caps there cover 2^-isolation_level of a face.
    int isolation_level = 6;
    /// Newton iterations per closest-point solve, and the stop: parameter step times |dS| below
    /// tolerance times the cage's bounding-box diagonal.
    int max_newton_iterations = 40;
    double tolerance = 1e-13;
    /// Level of the tessellation whose AABB tree gives closest-point searches their start
    /// and which stands for F where a triangle mesh is needed (display, counts): the design's
    /// "reference.level", in [0, 8].
    int tessellation_level = 4;
  };

  /// Checks the cage (CheckSubdivisionCage), builds the patch table and the tessellation.
  /// Throws formwork::Error "<cage.path>: problem".
  SubdivisionSurface(SubdivisionCage cage, SubdivisionScheme scheme, Options options);
  SubdivisionSurface(SubdivisionCage cage, SubdivisionScheme scheme)
      : SubdivisionSurface(std::move(cage), scheme, Options()) {}
  ~SubdivisionSurface();
  SubdivisionSurface(const SubdivisionSurface&) = delete;
  SubdivisionSurface& operator=(const SubdivisionSurface&) = delete;

  const SubdivisionCage& cage() const { return cage_; }
  SubdivisionScheme scheme() const { return scheme_; }
  const Options& options() const { return options_; }
  /// Ptex faces (see the file comment); parameters of face f are valid where InDomain holds.
  int num_ptex_faces() const;
  /// True for Loop (triangular domains u, v >= 0, u + v <= 1), false for [0, 1]^2.
  bool triangular_domain() const { return scheme_ == SubdivisionScheme::kLoop; }
  /// Length of the diagonal of the cage's bounding box (the "size" of tolerances).
  double diagonal() const { return diagonal_; }

  /// The limit surface at (u, v) of `ptex_face`; parameters outside the domain are clamped into
  /// it. Thread-safe. Throws formwork::Error for an out-of-range face. Two corrections of
  /// OpenSubdiv 3.5's patch evaluation, found by the finite-difference test: derivatives under
  /// non-quad faces are scaled by 1/2 (first) and 1/4 (second), and Loop second derivatives are central differences of the
  /// first ones.
  LimitEvaluation Evaluate(int ptex_face, double u, double v) const;

  /// The closest point to `query` on the limit patch of `ptex_face`, by Newton's method on
  /// (u, v) from (u0, v0) with the full Hessian of 1/2 |S(u, v) - query|^2 where it is positive
  /// definite and Gauss-Newton where not, a backtracking line search (the distance never
  /// grows), and the domain as bound constraints (a coordinate at a bound whose gradient points
  /// out of the domain is held there). Converges to a local minimum on that face; whether it is
  /// the global one is the caller's business (ReferenceSurface tries every face near the query).
  LimitFoot ClosestOnFace(const Eigen::Vector3d& query, int ptex_face, double u0, double v0) const;

  /// The tessellation at `level` in [1, 8] (see LimitTessellation).
  LimitTessellation Tessellate(int level) const;
  /// Tessellate(options().tessellation_level), made once by the constructor.
  const LimitTessellation& tessellation() const { return *tessellation_; }

  /// The cage refined uniformly `level` times (level in [0, 8]), with every vertex moved to its
  /// limit position (Far::PrimvarRefiner::Limit): a mesh whose vertices lie on F. Faces keep the
  /// cage's orientation. Catmull-Clark gives quads from level 1 on, Loop triangles.
  PolygonLayout RefinedCage(int level) const;

 private:
  struct Patches;
  SubdivisionCage cage_;
  SubdivisionScheme scheme_;
  Options options_;
  std::unique_ptr<Patches> patches_;
  std::unique_ptr<LimitTessellation> tessellation_;
  double diagonal_ = 0.0;
};

}  // namespace formwork
