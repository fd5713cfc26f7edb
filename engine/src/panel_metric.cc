// SPDX-License-Identifier: MIT
// The 6D metric space of Appendix B: cubic fits, Taylor cubics of the mold types, the
// embedding with its symmetric variants and the exact FLANN range query used for pruning.
#include "formwork/panel_metric.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <flann/flann.hpp>
#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

namespace {

// FLANN takes the squared radius as a float and keeps points with distance < radius: search a
// little wider and decide in double precision (as in curvature_field.cc).
constexpr double kFlannRadiusSlack = 1e-5;

// Homogeneous polynomial of degree n in (u, v): coefficient k of u^(n-k) v^k.
using Homogeneous = std::vector<double>;

Homogeneous Multiply(const Homogeneous& p, const Homogeneous& q) {
  Homogeneous r(p.size() + q.size() - 1, 0.0);
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
  }
  return r;
}

// Substitutes x = cs u - sn v, y = sn u + cs v into the degree-n form with coefficients
// `in` (x^(n-k) y^k) and returns the coefficients in (u, v).
Homogeneous Rotate(const Homogeneous& in, double cs, double sn) {
  const int n = static_cast<int>(in.size()) - 1;
  const Homogeneous x = {cs, -sn}, y = {sn, cs};
  Homogeneous out(in.size(), 0.0);
  for (int k = 0; k <= n; ++k) {
    Homogeneous term = {in[k]};
    for (int i = 0; i < n - k; ++i) term = Multiply(term, x);
    for (int i = 0; i < k; ++i) term = Multiply(term, y);
    for (int i = 0; i <= n; ++i) out[i] += term[i];
  }
  return out;
}

void CheckFinite(const Eigen::MatrixX3d& m, const char* where) {
  if (!m.allFinite()) throw Error(where, "non-finite coordinates");
}

}  // namespace

double PanelCubic::Evaluate(double x, double y) const {
  return a * x * x + b * y * y + c * x * x * x + d * x * x * y + e * x * y * y + f * y * y * y;
}

double FittedCubic::Evaluate(double x, double y) const {
  return t0 + t1 * x + t2 * y + a * x * x + h * x * y + b * y * y + c * x * x * x +
         d * x * x * y + e * x * y * y + f * y * y * y;
}

PanelCubic FittedCubic::Principal() const { return {a, b, c, d, e, f}; }

