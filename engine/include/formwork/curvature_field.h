// SPDX-License-Identifier: MIT
// The per-vertex principal-curvature field of a mesh at a chosen scale (thesis 3.6, the input
// of curvature-domain shape processing): kappa1, kappa2, mean and Gaussian curvature and the
// principal directions from the Cohen-Steiner-Morvan tensor (3.13), with explicit flags where
// the estimate is biased or undefined, and summary statistics of the field.
//
// The scale is given in multiples of the average one-ring radius, so the same number selects
// the same neighbourhoods on a mesh and on any uniformly scaled copy of it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/curvature_tensor.h"
#include "formwork/mesh.h"

namespace formwork {

/// How the vertex set S, whose barycentric regions make up the tensor's region B, is chosen
/// around each vertex at a scale > 0.
enum class CurvatureNeighbourhood {
  /// The vertices within Euclidean distance `radius` (found by an exact FLANN KD-tree radius
  /// search) that are connected to the centre through vertices of the ball: B = ball ∩ surface
  /// as in Cohen-Steiner and Morvan, without the other sheet of a thin part. Default.
  kBall,
  /// Like kBall but every vertex of the ball, connected or not (a thin part's other sheet and
  /// nearby disconnected pieces count).
  kBallUnconnected,
  /// The k-ring of the vertex (vertices at most k edges away), k = ceil(scale): a "geodesic"
  /// neighbourhood that does not depend on the embedding; one ring is about one one-ring radius
  /// on a regular mesh.
  kRings,
};

/// Parses "ball", "ball-unconnected", "rings"; throws formwork::Error naming `where` otherwise.
CurvatureNeighbourhood ParseCurvatureNeighbourhood(const std::string& name,
                                                   const std::string& where);
/// The name ParseCurvatureNeighbourhood accepts.
std::string CurvatureNeighbourhoodName(CurvatureNeighbourhood neighbourhood);

/// Flags of CurvatureField::flags (bit values; the first two are those of CurvatureFlag).
enum CurvatureFieldFlag : int {
  /// B touches a boundary edge: the creases beyond the boundary are missing, so the values are
  /// biased (on an open cylinder's rim the tensor sees only half of the circumferential bend).
  kCurvatureFieldBoundary = kCurvatureBoundary,
  /// The vertex has no incident face: B is empty, all values are 0 by definition.
  kCurvatureFieldIsolated = kCurvatureIsolated,
  /// Fewer than CurvatureFieldOptions::min_valence incident edges (e.g. valence 3): the
  /// barycentric region is too small for the creases (thesis 3.7), so values at scale 0 can be
  /// far off; larger scales fix this.
  kCurvatureFieldLowValence = 4,
  /// B has zero area (all incident faces collapsed) or the tensor was not finite: values are 0.
  kCurvatureFieldDegenerate = 8,
};

/// Options of ComputeCurvatureField.
struct CurvatureFieldOptions {
  /// Radius of the neighbourhood in multiples of the average one-ring radius (see
  /// AverageOneRingRadius); 0 = the barycentric region of the vertex alone (the smallest scale,
  /// the one the curvature energies use). Must be finite and >= 0.
  double scale = 0;
  CurvatureNeighbourhood neighbourhood = CurvatureNeighbourhood::kBall;
  /// Which of the tensor's eigenvalues is the normal one (see NormalEigenvalueRule).
  NormalEigenvalueRule normal_rule = NormalEigenvalueRule::kAlignedWithNormal;
  /// Vertices with fewer incident edges than this get kCurvatureFieldLowValence. 4 flags the
  /// valence-3 vertices (and boundary corners with 2 or 3 edges).
  int min_valence = 4;
};

/// The principal-curvature field of a mesh. All vectors have `#V` entries in vertex order;
/// curvatures are in 1/length units of the positions, with outward normals (the fixtures'
/// orientation) convex regions are positive. Every value is finite.
struct CurvatureField {
  Eigen::VectorXd kappa1;    ///< `#V` the larger signed principal curvature
  Eigen::VectorXd kappa2;    ///< `#V` the smaller signed principal curvature, <= kappa1
  Eigen::VectorXd mean;      ///< `#V` H = (kappa1 + kappa2) / 2
  Eigen::VectorXd gaussian;  ///< `#V` K = kappa1 kappa2
  Positions direction1;      ///< `#V x 3` unit principal direction of kappa1 (tangent)
  Positions direction2;      ///< `#V x 3` unit principal direction of kappa2 (tangent)
  Positions normal;          ///< `#V x 3` unit normal of the tensor (sign not oriented)
  Eigen::VectorXd area;      ///< `#V` |B|, the area the tensor averages over
  Eigen::VectorXi region_size;  ///< `#V` number of vertices in S (1 at scale 0)
  Eigen::VectorXi flags;     ///< `#V` CurvatureFieldFlag bits
  double scale = 0;          ///< the scale asked for, in one-ring radii
  double one_ring_radius = 0;  ///< AverageOneRingRadius of the mesh
  double radius = 0;         ///< scale * one_ring_radius, in length units (0 at scale 0)
  CurvatureNeighbourhood neighbourhood = CurvatureNeighbourhood::kBall;
};

/// The average one-ring radius, the unit of CurvatureFieldOptions::scale: for each vertex with
/// at least one neighbour, the mean distance from it to its one-ring neighbours; then the mean
/// of those over these vertices. 0 if the mesh has no edges. On a regular mesh it is about the
/// average edge length (it weights each vertex equally where AverageEdgeLength weights edges).
double AverageOneRingRadius(const Mesh& mesh);

/// For each vertex v, the sorted global ids of every vertex within Euclidean distance
/// `radius` of v (distance <= radius, evaluated in double precision), found with an exact FLANN
/// KD-tree (KDTreeSingleIndex). `radius` <= 0 gives {v}. This is the candidate set of kBall.
std::vector<std::vector<int>> BallNeighbourhoods(const Mesh& mesh, double radius);

/// The vertex sets S of ComputeCurvatureField for `options` (centre included, centre first),
/// in length units `radius` for the ball neighbourhoods or `rings` for kRings.
std::vector<std::vector<int>> CurvatureFieldRegions(const Mesh& mesh,
                                                    const CurvatureFieldOptions& options);

/// Evaluates the CSM tensor (3.13) of every vertex over the union of barycentric regions of
/// its neighbourhood (CurvatureFieldRegions) and its principal curvatures
/// (SelectPrincipalCurvatures). Never NaN, never throws on a valid Mesh: isolated vertices and
/// zero-area regions get zeros and a flag, boundary and low-valence vertices finite values and
/// a flag. Throws formwork::Error if `options.scale` is negative or not finite.
CurvatureField ComputeCurvatureField(const Mesh& mesh, const CurvatureFieldOptions& options = {});

/// Summary of one per-vertex quantity.
struct ValueSummary {
  int count = 0;  ///< number of values summarized
  double min = 0, max = 0, mean = 0;
  /// Percentiles 1, 5, 25, 50, 75, 95, 99, by linear interpolation between order statistics
  /// (numpy.percentile's default).
  double p01 = 0, p05 = 0, p25 = 0, p50 = 0, p75 = 0, p95 = 0, p99 = 0;
  nlohmann::json ToJson() const;
};

/// The `q`-th percentile (0 <= q <= 100) of `values` by linear interpolation between order
/// statistics, as numpy.percentile; 0 for no values.
double Percentile(std::vector<double> values, double q);

/// Summary of `values` over the entries where `mask` is true (all if `mask` is empty).
ValueSummary SummarizeValues(const Eigen::VectorXd& values, const std::vector<bool>& mask = {});

/// Statistics of a field: kappa1, kappa2, mean, gaussian summarized over the non-isolated
/// vertices (an isolated vertex's zeros are a convention, not a measurement), and how many
/// vertices carry each flag.
struct CurvatureFieldStatistics {
  int vertices = 0;
  ValueSummary kappa1, kappa2, mean, gaussian;
  int boundary = 0, isolated = 0, low_valence = 0, degenerate = 0;
  /// {"vertices", "scale", "radius", "one_ring_radius", "neighbourhood", "kappa1": {...},
  /// "kappa2", "mean", "gaussian", "flags": {"boundary", "isolated", "low_valence",
  /// "degenerate"}}; `field` supplies the scale entries.
  nlohmann::json ToJson(const CurvatureField& field) const;
};

CurvatureFieldStatistics SummarizeCurvatureField(const CurvatureField& field);

/// The per-vertex quantities a field can be shown or exported by.
enum class CurvatureQuantity { kKappa1, kKappa2, kMean, kGaussian };
/// Parses "kappa1", "kappa2", "mean", "gaussian"; throws formwork::Error naming `where`.
CurvatureQuantity ParseCurvatureQuantity(const std::string& name, const std::string& where);
std::string CurvatureQuantityName(CurvatureQuantity quantity);
/// The `#V` values of one quantity.
const Eigen::VectorXd& CurvatureQuantityValues(const CurvatureField& field,
                                               CurvatureQuantity quantity);

/// Writes the field next to the mesh: by extension of `path`, a PLY file (the mesh with the
/// vertex attributes kappa1, kappa2, mean, gaussian, flags, through WriteMesh) or a CSV file
/// with the header `vertex,x,y,z,kappa1,kappa2,mean,gaussian,flags` and one line per vertex
/// (17 significant digits, so values read back exactly). Both are written to a temporary file
/// next to `path` and renamed into place. Throws formwork::Error naming `path` if the extension
/// is neither .ply nor .csv, if `path` exists and `overwrite` is false, or if writing fails.
void ExportCurvatureField(const Mesh& mesh, const CurvatureField& field, const std::string& path,
                          bool overwrite = false);

}  // namespace formwork
