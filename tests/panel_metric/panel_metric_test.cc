// SPDX-License-Identifier: MIT
// The 6D panel metric of Appendix B: the quadrature identity behind the embedding, the
// symmetric variants, the principal-frame rotation, the cubic fits, the Taylor cubics of the
// cylinder and the torus (B.1) against the exact surfaces, the kd-tree query against brute
// force, and the rank correlation of the 6D distance with the true L2 height difference.
#include "formwork/panel_metric.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace formwork {
namespace {

using Height = std::function<double(double, double)>;

PanelCubic RandomCubic(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-1, 1);
  return {scale * u(rng), scale * u(rng), scale * u(rng), scale * u(rng), scale * u(rng),
          scale * u(rng)};
}

// Integrals over [-L, L]^2 of 1, g and g^2 by a tensor rule; returns
// min_tau integral (g + tau)^2 = C - B^2 / A.
struct Rule {
  std::vector<double> nodes, weights;  // on [-1, 1]
};

Rule GaussLegendre5() {
  return {{-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
           0.9061798459386640},
          {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
           0.2369268850561891}};
}

Rule Midpoint(int n) {
  Rule r;
  for (int i = 0; i < n; ++i) {
    r.nodes.push_back(-1 + (2 * i + 1.0) / n);
    r.weights.push_back(2.0 / n);
  }
  return r;
}

double ShiftedL2(const Height& g, double l, const Rule& rule) {
  double a = 0, b = 0, c = 0;
  for (size_t i = 0; i < rule.nodes.size(); ++i) {
    for (size_t j = 0; j < rule.nodes.size(); ++j) {
      const double w = rule.weights[i] * rule.weights[j] * l * l;
      const double v = g(l * rule.nodes[i], l * rule.nodes[j]);
      a += w;
      b += w * v;
      c += w * v * v;
    }
  }
  return c - b * b / a;
}

TEST(PanelMetric, QuadratureIdentityHolds) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ul(0.2, 3.0);
  double worst_gauss = 0, worst_mid = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const double l = ul(rng);
    const PanelCubic pi = RandomCubic(rng), pj = RandomCubic(rng);
    const Height diff = [&](double x, double y) { return pi.Evaluate(x, y) - pj.Evaluate(x, y); };
    const double embedded = 4 * l * l * (EmbedCubic(pi, l) - EmbedCubic(pj, l)).squaredNorm();
    const double gauss = ShiftedL2(diff, l, GaussLegendre5());  // exact for degree <= 9
    const double mid = ShiftedL2(diff, l, Midpoint(600));
    worst_gauss = std::max(worst_gauss, std::abs(gauss - embedded) / embedded);
    worst_mid = std::max(worst_mid, std::abs(mid - embedded) / embedded);
  }
  std::printf("E_ij vs 4L^2 |Pi - Pj|^2 over 50 random pairs: max relative error %.3g (Gauss-"
              "Legendre 5x5), %.3g (midpoint 600x600)\n", worst_gauss, worst_mid);
  EXPECT_LT(worst_gauss, 1e-12);
  EXPECT_LT(worst_mid, 1e-4);
}

// The variants by direct substitution into the polynomial, in SymmetricVariants' order.
double VariantByEvaluation(const PanelCubic& p, int k, double x, double y) {
  switch (k) {
    case 0: return p.Evaluate(x, y);
    case 1: return p.Evaluate(-y, x);
    case 2: return p.Evaluate(-x, -y);
    case 3: return p.Evaluate(y, -x);
    case 4: return -p.Evaluate(x, -y);
    case 5: return -p.Evaluate(y, x);
    case 6: return -p.Evaluate(-x, y);
    default: return -p.Evaluate(-y, -x);
  }
}