FittedCubic FitCubic(const Eigen::MatrixX3d& points) {
  CheckFinite(points, "cubic fit");
  const int n = static_cast<int>(points.rows());
  if (n < 10) {
    throw Error("cubic fit", fmt::format("needs at least 10 points, got {}", n));
  }
  // Scale x and y by the extent so the columns are O(1) whatever the units.
  double s = points.leftCols<2>().cwiseAbs().maxCoeff();
  if (!(s > 0)) throw Error("cubic fit", "all points at the origin of the frame");
  Eigen::MatrixXd A(n, 10);
  for (int i = 0; i < n; ++i) {
    const double x = points(i, 0) / s, y = points(i, 1) / s;
    A.row(i) << 1, x, y, x * x, x * y, y * y, x * x * x, x * x * y, x * y * y, y * y * y;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  qr.setThreshold(1e-10);
  if (qr.rank() < 10) {
    throw Error("cubic fit", fmt::format("the {} points do not determine a cubic (rank {})", n,
                                         static_cast<int>(qr.rank())));
  }
  const Eigen::VectorXd k = qr.solve(points.col(2));
  FittedCubic r;
  r.t0 = k[0];
  r.t1 = k[1] / s;
  r.t2 = k[2] / s;
  r.a = k[3] / (s * s);
  r.h = k[4] / (s * s);
  r.b = k[5] / (s * s);
  const double s3 = s * s * s;
  r.c = k[6] / s3;
  r.d = k[7] / s3;
  r.e = k[8] / s3;
  r.f = k[9] / s3;
  return r;
}

FittedCubic RotateToPrincipalFrame(const FittedCubic& in, double* theta) {
  // The u axis along the eigenvector of [[a, h/2], [h/2, b]] with the larger eigenvalue:
  // a' = a cs^2 + h cs sn + b sn^2 is maximal and h' = h cos 2t - (a - b) sin 2t = 0 there.
  const double t = 0.5 * std::atan2(in.h, in.a - in.b);
  const double cs = std::cos(t), sn = std::sin(t);
  const Homogeneous lin = Rotate({in.t1, in.t2}, cs, sn);
  const Homogeneous quad = Rotate({in.a, in.h, in.b}, cs, sn);
  const Homogeneous cub = Rotate({in.c, in.d, in.e, in.f}, cs, sn);
  FittedCubic r;
  r.t0 = in.t0;
  r.t1 = lin[0];
  r.t2 = lin[1];
  r.a = quad[0];
  r.h = 0;  // zero up to rounding by the choice of t
  r.b = quad[2];
  r.c = cub[0];
  r.d = cub[1];
  r.e = cub[2];
  r.f = cub[3];
  if (theta) *theta = t;
  return r;
}

SegmentCubic FitSegmentCubic(const Eigen::MatrixX3d& points, const Eigen::MatrixX3d& normals) {
  CheckFinite(points, "segment cubic");
  CheckFinite(normals, "segment cubic");
  if (normals.rows() != points.rows()) {
    throw Error("segment cubic", fmt::format("{} points but {} normals", points.rows(),
                                             normals.rows()));
  }
  if (points.rows() == 0) throw Error("segment cubic", "no samples");
  Eigen::Vector3d z = normals.colwise().sum().transpose();
  if (!(z.norm() > 0)) throw Error("segment cubic", "the mean normal is zero");
  LocalFrame frame;
  frame.origin = points.colwise().mean().transpose();
  auto set_z = [&frame](Eigen::Vector3d nz) {
    nz.normalize();
    // Any tangent x: the final rotation about z fixes it.
    Eigen::Vector3d helper = std::abs(nz.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                                                     : Eigen::Vector3d::UnitY();
    Eigen::Vector3d x = (helper - helper.dot(nz) * nz).normalized();
    frame.axes.col(0) = x;
    frame.axes.col(1) = nz.cross(x);
    frame.axes.col(2) = nz;
  };
  set_z(z);
  FittedCubic fit;
  Eigen::MatrixX3d local(points.rows(), 3);
  for (int round = 0; round < 8; ++round) {
    for (int i = 0; i < points.rows(); ++i) {
      local.row(i) = (frame.axes.transpose() * (points.row(i).transpose() - frame.origin))
                         .transpose();
    }
    fit = FitCubic(local);
    const double extent = local.cwiseAbs().maxCoeff();
    if (std::abs(fit.t1) < 1e-12 && std::abs(fit.t2) < 1e-12 &&
        std::abs(fit.t0) < 1e-12 * extent) {
      break;
    }
    // Move to the fitted surface point over the current origin and tilt z to its normal.
    frame.origin += fit.t0 * frame.axes.col(2);
    set_z(frame.axes * Eigen::Vector3d(-fit.t1, -fit.t2, 1.0));
  }
  for (int i = 0; i < points.rows(); ++i) {
    local.row(i) =
        (frame.axes.transpose() * (points.row(i).transpose() - frame.origin)).transpose();
  }
  fit = FitCubic(local);
  double theta = 0;
  const FittedCubic principal = RotateToPrincipalFrame(fit, &theta);
  const Eigen::Matrix3d rz =
      Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  frame.axes = frame.axes * rz;
  SegmentCubic out;
  out.cubic = principal.Principal();
  out.frame = frame;
  double sum = 0;
  for (int i = 0; i < points.rows(); ++i) {
    const double r = local(i, 2) - fit.Evaluate(local(i, 0), local(i, 1));
    sum += r * r;
  }
  out.rms_residual = std::sqrt(sum / points.rows());
  return out;
}

PanelCubic PlaneCubic() { return {}; }

PanelCubic ParaboloidCubic(double a, double b) { return {a, b, 0, 0, 0, 0}; }

PanelCubic CylinderCubic(double radius) {
  if (!(radius > 0) || !std::isfinite(radius)) {
    throw Error("cylinder cubic", fmt::format("radius must be > 0 and finite, got {}", radius));
  }
  return {1 / (2 * radius), 0, 0, 0, 0, 0};
}

PanelCubic TorusCubic(double r1, double r2, double sigma) {
  const double big_r = r2 + r1 * std::cos(sigma);
  if (!(r1 > 0) || !std::isfinite(r2) || !std::isfinite(sigma) || !(std::abs(big_r) > 0)) {
    throw Error("torus cubic",
                fmt::format("needs R1 > 0 and R2 + R1 cos(sigma) != 0, got R1 = {}, R2 = {}, "
                            "sigma = {}", r1, r2, sigma));
  }
  // -T3 of (B.1): the printed formula is right for z the outward normal, x towards the outer
  // equator and y along the parallel; here z is the inward normal (see the header).
  PanelCubic p;
  p.a = 0.5 / r1;
  p.b = 0.5 * std::cos(sigma) / big_r;
  p.e = 0.5 * r2 * std::sin(sigma) / (big_r * big_r * r1);
  return p;
}

PanelPoint EmbedCubic(const PanelCubic& p, double l) {
  const double l2 = l * l, l3 = l2 * l;
  const double k2 = 2 * l2 / (3 * std::sqrt(5.0));
  const double k3 = l3 / std::sqrt(15.0);
  const double k3c = std::sqrt(8.0) * l3 / std::sqrt(105.0);
  PanelPoint x;
  x << k2 * p.a, k2 * p.b, k3 * (p.d + p.f), k3 * (p.c + p.e), k3c * p.c, k3c * p.f;
  return x;
}

std::array<PanelCubic, 8> SymmetricVariants(const PanelCubic& p) {
  // Substituting into P = a x^2 + b y^2 + c x^3 + d x^2 y + e x y^2 + f y^3:
  return {{
      {p.a, p.b, p.c, p.d, p.e, p.f},        // P(x, y)
      {p.b, p.a, p.f, -p.e, p.d, -p.c},      // P(-y, x)
      {p.a, p.b, -p.c, -p.d, -p.e, -p.f},    // P(-x, -y)
      {p.b, p.a, -p.f, p.e, -p.d, p.c},      // P(y, -x)
      {-p.a, -p.b, -p.c, p.d, -p.e, p.f},    // -P(x, -y)
      {-p.b, -p.a, -p.f, -p.e, -p.d, -p.c},  // -P(y, x)
      {-p.a, -p.b, p.c, -p.d, p.e, -p.f},    // -P(-x, y)
      {-p.b, -p.a, p.f, p.e, p.d, p.c},      // -P(-y, -x)
  }};
}

double PanelDistance(const PanelCubic& pi, const PanelCubic& pj, double half_side) {
  const PanelPoint xi = EmbedCubic(pi, half_side);
  double best = std::numeric_limits<double>::infinity();
  for (const PanelCubic& v : SymmetricVariants(pj)) {
    best = std::min(best, (xi - EmbedCubic(v, half_side)).norm());
  }
  return best;
}

struct PanelMetricIndex::Tree {
  std::vector<double> points;  // 8 #molds by 6, row-major: FLANN's dataset layout
  std::unique_ptr<flann::KDTreeSingleIndex<flann::L2<double>>> index;
};

PanelMetricIndex::PanelMetricIndex(const std::vector<PanelCubic>& molds, double half_side)
    : tree_(std::make_unique<Tree>()),
      num_molds_(static_cast<int>(molds.size())),
      half_side_(half_side) {
  if (!(half_side > 0) || !std::isfinite(half_side)) {
    throw Error("panel metric index",
                fmt::format("half side length must be > 0 and finite, got {}", half_side));
  }
  tree_->points.reserve(molds.size() * 8 * 6);
  for (const PanelCubic& m : molds) {
    for (const PanelCubic& v : SymmetricVariants(m)) {
      const PanelPoint x = EmbedCubic(v, half_side);
      if (!x.allFinite()) throw Error("panel metric index", "non-finite mold coefficients");
      tree_->points.insert(tree_->points.end(), x.data(), x.data() + 6);
    }
  }
  if (!molds.empty()) {
    flann::Matrix<double> dataset(tree_->points.data(), molds.size() * 8, 6);
    // KDTreeSingleIndex is exact (KDTreeIndex, randomized trees, is approximate).
    tree_->index = std::make_unique<flann::KDTreeSingleIndex<flann::L2<double>>>(
        dataset, flann::KDTreeSingleIndexParams(10));
    tree_->index->buildIndex();
  }
}

PanelMetricIndex::~PanelMetricIndex() = default;
PanelMetricIndex::PanelMetricIndex(PanelMetricIndex&&) noexcept = default;
PanelMetricIndex& PanelMetricIndex::operator=(PanelMetricIndex&&) noexcept = default;

std::vector<PanelMoldMatch> PanelMetricIndex::Query(const PanelCubic& segment, double radius) const {
  return Query(segment, radius, 0);
}

std::vector<PanelMoldMatch> PanelMetricIndex::Query(const PanelCubic& segment, double radius,
                                                    int max_molds) const {
  std::vector<PanelMoldMatch> out;
  if (!(radius >= 0) || !tree_->index) return out;
  PanelPoint q = EmbedCubic(segment, half_side_);
  if (!q.allFinite()) throw Error("panel metric query", "non-finite segment coefficients");
  flann::Matrix<double> query(q.data(), 1, 6);
  std::vector<std::vector<size_t>> indices;
  std::vector<std::vector<double>> distances;
  const double radius2 = radius * radius;
  flann::SearchParams params(-1, 0.0, /*sorted=*/max_molds > 0);
  // The nearest 8 max_molds variants contain the nearest max_molds molds (8 variants each).
  if (max_molds > 0) params.max_neighbors = 8 * max_molds;
  // A radius of 0 still finds exact coincidences: FLANN's test is strict, hence the floor.
  const float search2 = static_cast<float>(
      std::max<double>(radius2 * (1 + kFlannRadiusSlack), std::numeric_limits<float>::min()));
  tree_->index->radiusSearch(query, indices, distances, search2, params);
  // Best variant per mold among the hits (a sorted vector of the hits' molds keeps this
  // proportional to the hits, not to the index size).
  std::vector<PanelMoldMatch> hits;
  hits.reserve(indices[0].size());
  for (size_t id : indices[0]) {
    const Eigen::Map<const PanelPoint> x(tree_->points.data() + 6 * id);
    // Recomputed in double: FLANN's distances went through its float radius test.
    const double d2 = (x - q).squaredNorm();
    if (d2 > radius2) continue;
    hits.push_back({static_cast<int>(id / 8), d2, static_cast<int>(id % 8)});
  }
  std::sort(hits.begin(), hits.end(), [](const PanelMoldMatch& l, const PanelMoldMatch& r) {
    if (l.mold != r.mold) return l.mold < r.mold;
    return l.distance != r.distance ? l.distance < r.distance : l.variant < r.variant;
  });
  for (size_t k = 0; k < hits.size(); ++k) {
    if (k > 0 && hits[k].mold == hits[k - 1].mold) continue;
    out.push_back({hits[k].mold, std::sqrt(hits[k].distance), hits[k].variant});
  }
  std::sort(out.begin(), out.end(), [](const PanelMoldMatch& l, const PanelMoldMatch& r) {
    return l.distance != r.distance ? l.distance < r.distance : l.mold < r.mold;
  });
  if (max_molds > 0 && static_cast<int>(out.size()) > max_molds) out.resize(max_molds);
  return out;
}

}  // namespace formwork
