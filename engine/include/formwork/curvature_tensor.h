// SPDX-License-Identifier: MIT
// The Cohen-Steiner-Morvan curvature tensor of thesis eq. (3.13) per vertex, over the barycentric
// region (smallest scale) or a union of barycentric regions within a distance (larger scales),
// its principal curvatures and directions, and its analytic derivatives with respect to the
// vertex positions (Appendix A.1.2, eqs. A.4 to A.16) for the curvature energies.
//
// Two layers: `CurvatureStencil` + `EvaluateCurvatureTensor` + `SelectPrincipalCurvatures` work on
// one vertex and take the positions as pointers, so a ceres cost function can evaluate them on
// its own parameter blocks; `EstimatePrincipalCurvatures` runs them over a whole mesh.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork {

/// The region B of eq. (3.13) around one vertex, as the edges and faces it touches.
///
/// B is the union of the barycentric regions (thesis Fig. 3.4) of a set S of vertices. The
/// barycentric region of a vertex is, in each incident triangle, the quadrilateral spanned by
/// the vertex, the midpoints of its two incident edges and the centroid. Hence, exactly:
/// - a face with k of its vertices in S has the fraction B_f = k / 3 of its area in B (the
///   1/3, 2/3, 1 of eq. A.11);
/// - an edge with k of its endpoints in S has the fraction B_e = k / 2 of its length inside B
///   (the 1/2 or 1 of eq. A.16): each endpoint's region holds the half of the edge from that
///   endpoint to the midpoint, and no barycentric region touches an edge at an interior point
///   other than through its endpoints' halves. So at the smallest scale (S = {v}),
///   |e ∩ B| = |e| / 2 for the edges incident to v and 0 for all others, and |B| = A_v.
/// The set S is chosen on the positions the stencil is built from and then held fixed, so K is
/// a smooth function of the positions (the derivatives of A.1.2 assume a fixed B).
struct CurvatureStencil {
  /// An edge with B_e > 0: local endpoints a -> b, `left` the third vertex of the face where the
  /// half-edge a -> b runs counter-clockwise, `right` the third vertex of the other face (-1 on
  /// a boundary edge, which then has beta = 0, the convention of SignedDihedralAngles).
  struct Edge {
    int a = -1, b = -1, left = -1, right = -1;
    double fraction = 0;  ///< B_e, 1/2 or 1
    int id = -1;          ///< the mesh's edge index
  };
  /// A face with B_f > 0, local vertex indices counter-clockwise.
  struct Face {
    int i = -1, j = -1, k = -1;
    double fraction = 0;  ///< B_f, 1/3, 2/3 or 1
    int id = -1;          ///< the mesh's face index
  };
  /// Global vertex ids of the local vertices, unique, the centre first. These are all vertices
  /// the tensor depends on: the vertices of every face incident to a vertex of S (for S = {v},
  /// the closed one-ring of v: the opposite vertices of the incident edges' faces, through
  /// which beta(e) depends on them, are themselves one-ring neighbours).
  std::vector<int> vertices;
  std::vector<Edge> edges;
  std::vector<Face> faces;
  /// Global ids of S (the vertices whose barycentric regions make up B).
  std::vector<int> region;
  bool boundary = false;  ///< B touches a boundary edge (the tensor then misses those creases)
  bool isolated = false;  ///< the centre has no incident face: B is empty, K = 0
};

/// S for each vertex: the vertices within Euclidean distance `radius` of the vertex that are
/// connected to it through vertices within that distance (a breadth-first search over mesh
/// edges that stops at the ball's boundary). Restricting to the connected piece keeps a thin part's
/// other sheet out of B, as in Cohen-Steiner and Morvan's B = ball ∩ surface around the point.
/// `radius` <= 0 (or smaller than every incident edge) gives S = {v}, the barycentric scale.
/// Cost: proportional to the sum of the region sizes (no spatial grid is needed because the
/// search only walks the mesh inside each ball).
std::vector<std::vector<int>> CurvatureRegions(const Mesh& mesh, double radius);

/// The stencil of `vertex` for the region S `region` (global ids, must contain `vertex`).
CurvatureStencil BuildCurvatureStencil(const Mesh& mesh, int vertex, const std::vector<int>& region);