TEST(PanelMetric, SymmetricVariantsMatchThePolynomial) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-2, 2);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const PanelCubic p = RandomCubic(rng);
    const auto variants = SymmetricVariants(p);
    for (int k = 0; k < 8; ++k) {
      for (int s = 0; s < 20; ++s) {
        const double x = u(rng), y = u(rng);
        worst = std::max(worst, std::abs(variants[k].Evaluate(x, y) -
                                         VariantByEvaluation(p, k, x, y)));
      }
    }
    // The distance is a metric on the orbits: zero to each own variant, symmetric.
    const PanelCubic q = RandomCubic(rng);
    for (int k = 0; k < 8; ++k) EXPECT_LT(PanelDistance(p, variants[k], 1.3), 1e-14);
    EXPECT_NEAR(PanelDistance(p, q, 1.3), PanelDistance(q, p, 1.3), 1e-14);
  }
  std::printf("variants vs substitution: max |difference| %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(PanelMetric, PrincipalFrameRotationKeepsThePolynomial) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    FittedCubic in{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng),
                   u(rng)};
    double theta = 0;
    const FittedCubic out = RotateToPrincipalFrame(in, &theta);
    EXPECT_EQ(out.h, 0.0);
    EXPECT_GE(out.a, out.b);
    const double cs = std::cos(theta), sn = std::sin(theta);
    for (int s = 0; s < 20; ++s) {
      const double uu = u(rng), vv = u(rng);
      const double x = cs * uu - sn * vv, y = sn * uu + cs * vv;
      worst = std::max(worst, std::abs(out.Evaluate(uu, vv) - in.Evaluate(x, y)));
    }
    // The eigenvalues of the quadratic part are a and b.
    Eigen::Matrix2d q;
    q << in.a, in.h / 2, in.h / 2, in.b;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(q);
    EXPECT_NEAR(out.a, eig.eigenvalues()[1], 1e-14);
    EXPECT_NEAR(out.b, eig.eigenvalues()[0], 1e-14);
  }
  std::printf("rotation to the principal frame: max |P'(u,v) - P(x,y)| %.3g\n", worst);
  EXPECT_LT(worst, 1e-13);
}

Eigen::MatrixX3d GridSamples(const Height& g, double l, int n) {
  Eigen::MatrixX3d pts(n * n, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = l * (-1 + 2.0 * i / (n - 1)), y = l * (-1 + 2.0 * j / (n - 1));
      pts.row(i * n + j) << x, y, g(x, y);
    }
  }
  return pts;
}

TEST(PanelMetric, FitRecoversCubics) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 1e-4);
  double worst_exact = 0, worst_noisy = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const FittedCubic truth{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng),
                            u(rng), u(rng)};
    const double l = 0.5 + 1.5 * (u(rng) + 1);
    Eigen::MatrixX3d pts =
        GridSamples([&](double x, double y) { return truth.Evaluate(x, y); }, l, 9);
    const FittedCubic fit = FitCubic(pts);
    const double e[10] = {fit.t0 - truth.t0, fit.t1 - truth.t1, fit.t2 - truth.t2,
                          fit.a - truth.a,   fit.h - truth.h,   fit.b - truth.b,
                          fit.c - truth.c,   fit.d - truth.d,   fit.e - truth.e,
                          fit.f - truth.f};
    for (double v : e) worst_exact = std::max(worst_exact, std::abs(v));
    for (int i = 0; i < pts.rows(); ++i) pts(i, 2) += noise(rng);
    const FittedCubic noisy = FitCubic(pts);
    // Compare as surfaces: RMS of the height difference over the domain.
    const double rms = std::sqrt(ShiftedL2(
        [&](double x, double y) { return noisy.Evaluate(x, y) - truth.Evaluate(x, y); }, l,
        GaussLegendre5()) / (4 * l * l));
    worst_noisy = std::max(worst_noisy, rms);
  }
  std::printf("cubic fit on 9x9 samples: max coefficient error %.3g exact, RMS height error "
              "%.3g with noise sigma 1e-4\n", worst_exact, worst_noisy);
  EXPECT_LT(worst_exact, 1e-11);
  EXPECT_LT(worst_noisy, 1e-4);

  // Too few points, or points on a line, are errors.
  EXPECT_THROW(FitCubic(Eigen::MatrixX3d::Zero(5, 3)), std::exception);
  Eigen::MatrixX3d line(20, 3);
  for (int i = 0; i < 20; ++i) line.row(i) << i, 2 * i, 1;
  EXPECT_THROW(FitCubic(line), std::exception);
}

