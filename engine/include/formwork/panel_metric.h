// SPDX-License-Identifier: MIT
// The 6D metric space of cubic patches (thesis Appendix B) that the discrete paneling step
// (4.3.2) uses to prune mold-segment pairs before any nonlinear registration: cubic patches in
// the principal frame of their centre, their least-squares fit to a segment's samples, the
// Taylor cubics of planes, paraboloids, cylinders and tori, the 6D embedding with its eight
// symmetric variants, and an exact kd-tree range query over a set of candidate molds.
//
// Height convention, the same for every mold type: in the local frame (x, y, z) of a patch,
// z is the height and points towards the centre of curvature of the x direction of a convex
// mold, so a cylinder of radius R is z = x^2 / (2R) with a = +1/(2R) > 0 (as printed in B),
// and a torus is the printed B.1 with z flipped (see TorusCubic). Since the eight symmetric
// variants contain the flipped normal, the distance d(Pi, Pj) does not depend on this choice;
// the individual coefficients do.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace formwork {

/// A cubic height field P(x, y) = a x^2 + b y^2 + c x^3 + d x^2 y + e x y^2 + f y^3 in the
/// principal frame of its centre (no constant, linear or xy term). Units: a, b in 1/length,
/// c..f in 1/length^2.
struct PanelCubic {
  double a = 0, b = 0, c = 0, d = 0, e = 0, f = 0;

  /// P(x, y).
  double Evaluate(double x, double y) const;
};

/// A general cubic height field in some local frame, as the least-squares fit produces it:
/// z = t0 + t1 x + t2 y + a x^2 + h x y + b y^2 + c x^3 + d x^2 y + e x y^2 + f y^3.
struct FittedCubic {
  double t0 = 0, t1 = 0, t2 = 0;  ///< constant and linear (tilt) terms
  double a = 0, h = 0, b = 0;     ///< quadratic terms, h multiplies x y
  double c = 0, d = 0, e = 0, f = 0;

  double Evaluate(double x, double y) const;
  /// The cubic without its constant and linear terms (h must be 0, i.e. after
  /// RotateToPrincipalFrame; otherwise the xy term is lost: use RotateToPrincipalFrame first).
  PanelCubic Principal() const;
};

/// Linear least squares for the ten coefficients of FittedCubic from `points` (#P by 3, one
/// point per row, already in the local frame: columns x, y, height z). Exact for data lying
/// on a cubic. Needs at least 10 points in general position (not all on one cubic curve);
/// throws formwork::Error otherwise or on non-finite input. Solved by column-pivoted QR on
/// coordinates scaled by the sample extent, so the result does not depend on units.
FittedCubic FitCubic(const Eigen::MatrixX3d& points);

/// Rotates the frame about z by the angle that diagonalizes the quadratic part
/// [[a, h/2], [h/2, b]] and rewrites every term in the new coordinates (u, v), where
/// x = cos(theta) u - sin(theta) v, y = sin(theta) u + cos(theta) v. The result has h = 0 and
/// a >= b (a is the larger eigenvalue) and describes the same surface:
/// out.Evaluate(u, v) == in.Evaluate(x, y). `theta` (optional, [out]) is the angle in radians.
FittedCubic RotateToPrincipalFrame(const FittedCubic& cubic, double* theta = nullptr);

/// An orthonormal local frame: origin and axes as columns of `axes` (x, y, z), right-handed.
struct LocalFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

/// The result of fitting a segment: its representative cubic C_i (4.3.2) in the principal
/// frame, the frame itself (world coordinates), and the fit's RMS residual.
struct SegmentCubic {
  PanelCubic cubic;
  LocalFrame frame;
  double rms_residual = 0;
};

/// Fits a segment's representative cubic C_i to its samples (`points`, `normals`: #P by 3,
/// world coordinates). Frame choice: the origin starts at the centroid and z along the mean
/// normal; the cubic is fitted as a height field there, then the frame is moved to the fitted
/// surface point above the centroid and tilted to its normal, and the points refitted, until
/// the linear terms vanish (|t1|, |t2| < 1e-12 or 8 rounds); finally the frame is rotated about
/// z to the principal frame (RotateToPrincipalFrame). The constant and linear terms of the
/// last fit are then zero up to that tolerance and are dropped. The z axis keeps the side of
/// the mean normal; flip it (and one tangent axis) for the other convention: the eight
/// symmetric variants make the distance independent of that. Throws formwork::Error as FitCubic
/// does, or if the mean normal is zero.
SegmentCubic FitSegmentCubic(const Eigen::MatrixX3d& points, const Eigen::MatrixX3d& normals);