/// The tensor of one stencil and, if asked, its derivatives.
struct CurvatureTensorValue {
  Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();  ///< K of eq. (3.13), units 1/length
  double area = 0;                                   ///< |B| = sum_f B_f A_f
  /// sum_f B_f A_f n_f, the area-weighted normal of B (not normalized; zero if B is empty). Used
  /// only to tell the normal eigenvector in the cylindric case, never differentiated.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  /// If derivatives were asked: entry 3 l + c is dK / dx_{l,c}, the derivative with respect to
  /// coordinate c of local vertex l (eqs. A.7 to A.16). Empty otherwise.
  std::vector<Eigen::Matrix3d> derivatives;
};

/// Evaluates eq. (3.13) on `stencil` with `local_positions[l]` pointing to the three coordinates
/// of local vertex l. Degenerate elements never produce NaN: a zero-length edge contributes
/// nothing, a zero-area face gives its edges beta = 0 (its normal is undefined), and an empty
/// or zero-area B gives K = 0 with zero derivatives.
void EvaluateCurvatureTensor(const CurvatureStencil& stencil,
                             const double* const* local_positions, bool with_derivatives,
                             CurvatureTensorValue* value);

/// Where on the surface a tensor sits, which selects the derivative case of A.1.2.
enum class CurvaturePoint {
  kGeneric,    ///< case 1: three distinct eigenvalues
  kCylindric,  ///< case 2: a tangent eigenvalue nearly equals the normal one (both ~0)
  kUmbilic,    ///< case 3: kappa1 = kappa2 (spheres, planes)
};

/// How the umbilic case (3) is differentiated.
enum class UmbilicDerivative {
  /// d kappa1 = d kappa2 = (u_1^T dK u_1 + u_2^T dK u_2) / 2 over the two tangent eigenvectors:
  /// the average of the one-sided derivatives that meet at the umbilic, which is what the thesis
  /// says it approximates ([KCH02]) and what central differences measure. Default.
  kTangentAverage,
  /// d kappa1 = d kappa2 = dH = trace(dK) / 2, eqs. (A.5, A.6) as printed: the average above
  /// plus half the derivative of the normal eigenvalue, which A.5 assumes to be zero.
  kMeanCurvature,
};

/// The derivative of the vanishing curvature at cylindric points (A.1.2 case 2).
enum class CylindricDerivative {
  /// trace(dK) - d kappa_distinct, eq. (A.5) as printed (2 dH minus the other curvature). It
  /// adds the normal eigenvalue's derivative, which the value does not contain: against
  /// central differences 0.4% of the gradient on a cylinder and up to 60% at the straight
  /// creases of the fandisk (rank-one tensors). Default, the thesis's.
  kTrace,
  /// u^T dK u on the basis vector SelectPrincipalCurvatures rotated away from the normal hint:
  /// the derivative of the Rayleigh quotient the value is (matches differences to 2.5e-7 at
  /// those creases).
  kRotatedVector,
};

/// Principal curvatures of one tensor (thesis 3.3.1 and THESIS-NOTES.md).
struct PrincipalCurvatures {
  double kappa1 = 0;  ///< the larger signed principal curvature
  double kappa2 = 0;  ///< the smaller signed principal curvature, kappa2 <= kappa1
  /// Unit principal directions. The CSM tensor's eigenvector of the eigenvalue kappa_i points
  /// along the OTHER principal direction (on a cylinder, 1/r belongs to the axis), so
  /// direction1 is the eigenvector of kappa2 and direction2 that of kappa1.
  Eigen::Vector3d direction1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d direction2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< the discarded (normal) eigenvector
  double normal_eigenvalue = 0;                       ///< the discarded eigenvalue
  CurvaturePoint point = CurvaturePoint::kUmbilic;
  /// In the cylindric case, which curvature is the non-vanishing one (1 or 2): its derivative
  /// is exact (A.4), the other one's per CylindricDerivative.
  int distinct = 1;
  /// Eigenvectors of kappa1 and kappa2 (u_j of eq. A.4), i.e. direction2 and direction1.
  Eigen::Vector3d eigenvector1 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d eigenvector2 = Eigen::Vector3d::UnitX();
};

/// Relative tolerance of "nearly equal" eigenvalues (cases 2 and 3 of A.1.2): two eigenvalues
/// count as equal when they differ by at most this times the largest eigenvalue magnitude.
/// Eigen's 3 x 3 solver is accurate to about 1e-15 relative; 1e-6 marks the discrete umbilics
/// of symmetric vertices (icosphere valence-5 vertices) and cylinder stencils with two vanishing
/// eigenvalues, while a random deformation of any size that matters is far above it.
constexpr double kCurvatureEigenvalueTolerance = 1e-6;