TEST(PanelMetric, SegmentFitFindsThePrincipalCubic) {
  std::mt19937 rng(5);
  std::srand(5);  // Quaterniond::UnitRandom draws from std::rand
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0, worst_rel = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const double l = 1.0;
    PanelCubic truth = RandomCubic(rng, 0.05);  // a gently curved segment, sizes in metres
    const Eigen::MatrixX3d local =
        GridSamples([&](double x, double y) { return truth.Evaluate(x, y); }, l, 9);
    const Eigen::Matrix3d rot =
        Eigen::Quaterniond::UnitRandom().toRotationMatrix();  // uses std::rand: seed it
    const Eigen::Vector3d shift(u(rng) * 10, u(rng) * 10, u(rng) * 10);
    Eigen::MatrixX3d pts(local.rows(), 3), nrm(local.rows(), 3);
    for (int i = 0; i < local.rows(); ++i) {
      const double x = local(i, 0), y = local(i, 1);
      const Eigen::Vector3d grad(2 * truth.a * x + 3 * truth.c * x * x + 2 * truth.d * x * y +
                                     truth.e * y * y,
                                 2 * truth.b * y + truth.d * x * x + 2 * truth.e * x * y +
                                     3 * truth.f * y * y,
                                 0);
      pts.row(i) = (rot * local.row(i).transpose() + shift).transpose();
      nrm.row(i) = (rot * Eigen::Vector3d(-grad.x(), -grad.y(), 1).normalized()).transpose();
    }
    const SegmentCubic seg = FitSegmentCubic(pts, nrm);
    const double dist = PanelDistance(seg.cubic, truth, l);
    worst = std::max(worst, dist);
    worst_rel = std::max(worst_rel, dist / EmbedCubic(truth, l).norm());
    EXPECT_NEAR((seg.frame.axes.transpose() * seg.frame.axes - Eigen::Matrix3d::Identity())
                    .norm(), 0, 1e-12);
    EXPECT_NEAR(seg.frame.axes.determinant(), 1, 1e-12);
  }
  // Not exact: the frame is levelled at the surface point over the centroid, which differs
  // slightly from the cubic's own centre, and a cubic seen from a tilted frame is only a
  // cubic to third order.
  std::printf("segment fit from rotated samples: max 6D distance to the truth %.3g (%.3g of "
              "|P|)\n", worst, worst_rel);
  EXPECT_LT(worst_rel, 0.05);
}

// Height over the tangent plane at `origin` with frame `axes` of the implicit surface
// F(p) = 0, found by Newton along the frame's z axis from z = 0.
double ExactHeight(const std::function<double(const Eigen::Vector3d&)>& f,
                   const Eigen::Vector3d& origin, const Eigen::Matrix3d& axes, double x,
                   double y) {
  const Eigen::Vector3d base = origin + x * axes.col(0) + y * axes.col(1);
  double z = 0;
  for (int it = 0; it < 50; ++it) {
    const double h = 1e-6;
    const double v = f(base + z * axes.col(2));
    const double dv = (f(base + (z + h) * axes.col(2)) - f(base + (z - h) * axes.col(2))) / (2 * h);
    const double step = v / dv;
    z -= step;
    if (std::abs(step) < 1e-17) break;
  }
  return z;
}

// Taylor coefficients of a height field at 0 by central finite differences, step h.
FittedCubic TaylorByDifferences(const Height& g, double h) {
  auto gxx = [&](double x, double y) { return (g(x + h, y) - 2 * g(x, y) + g(x - h, y)) / (h * h); };
  auto gyy = [&](double x, double y) { return (g(x, y + h) - 2 * g(x, y) + g(x, y - h)) / (h * h); };
  FittedCubic t;
  t.t0 = g(0, 0);
  t.t1 = (g(h, 0) - g(-h, 0)) / (2 * h);
  t.t2 = (g(0, h) - g(0, -h)) / (2 * h);
  t.a = gxx(0, 0) / 2;
  t.b = gyy(0, 0) / 2;
  t.h = (g(h, h) - g(h, -h) - g(-h, h) + g(-h, -h)) / (4 * h * h);
  t.c = (g(2 * h, 0) - 2 * g(h, 0) + 2 * g(-h, 0) - g(-2 * h, 0)) / (2 * h * h * h) / 6;
  t.f = (g(0, 2 * h) - 2 * g(0, h) + 2 * g(0, -h) - g(0, -2 * h)) / (2 * h * h * h) / 6;
  t.d = (gxx(0, h) - gxx(0, -h)) / (2 * h) / 2;
  t.e = (gyy(h, 0) - gyy(-h, 0)) / (2 * h) / 2;
  return t;
}