/// Taylor cubics of the mold types in their principal frame at the mold centre (Appendix B),
/// z towards the centre of curvature (see the file comment).
PanelCubic PlaneCubic();
/// z = a x^2 + b y^2.
PanelCubic ParaboloidCubic(double a, double b);
/// Cylinder of radius R > 0, axis along y: a = 1/(2R), the rest 0.
PanelCubic CylinderCubic(double radius);
/// Torus with meridian radius R1, parallel radius R2 (distance of the meridian centre from the
/// axis) and the centre at angle sigma on the meridian (sigma = 0 on the outer equator,
/// pi / 2 on top), R = R2 + R1 cos(sigma). Frame: x along the meridian towards the outer
/// equator, y along the parallel, z the inward normal (towards the meridian's centre), right-
/// handed. Then P = +1/2 (x^2/R1 + cos(sigma)/R y^2 + R2 sin(sigma)/(R^2 R1) x y^2), which is
/// exactly -T3 of (B.1): B.1 as printed is the same surface with z the outward normal and y
/// reversed (checked against the exact torus in tests/panel_metric). With x pointing the
/// other way (towards increasing sigma) the xy^2 term changes sign; B.1 does not state its x
/// direction, and the symmetric variants cover both.
PanelCubic TorusCubic(double meridian_radius, double parallel_radius, double sigma);

/// The 6D point of Appendix B for half side length L > 0:
/// (2L^2/(3 sqrt5) a, 2L^2/(3 sqrt5) b, L^3/sqrt15 (d+f), L^3/sqrt15 (c+e),
///  sqrt8 L^3/sqrt105 c, sqrt8 L^3/sqrt105 f).
/// Exact: |Embed(Pi) - Embed(Pj)|^2 = E_ij / (4 L^2), where
/// E_ij = min_tau integral over [-L, L]^2 of (Pi - Pj + tau)^2, so the distance is the RMS
/// height difference over the domain after the best relative shift in z.
using PanelPoint = Eigen::Matrix<double, 6, 1>;
PanelPoint EmbedCubic(const PanelCubic& cubic, double half_side);

/// The eight symmetric variants of Appendix B, in this order:
/// P(x,y), P(-y,x), P(-x,-y), P(y,-x), -P(x,-y), -P(y,x), -P(-x,y), -P(-y,-x):
/// the four right-handed rotations by multiples of 90 degrees and four with the normal flipped.
std::array<PanelCubic, 8> SymmetricVariants(const PanelCubic& cubic);

/// d(Pi, Pj) = min over the variants Pj' of Pj of |Embed(Pi) - Embed(Pj')| (length units).
double PanelDistance(const PanelCubic& pi, const PanelCubic& pj, double half_side);

/// One mold found by a PanelMetricIndex query.
struct PanelMoldMatch {
  int mold = -1;          ///< index into the molds the index was built from
  double distance = 0;    ///< smallest 6D distance over the mold's eight variants
  int variant = 0;        ///< which variant (order of SymmetricVariants) attains it
};

/// Pruning radius for a divergence threshold epsilon (length units, as the molds). The 6D
/// distance is an RMS height difference over the domain (E-bar = sqrt(E / (4 L^2))) and the
/// RMS never exceeds the maximum, so a pair whose height difference after the best shift stays
/// within epsilon everywhere has distance <= epsilon: the natural radius is epsilon. The metric
/// ignores the rigid registration (tilt, in-plane rotation other than the 90 degree steps,
/// translation), which can only lower the true error, and the segment's deviation from its
/// representative cubic; the safety factor (default 2) keeps pairs that registration would
/// rescue.
constexpr double kPanelPruningSafety = 2.0;
inline double PanelPruningRadius(double epsilon, double safety = kPanelPruningSafety) {
  return epsilon * safety;
}

/// An exact kd-tree (FLANN KDTreeSingleIndex, L2) over the 6D points of all eight variants of
/// every candidate mold, for one half side length L. Segments of very different size need
/// their own index (the quadratic and cubic coordinates scale as L^2 and L^3).
class PanelMetricIndex {
 public:
  /// Builds the tree; `molds` may be empty. Throws formwork::Error if L is not > 0 and finite.
  PanelMetricIndex(const std::vector<PanelCubic>& molds, double half_side);
  ~PanelMetricIndex();
  PanelMetricIndex(PanelMetricIndex&&) noexcept;
  PanelMetricIndex& operator=(PanelMetricIndex&&) noexcept;

  /// The molds within `radius` (distance <= radius, decided in double precision) of the
  /// segment's representative cubic, each once with its smallest distance, sorted by distance
  /// (ties by mold index). Equal to the brute-force scan with PanelDistance.
  std::vector<PanelMoldMatch> Query(const PanelCubic& segment, double radius) const;
  /// The same, limited to the `max_molds` nearest molds (all of them for max_molds <= 0); the
  /// tree search stops at the nearest 8 max_molds variants, so the cost does not grow with the
  /// number of molds in range.
  std::vector<PanelMoldMatch> Query(const PanelCubic& segment, double radius, int max_molds) const;

  int num_molds() const { return num_molds_; }
  double half_side() const { return half_side_; }

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  int num_molds_ = 0;
  double half_side_ = 0;
};

}  // namespace formwork