/// Which of the three eigenvalues of K belongs to the normal direction and is discarded.
enum class NormalEigenvalueRule {
  /// The eigenvector most aligned with the area-weighted normal of B. On smooth, well-sampled
  /// surfaces this is the eigenvalue closest to zero (the normal eigenvalue is O(h kappa^2)),
  /// so the values are the thesis's; where they differ (|kappa2| below the normal eigenvalue:
  /// near parabolic lines, on coarse or noisy stencils) the closest-to-zero rule is
  /// discontinuous (kappa2 jumps between the two values when their magnitudes cross, e.g.
  /// from -0.06 to +0.06), while this rule is continuous, which the energy's derivatives need.
  /// Default.
  kAlignedWithNormal,
  /// The eigenvalue closest to zero, the wording of thesis 3.3.1.
  kClosestToZero,
};

/// Eigen-decomposes K and picks kappa1 >= kappa2 from the two eigenvalues left after discarding
/// the normal one (chosen by `rule`). When a tangent eigenvalue is nearly equal to the normal
/// one (cylindric; for kClosestToZero, nearly equal in magnitude), their eigenspace is
/// numerically a plane with an arbitrary basis: the basis is rotated so that the discarded
/// vector is the projection of `normal_hint` (the area-weighted normal of B) and the values are
/// the Rayleigh quotients of the rotated vectors, equal to the eigenvalues up to
/// kCurvatureEigenvalueTolerance, with the right directions. A zero hint falls back to
/// kClosestToZero and the solver's basis. Always finite; K = 0 gives kappa1 = kappa2 = 0,
/// kUmbilic.
PrincipalCurvatures SelectPrincipalCurvatures(
    const Eigen::Matrix3d& tensor, const Eigen::Vector3d& normal_hint,
    NormalEigenvalueRule rule = NormalEigenvalueRule::kAlignedWithNormal);

/// d kappa1 and d kappa2 for a tensor derivative dK (A.1.2): case 1 (kGeneric) by eq. (A.4),
/// d lambda = u^T dK u; case 2 (kCylindric) the non-vanishing curvature by (A.4) and the other
/// per `cylindric`; case 3 (kUmbilic) per `umbilic` (eq. A.6 or the tangent average).
Eigen::Vector2d PrincipalCurvatureDerivative(const PrincipalCurvatures& curvatures,
                                             const Eigen::Matrix3d& tensor_derivative,
                                             UmbilicDerivative umbilic =
                                                 UmbilicDerivative::kTangentAverage,
                                             CylindricDerivative cylindric =
                                                 CylindricDerivative::kTrace);

/// Per-vertex flags of EstimatePrincipalCurvatures.
enum CurvatureFlag : int {
  kCurvatureBoundary = 1,  ///< B touches the boundary: values are biased (missing creases)
  kCurvatureIsolated = 2,  ///< no incident face: kappa1 = kappa2 = 0 by definition
};

/// Options of EstimatePrincipalCurvatures.
struct CurvatureOptions {
  /// Radius of the region B in the mesh's length units; 0 = the barycentric region (smallest
  /// scale, the one the preservation energy uses).
  double radius = 0;
  /// Which eigenvalue is discarded as the normal one.
  NormalEigenvalueRule normal_rule = NormalEigenvalueRule::kAlignedWithNormal;
};

/// Principal curvatures of every vertex of a mesh.
struct PrincipalCurvatureField {
  Eigen::VectorXd kappa1;  ///< `#V`, signed, 1/length; convex (sphere, outward normals) > 0
  Eigen::VectorXd kappa2;  ///< `#V`, kappa2 <= kappa1
  Positions direction1;    ///< `#V x 3` unit principal direction of kappa1
  Positions direction2;    ///< `#V x 3` unit principal direction of kappa2
  Positions normal;        ///< `#V x 3` the discarded eigenvector (sign not oriented)
  Eigen::VectorXd area;    ///< `#V` |B|
  Eigen::VectorXi flags;   ///< `#V` CurvatureFlag bits
  std::vector<CurvaturePoint> points;     ///< `#V`
  std::vector<Eigen::Matrix3d> tensors;   ///< `#V` K(v)
};

/// Evaluates eq. (3.13) at every vertex. Never NaN: boundary vertices get finite (flagged)
/// values, isolated vertices zero.
PrincipalCurvatureField EstimatePrincipalCurvatures(const Mesh& mesh,
                                                    const CurvatureOptions& options = {});

/// Mean edge length of a mesh (0 without edges): the unit of the energy's "scale" parameter.
double AverageEdgeLength(const Mesh& mesh);

}  // namespace formwork