double MaxCoefficientError(const FittedCubic& fd, const PanelCubic& p) {
  const double e[10] = {fd.t0, fd.t1, fd.t2, fd.h, fd.a - p.a, fd.b - p.b,
                        fd.c - p.c, fd.d - p.d, fd.e - p.e, fd.f - p.f};
  double worst = 0;
  for (double v : e) worst = std::max(worst, std::abs(v));
  return worst;
}

TEST(PanelMetric, CylinderTaylorCubicMatchesTheSurface) {
  for (double r : {0.5, 2.0, 25.0}) {
    // Axis along y through (0, 0, r): z towards the centre of curvature.
    auto f = [r](const Eigen::Vector3d& p) {
      return p.x() * p.x() + (p.z() - r) * (p.z() - r) - r * r;
    };
    const Height g = [&](double x, double y) {
      return ExactHeight(f, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), x, y);
    };
    const FittedCubic fd = TaylorByDifferences(g, 1e-3 * r);
    const double err = MaxCoefficientError(fd, CylinderCubic(r));
    std::printf("cylinder R = %g: a by differences %.12g, 1/(2R) = %.12g, max coefficient "
                "error %.3g\n", r, fd.a, 1 / (2 * r), err);
    EXPECT_LT(err, 1e-6 / r);
  }
}

TEST(PanelMetric, TorusTaylorCubicMatchesTheSurface) {
  struct Case { double r1, r2, sigma; };
  for (const Case& t : {Case{1.0, 3.0, 0.3}, Case{1.0, 3.0, 1.0}, Case{2.0, 5.0, M_PI / 2},
                        Case{1.5, 4.0, 2.2}, Case{0.7, 2.0, -0.8}, Case{1.0, 2.5, 2.9}}) {
    const double big_r = t.r2 + t.r1 * std::cos(t.sigma);
    const double cs = std::cos(t.sigma), sn = std::sin(t.sigma);
    auto f = [&t](const Eigen::Vector3d& p) {
      const double rho = std::hypot(p.x(), p.y()) - t.r2;
      return rho * rho + p.z() * p.z() - t.r1 * t.r1;
    };
    const Eigen::Vector3d centre(big_r, 0, t.r1 * sn);
    const Eigen::Vector3d outward(cs, 0, sn), to_outer(sn, 0, -cs), parallel(0, 1, 0);
    const double scale = 1e-3 * std::min(t.r1, std::abs(big_r));

    // Our frame: x towards the outer equator, y against the parallel, z inward.
    Eigen::Matrix3d ours;
    ours << to_outer, -parallel, -outward;
    ASSERT_NEAR(ours.determinant(), 1, 1e-12);
    const FittedCubic fd = TaylorByDifferences(
        [&](double x, double y) { return ExactHeight(f, centre, ours, x, y); }, scale);
    const PanelCubic p = TorusCubic(t.r1, t.r2, t.sigma);
    const double err = MaxCoefficientError(fd, p);

    // The printed B.1: x towards the outer equator, y along the parallel, z outward.
    Eigen::Matrix3d printed_frame;
    printed_frame << to_outer, parallel, outward;
    ASSERT_NEAR(printed_frame.determinant(), 1, 1e-12);
    const FittedCubic fd_b1 = TaylorByDifferences(
        [&](double x, double y) { return ExactHeight(f, centre, printed_frame, x, y); }, scale);
    const PanelCubic b1{-0.5 / t.r1, -0.5 * cs / big_r, 0, 0,
                        -0.5 * t.r2 * sn / (big_r * big_r * t.r1), 0};
    const double err_b1 = MaxCoefficientError(fd_b1, b1);
    std::printf("torus R1 = %g R2 = %g sigma = %g: differences a %.9f b %.9f e %.9f (c %.1e "
                "d %.1e f %.1e); ours a %.9f b %.9f e %.9f, error %.2g; printed B.1 frame e "
                "%.9f vs -R2 sin/(2R^2R1) %.9f, error %.2g\n",
                t.r1, t.r2, t.sigma, fd.a, fd.b, fd.e, fd.c, fd.d, fd.f, p.a, p.b, p.e, err,
                fd_b1.e, b1.e, err_b1);
    EXPECT_LT(err, 1e-5);
    EXPECT_LT(err_b1, 1e-5);
  }
}

TEST(PanelMetric, KdTreeQueryEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int total = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const double l = 0.5 + u(rng);
    std::vector<PanelCubic> molds;
    for (int m = 0; m < 300; ++m) molds.push_back(RandomCubic(rng, 0.2));
    molds.push_back(molds[3]);  // a duplicate: found twice, as two molds
    const PanelMetricIndex index(molds, l);
    for (int q = 0; q < 40; ++q) {
      const PanelCubic seg = RandomCubic(rng, 0.2);
      const double radius = 0.005 + 0.04 * u(rng);
      const auto found = index.Query(seg, radius);
      std::vector<std::pair<double, int>> brute;
      for (int m = 0; m < static_cast<int>(molds.size()); ++m) {
        const double d = PanelDistance(seg, molds[m], l);
        if (d <= radius) brute.push_back({d, m});
      }
      std::sort(brute.begin(), brute.end());
      ASSERT_EQ(found.size(), brute.size());
      for (size_t k = 0; k < found.size(); ++k) {
        EXPECT_EQ(found[k].mold, brute[k].second);
        EXPECT_NEAR(found[k].distance, brute[k].first, 1e-14);
        EXPECT_NEAR((EmbedCubic(seg, l) -
                     EmbedCubic(SymmetricVariants(molds[found[k].mold])[found[k].variant], l))
                        .norm(),
                    found[k].distance, 1e-14);
      }
      total += static_cast<int>(found.size());
    }
    // A mold's own cubic is found at distance 0 even with radius 0.
    const auto self = index.Query(molds[10], 0.0);
    ASSERT_FALSE(self.empty());
    EXPECT_EQ(self[0].mold, 10);
  }
  std::printf("kd-tree vs brute force: 200 queries over 301 molds, %d matches, all equal\n",
              total);
  EXPECT_GT(total, 100);
  EXPECT_TRUE(PanelMetricIndex({}, 1.0).Query(PanelCubic{}, 1.0).empty());
  EXPECT_THROW(PanelMetricIndex({}, 0.0), std::exception);
}

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<int> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) { return v[i] < v[j]; });
  std::vector<double> r(v.size());
  for (size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k);
  return r;
}

double Pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

TEST(PanelMetric, DistanceRanksLikeTheTrueHeightDifference) {
  std::mt19937 rng(8);
  const double l = 0.8;
  const Rule rule = Midpoint(120);
  std::vector<double> metric, truth;
  double worst_rel = 0;
  for (int pair = 0; pair < 300; ++pair) {
    const PanelCubic pi = RandomCubic(rng), pj = RandomCubic(rng);
    // The true distance: RMS over the domain of Pi minus the transformed polynomial Pj after
    // the best shift, best of the 8 symmetries, by evaluating Pj itself.
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
      const double e = ShiftedL2(
          [&](double x, double y) { return pi.Evaluate(x, y) - VariantByEvaluation(pj, k, x, y); },
          l, rule);
      best = std::min(best, std::sqrt(std::max(e, 0.0) / (4 * l * l)));
    }
    const double d = PanelDistance(pi, pj, l);
    metric.push_back(d);
    truth.push_back(best);
    worst_rel = std::max(worst_rel, std::abs(d - best) / best);
  }
  const double spearman = Pearson(Ranks(metric), Ranks(truth));
  std::printf("300 random pairs: Spearman rank correlation of the 6D distance with the true L2 "
              "height difference %.6f, max relative difference %.3g (midpoint 120x120)\n",
              spearman, worst_rel);
  EXPECT_GT(spearman, 0.999);
  EXPECT_LT(worst_rel, 1e-3);
}

}  // namespace
}  // namespace formwork
