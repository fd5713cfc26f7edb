// SPDX-License-Identifier: MIT
// Rendering a photo on its deformed triangulation (thesis 3.5). Each triangle is scan-converted
// on the supersample grid of the output; a sample takes the photo colour at the same
// barycentric position of the rest triangle (one affine map per triangle). The output is cut
// into bands of rows processed in parallel, each band owning its rows of the accumulators, so
// no locks are needed.
#include "formwork/image_warp.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"

namespace formwork {

namespace {

constexpr int kMaxOutputSide = 1 << 14;
constexpr int kBandRows = 8;                         // output pixel rows per parallel task
constexpr std::int64_t kMaxMaskCells = 1 << 24;      // bound on the kCropValid coverage mask
constexpr const char* kWhere = "WarpImage";

// One deformed triangle in some output frame, positively oriented there:
// (p1 - p0) x (p2 - p0) > 0 with x right and y down. `photo = r0 + m * (q - p0)` maps a point q
// of the triangle to the photo point with the same barycentric coordinates in the rest triangle.
struct FramedTriangle {
  std::array<Eigen::Vector2d, 3> p;
  Eigen::Vector2d r0;
  Eigen::Matrix2d m;
  double min_x, max_x, min_y, max_y;
};

// A triangle edge as an edge function evaluated from its lexicographically smaller endpoint.
// Two triangles sharing an edge then compute bitwise opposite values at every point, and the
// tie rule (`include_zero`, true for exactly one of the two traversal directions) gives a
// sample lying exactly on the edge to exactly one of them: no seams, no double counting.
struct EdgeFunction {
  double ax, ay, dx, dy;  // base point and direction b - a of the canonical edge
  double sign;            // +1 if the triangle runs a -> b
  bool include_zero;

  EdgeFunction(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    const bool forward = from.x() < to.x() || (from.x() == to.x() && from.y() <= to.y());
    const Eigen::Vector2d& a = forward ? from : to;
    const Eigen::Vector2d& b = forward ? to : from;
    ax = a.x();
    ay = a.y();
    dx = b.x() - a.x();
    dy = b.y() - a.y();
    sign = forward ? 1.0 : -1.0;
    const double ty = sign * dy, tx = sign * dx;  // traversal direction, exact
    include_zero = ty > 0 || (ty == 0 && tx < 0);
  }
  double RowTerm(double y) const { return dx * (y - ay); }
  double Value(double row_term, double x) const { return sign * (row_term - dy * (x - ax)); }
};

// Calls `visit_row(j, y, i_first, i_last)` for every row j in [row_begin, row_end) of the grid
// of points ((i + start) * step, (j + start) * step), i in [0, columns), where the points
// i_first..i_last (a non-empty run) are inside the triangle. `closed` counts points on any edge
// as inside (the coverage mask); otherwise the tie rule decides. Each edge function is monotone
// in x even in floating point, so the inside points of a row form one run: a conservative span
// from the three edges is narrowed by exact tests at its two ends only.
template <typename VisitRow>
void ScanTriangle(const FramedTriangle& t, double start, double step, int columns,
                  int row_begin, int row_end, bool closed, VisitRow&& visit_row) {
  const std::array<EdgeFunction, 3> edges = {EdgeFunction(t.p[0], t.p[1]),
                                             EdgeFunction(t.p[1], t.p[2]),
                                             EdgeFunction(t.p[2], t.p[0])};
  const double inverse_step = 1.0 / step;
  // Conservative grid indices, one point beyond the nearest one on each side (so rounding in
  // the span cannot lose a point); the tests at the ends of each run make them exact.
  // ceil and floor by truncation: without SSE4.1 std::ceil is a library call.
  auto index_at_or_after = [&](double coordinate, int lo, int hi) {
    const double index = std::clamp(coordinate * inverse_step - start, lo - 2.0, hi + 2.0);
    const int truncated = static_cast<int>(index);
    return std::clamp(truncated + (truncated < index) - 1, lo, hi);
  };
  auto index_at_or_before = [&](double coordinate, int lo, int hi) {
    const double index = std::clamp(coordinate * inverse_step - start, lo - 2.0, hi + 2.0);
    const int truncated = static_cast<int>(index);
    return std::clamp(truncated - (truncated > index) + 1, lo, hi);
  };
  const std::array<bool, 3> accept_zero = {closed || edges[0].include_zero,
                                           closed || edges[1].include_zero,
                                           closed || edges[2].include_zero};
  std::array<double, 3> inverse_slopes;
  for (int k = 0; k < 3; ++k) {
    const double slope = edges[k].sign * edges[k].dy;
    inverse_slopes[k] = slope != 0 ? 1.0 / slope : 0.0;
  }
  const int j0 = index_at_or_after(t.min_y, row_begin, row_end);
  const int j1 = index_at_or_before(t.max_y, row_begin - 1, row_end - 1);
  const int i_lo = index_at_or_after(t.min_x, 0, columns);
  const int i_hi = index_at_or_before(t.max_x, -1, columns - 1);
  for (int j = j0; j <= j1; ++j) {
    const double y = (j + start) * step;
    std::array<double, 3> row_terms;
    double x_lo = t.min_x, x_hi = t.max_x;
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      const EdgeFunction& e = edges[k];
      row_terms[k] = e.RowTerm(y);
      // Value(x) = sign * row_term - sign * dy * (x - ax) >= 0.
      const double level = e.sign * row_terms[k];
      if (inverse_slopes[k] > 0) {
        x_hi = std::min(x_hi, e.ax + level * inverse_slopes[k]);
      } else if (inverse_slopes[k] < 0) {
        x_lo = std::max(x_lo, e.ax + level * inverse_slopes[k]);
      } else if (level < 0) {
        empty = true;
      }
    }
    if (empty || !(x_lo <= x_hi + step)) continue;
    int i0 = std::max(i_lo, index_at_or_after(x_lo, 0, columns));
    int i1 = std::min(i_hi, index_at_or_before(x_hi, -1, columns - 1));
    auto inside = [&](int i) {
      const double x = (i + start) * step;
      const double v0 = edges[0].Value(row_terms[0], x), v1 = edges[1].Value(row_terms[1], x),
                   v2 = edges[2].Value(row_terms[2], x);
      // Bitwise, not short-circuit: the outcome is hard to predict near edges.
      return ((v0 > 0) | ((v0 == 0) & accept_zero[0])) & ((v1 > 0) | ((v1 == 0) & accept_zero[1])) &
             ((v2 > 0) | ((v2 == 0) & accept_zero[2]));
    };
    while (i0 <= i1 && !inside(i0)) ++i0;
    while (i1 >= i0 && !inside(i1)) --i1;
    if (i0 <= i1) visit_row(j, y, i0, i1);
  }
}

std::uint8_t ToByte(float value) {
  return static_cast<std::uint8_t>(std::clamp(value, 0.0f, 255.0f) + 0.5f);
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The triangles whose deformed orientation agrees with the rest one, indexed into `faces`.
struct ValidTriangles {
  std::vector<int> faces;
  std::vector<bool> flipped;  // deformed (and rest) area negative: render with two corners swapped
  Eigen::Vector2d min = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d max = -Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
};

ValidTriangles FindValidTriangles(const Positions& rest, const Positions& deformed,
                                  const FaceIndices& faces) {
  ValidTriangles valid;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    std::array<Eigen::Vector2d, 3> r, d;
    for (int k = 0; k < 3; ++k) {
      r[k] = rest.row(faces(f, k)).head<2>().transpose();
      d[k] = deformed.row(faces(f, k)).head<2>().transpose();
    }
    const double rest_area = Cross(r[1] - r[0], r[2] - r[0]);
    const double deformed_area = Cross(d[1] - d[0], d[2] - d[0]);
    if (!(rest_area * deformed_area > 0)) continue;  // zero, inverted (or NaN)
    valid.faces.push_back(static_cast<int>(f));
    valid.flipped.push_back(deformed_area < 0);
    for (const auto& p : d) {
      valid.min = valid.min.cwiseMin(p);
      valid.max = valid.max.cwiseMax(p);
    }
  }
  return valid;
}

std::vector<FramedTriangle> FrameTriangles(const Positions& rest, const Positions& deformed,
                                           const FaceIndices& faces, const ValidTriangles& valid,
                                           const ImageFrame& frame) {
  std::vector<FramedTriangle> triangles;
  triangles.reserve(valid.faces.size());
  for (size_t v = 0; v < valid.faces.size(); ++v) {
    const int f = valid.faces[v];
    std::array<int, 3> corner = {faces(f, 0), faces(f, 1), faces(f, 2)};
    if (valid.flipped[v]) std::swap(corner[1], corner[2]);
    FramedTriangle t;
    std::array<Eigen::Vector2d, 3> r;
    for (int k = 0; k < 3; ++k) {
      t.p[k] = frame.scale * deformed.row(corner[k]).head<2>().transpose() + frame.offset;
      r[k] = rest.row(corner[k]).head<2>().transpose();
    }
    Eigen::Matrix2d d_mat, r_mat;
    d_mat << t.p[1] - t.p[0], t.p[2] - t.p[0];
    r_mat << r[1] - r[0], r[2] - r[0];
    // Scaling can underflow the area of a sliver; such a triangle covers no sample anyway.
    if (!(Cross(t.p[1] - t.p[0], t.p[2] - t.p[0]) > 0)) continue;
    t.r0 = r[0];
    t.m = r_mat * d_mat.inverse();
    if (!t.m.allFinite()) continue;
    t.min_x = std::min({t.p[0].x(), t.p[1].x(), t.p[2].x()});
    t.max_x = std::max({t.p[0].x(), t.p[1].x(), t.p[2].x()});
    t.min_y = std::min({t.p[0].y(), t.p[1].y(), t.p[2].y()});
    t.max_y = std::max({t.p[0].y(), t.p[1].y(), t.p[2].y()});
    triangles.push_back(t);
  }
  return triangles;
}

// Per band of kBandRows output rows, the triangles that may touch it.
std::vector<std::vector<int>> BinTriangles(const std::vector<FramedTriangle>& triangles,
                                           int width, int height) {
  const int bands = (height + kBandRows - 1) / kBandRows;
  std::vector<std::vector<int>> binned(bands);
  for (size_t t = 0; t < triangles.size(); ++t) {
    const FramedTriangle& tri = triangles[t];
    if (tri.max_x < 0 || tri.min_x > width || tri.max_y < 0 || tri.min_y > height) continue;
    const int b0 = static_cast<int>(std::clamp(std::floor(tri.min_y / kBandRows), 0.0,
                                               bands - 1.0));
    const int b1 = static_cast<int>(std::clamp(std::floor(tri.max_y / kBandRows), 0.0,
                                               bands - 1.0));
    for (int b = b0; b <= b1; ++b) binned[b].push_back(static_cast<int>(t));
  }
  return binned;
}

struct Rectangle {
  int x = 0, y = 0, width = 0, height = 0;
  std::int64_t area() const { return static_cast<std::int64_t>(width) * height; }
};

// The maximal-area rectangle of true cells (row-major `columns x rows`): per row, the heights of
// the runs of true cells ending there form a histogram whose largest rectangle a stack of
// increasing heights finds in linear time. O(columns * rows) in all.
Rectangle LargestTrueRectangle(const std::vector<std::uint8_t>& cells, int columns, int rows) {
  std::vector<int> heights(columns, 0);
  std::vector<int> stack;
  stack.reserve(columns + 1);
  Rectangle best;
  for (int row = 0; row < rows; ++row) {
    for (int c = 0; c < columns; ++c) {
      heights[c] = cells[static_cast<size_t>(row) * columns + c] ? heights[c] + 1 : 0;
    }
    stack.clear();
    for (int c = 0; c <= columns; ++c) {
      const int h = c < columns ? heights[c] : 0;
      while (!stack.empty() && heights[stack.back()] >= h) {
        const int height = heights[stack.back()];
        stack.pop_back();
        const int left = stack.empty() ? 0 : stack.back() + 1;
        const Rectangle candidate{left, row - height + 1, c - left, height};
        if (candidate.area() > best.area()) best = candidate;
      }
      stack.push_back(c);
    }
  }
  return best;
}

// The largest axis-aligned rectangle, in deformed coordinates, fully inside the deformed domain,
// found on a mask of cells of 1 / mask_scale deformed units: a cell counts when its four corners
// are in the (closed) domain. Returns false if no cell qualifies.
bool LargestCoveredRectangle(const Positions& rest, const Positions& deformed,
                             const FaceIndices& faces, const ValidTriangles& valid,
                             double mask_scale, Eigen::AlignedBox2d* rectangle) {
  ImageFrame mask_frame;
  mask_frame.scale = mask_scale;
  mask_frame.offset = -mask_scale * valid.min;
  const Eigen::Vector2d extent = mask_scale * (valid.max - valid.min);
  const int columns = std::max(1, static_cast<int>(std::ceil(extent.x())));
  const int rows = std::max(1, static_cast<int>(std::ceil(extent.y())));
  const std::vector<FramedTriangle> triangles =
      FrameTriangles(rest, deformed, faces, valid, mask_frame);
  // Corner (i, j) of the lattice is the point (i, j) of the mask frame.
  std::vector<std::uint8_t> corners(static_cast<size_t>(columns + 1) * (rows + 1), 0);
  const std::vector<std::vector<int>> bands = BinTriangles(triangles, columns + 1, rows + 1);
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(bands.size()), 1),
                    [&](const tbb::blocked_range<int>& range) {
    for (int b = range.begin(); b < range.end(); ++b) {
      const int row_begin = b * kBandRows, row_end = std::min(rows + 1, row_begin + kBandRows);
      for (int index : bands[b]) {
        ScanTriangle(triangles[index], 0.0, 1.0, columns + 1, row_begin, row_end,
                     /*closed=*/true, [&](int j, double, int i0, int i1) {
          std::memset(&corners[static_cast<size_t>(j) * (columns + 1) + i0], 1, i1 - i0 + 1);
        });
      }
    }
  });
  std::vector<std::uint8_t> cells(static_cast<size_t>(columns) * rows);
  tbb::parallel_for(tbb::blocked_range<int>(0, rows, 32), [&](const tbb::blocked_range<int>& range) {
    for (int j = range.begin(); j < range.end(); ++j) {
      const std::uint8_t* top = &corners[static_cast<size_t>(j) * (columns + 1)];
      const std::uint8_t* bottom = top + columns + 1;
      std::uint8_t* cell = &cells[static_cast<size_t>(j) * columns];
      for (int i = 0; i < columns; ++i) cell[i] = top[i] & top[i + 1] & bottom[i] & bottom[i + 1];
    }
  });
  const Rectangle best = LargestTrueRectangle(cells, columns, rows);
  if (best.area() == 0) return false;
  const Eigen::Vector2d corner0(best.x, best.y), corner1(best.x + best.width, best.y + best.height);
  *rectangle = Eigen::AlignedBox2d(valid.min + corner0 / mask_scale,
                                   valid.min + corner1 / mask_scale);
  return true;
}

// Output size and frame showing `rectangle` (deformed coordinates) with no gaps.
void FrameCrop(const Eigen::AlignedBox2d& rectangle, const ImageWarpOptions& options,
               const Image& photo, int* width, int* height, ImageFrame* frame) {
  const Eigen::Vector2d size = rectangle.sizes();
  const double aspect = size.x() / size.y();
  int w = options.width, h = options.height;
  if (w == 0 && h == 0) {
    // The largest size of the crop's aspect within the photo's size.
    if (photo.width > photo.height * aspect) {
      h = photo.height;
    } else {
      w = photo.width;
    }
  }
  auto bounded = [](double value) {
    return static_cast<int>(std::clamp(std::round(value), 1.0, static_cast<double>(kMaxOutputSide)));
  };
  if (h == 0) h = bounded(w / aspect);
  if (w == 0) w = bounded(h * aspect);
  *width = w;
  *height = h;
  // Cover: the larger of the two scales, so the output lies inside the rectangle on both axes.
  frame->scale = std::max(w / size.x(), h / size.y());
  frame->offset = Eigen::Vector2d(w, h) / 2 - frame->scale * rectangle.center();
}

// What the compose step needs besides the accumulated samples.
struct Composition {
  int supersampling = 1;
  Eigen::Vector4f background = Eigen::Vector4f::Zero();
};

// Rendering proper, for a photo of `C` channels. Per band of rows: accumulate the supersamples
// of its triangles in band-local sums (cache resident), record what each pixel centre samples,
// then compose the band's pixels into `staged` (the colour channels plus alpha). Returns whether
// every supersample of every pixel was covered.
template <int C>
bool Render(const Image& photo, const std::vector<FramedTriangle>& triangles, int width,
            int height, const Composition& composition, std::vector<std::uint8_t>* staged,
            Eigen::MatrixXf* source_x, Eigen::MatrixXf* source_y) {
  constexpr bool kPhotoAlpha = C == 2 || C == 4;
  constexpr int kColour = kPhotoAlpha ? C - 1 : C;
  // Texels as 4 floats whatever C is: one bilinear tap is then one SIMD load and the lerps are
  // vector operations (Eigen maps Array4f onto SSE / NEON), about 3 times faster than scalar.
  const int pw = photo.width, ph = photo.height;
  std::vector<Eigen::Array4f> texels(static_cast<size_t>(pw) * ph, Eigen::Array4f::Zero());
  tbb::parallel_for(tbb::blocked_range<int>(0, ph, 16), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < pw; ++x) {
        const std::uint8_t* p = &photo.pixels[(static_cast<size_t>(y) * pw + x) * C];
        Eigen::Array4f& t = texels[static_cast<size_t>(y) * pw + x];
        for (int c = 0; c < C; ++c) t[c] = p[c];
      }
    }
  });
  const float max_u = pw - 1.0f, max_v = ph - 1.0f;
  // Interior: every sample's photo point (inside the rest triangle, up to rounding) has
  // u = x - 0.5 in [0, pw - 1) and v likewise, with a margin of 1e-3 px for rounding.
  std::vector<std::uint8_t> interior(triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    const FramedTriangle& t = triangles[i];
    double lo_x = t.r0.x(), hi_x = lo_x, lo_y = t.r0.y(), hi_y = lo_y;
    for (int k = 1; k < 3; ++k) {
      const Eigen::Vector2d r = t.r0 + t.m * (t.p[k] - t.p[0]);
      lo_x = std::min(lo_x, r.x());
      hi_x = std::max(hi_x, r.x());
      lo_y = std::min(lo_y, r.y());
      hi_y = std::max(hi_y, r.y());
    }
    constexpr double kMargin = 1e-3;
    interior[i] = lo_x >= 0.5 + kMargin && hi_x <= pw - 1.5 - kMargin && lo_y >= 0.5 + kMargin &&
                  hi_y <= ph - 1.5 - kMargin;
  }
  const std::vector<std::vector<int>> bands = BinTriangles(triangles, width, height);
  const int s = composition.supersampling;
  const double step = 1.0 / s;
  const float samples_per_pixel = static_cast<float>(s * s);
  std::vector<int> pixel_of_sample(static_cast<size_t>(std::max(width, height)) * s);
  for (size_t i = 0; i < pixel_of_sample.size(); ++i) pixel_of_sample[i] = static_cast<int>(i) / s;
  const float background_alpha = composition.background[3] / 255.0f;
  std::array<float, 3> background_colour;
  for (int c = 0; c < 3; ++c) background_colour[c] = composition.background[kColour == 1 ? 0 : c];
  std::atomic<bool> full{true};

  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(bands.size()), 1),
                    [&](const tbb::blocked_range<int>& range) {
    // Per pixel of the band: the sums of the samples' channels, and their count.
    std::vector<Eigen::Array4f> sums(static_cast<size_t>(kBandRows) * width);
    std::vector<float> counts(static_cast<size_t>(kBandRows) * width);
    for (int b = range.begin(); b < range.end(); ++b) {
      const int row_begin = b * kBandRows, row_end = std::min(height, row_begin + kBandRows);
      std::fill(sums.begin(), sums.end(), Eigen::Array4f::Zero());
      std::fill(counts.begin(), counts.end(), 0.0f);
      for (int index : bands[b]) {
        const FramedTriangle& t = triangles[index];
        // Along a row of samples the photo point moves by m.col(0) * step per sample.
        const double m00 = t.m(0, 0), m10 = t.m(1, 0);
        ScanTriangle(t, 0.5, step, width * s, row_begin * s, row_end * s, /*closed=*/false,
                     [&](int j, double y, int i0, int i1) {
          const double x0 = (i0 + 0.5) * step;
          double sx = t.r0.x() + m00 * (x0 - t.p[0].x()) + t.m(0, 1) * (y - t.p[0].y());
          double sy = t.r0.y() + m10 * (x0 - t.p[0].x()) + t.m(1, 1) * (y - t.p[0].y());
          const double dsx = m00 * step, dsy = m10 * step;
          const size_t row = static_cast<size_t>(pixel_of_sample[j] - row_begin) * width;
          Eigen::Array4f* row_sums = &sums[row];
          float* row_counts = &counts[row];
          if (interior[index]) {
            // All four taps inside the photo: no clamping, fixed tap offsets.
            for (int i = i0; i <= i1; ++i, sx += dsx, sy += dsy) {
              const float u = static_cast<float>(sx) - 0.5f, v = static_cast<float>(sy) - 0.5f;
              const int tx = static_cast<int>(u), ty = static_cast<int>(v);
              const float fx = u - tx, fy = v - ty;
              const Eigen::Array4f* a = &texels[static_cast<size_t>(ty) * pw + tx];
              const Eigen::Array4f top = a[0] + fx * (a[1] - a[0]);
              const Eigen::Array4f bottom = a[pw] + fx * (a[pw + 1] - a[pw]);
              const int pixel = pixel_of_sample[i];
              row_sums[pixel] += top + fy * (bottom - top);
              row_counts[pixel] += 1.0f;
            }
            return;
          }
          for (int i = i0; i <= i1; ++i, sx += dsx, sy += dsy) {
            // Bilinear, clamped to the border.
            const float u = std::min(std::max(static_cast<float>(sx) - 0.5f, 0.0f), max_u);
            const float v = std::min(std::max(static_cast<float>(sy) - 0.5f, 0.0f), max_v);
            const int tx = static_cast<int>(u), ty = static_cast<int>(v);
            const size_t dx = tx < pw - 1 ? 1 : 0;
            const size_t dy = ty < ph - 1 ? static_cast<size_t>(pw) : 0;
            const float fx = u - tx, fy = v - ty;
            const Eigen::Array4f* a = &texels[static_cast<size_t>(ty) * pw + tx];
            const Eigen::Array4f top = a[0] + fx * (a[dx] - a[0]);
            const Eigen::Array4f bottom = a[dy] + fx * (a[dy + dx] - a[dy]);
            const int pixel = pixel_of_sample[i];
            row_sums[pixel] += top + fy * (bottom - top);
            row_counts[pixel] += 1.0f;
          }
        });
        // Pixel centres: a centre on the domain's border counts as covered (closed test).
        ScanTriangle(t, 0.5, 1.0, width, row_begin, row_end, /*closed=*/true,
                     [&](int j, double y, int i0, int i1) {
          for (int i = i0; i <= i1; ++i) {
            const double x = i + 0.5;
            (*source_x)(j, i) = static_cast<float>(t.r0.x() + t.m(0, 0) * (x - t.p[0].x()) +
                                                   t.m(0, 1) * (y - t.p[0].y()));
            (*source_y)(j, i) = static_cast<float>(t.r0.y() + t.m(1, 0) * (x - t.p[0].x()) +
                                                   t.m(1, 1) * (y - t.p[0].y()));
          }
        });
      }
      // Compose: a pixel mixes its covered samples and background samples, weighted by alpha,
      // as if each supersample were either photo or background.
      bool band_full = true;
      for (int y = row_begin; y < row_end; ++y) {
        const size_t row = static_cast<size_t>(y - row_begin) * width;
        std::uint8_t* target = &(*staged)[static_cast<size_t>(y) * width * (kColour + 1)];
        for (int x = 0; x < width; ++x, target += kColour + 1) {
          const Eigen::Array4f& sum = sums[row + x];
          const float count = counts[row + x];
          if (!kPhotoAlpha && count == samples_per_pixel) {  // the common case
            const Eigen::Array4f mean = sum * (1.0f / samples_per_pixel);
            for (int c = 0; c < kColour; ++c) target[c] = ToByte(mean[c]);
            target[kColour] = 255;
            continue;
          }
          band_full = band_full && count >= samples_per_pixel;
          const float covered = std::min(count / samples_per_pixel, 1.0f);
          const float inverse = count > 0 ? 1.0f / count : 0.0f;
          const float photo_a = kPhotoAlpha ? sum[C - 1] * inverse * (1.0f / 255) : 1.0f;
          const float photo_weight = covered * photo_a;
          const float background_weight = (1 - covered) * background_alpha;
          const float alpha = photo_weight + background_weight;
          for (int c = 0; c < kColour; ++c) {
            const float mean = sum[c] * inverse;
            float value;
            if (alpha > 0) {
              value = (photo_weight * mean + background_weight * background_colour[c]) / alpha;
            } else {
              value = count > 0 ? mean : background_colour[c];
            }
            target[c] = ToByte(value);
          }
          target[kColour] = ToByte(255.0f * alpha);
        }
      }
      if (!band_full) full.store(false, std::memory_order_relaxed);
    }
  });
  return full.load();
}

void CheckInputs(const Image& photo, const Positions& rest, const Positions& deformed,
                 const FaceIndices& faces, const ImageWarpOptions& options) {
  if (photo.empty() || photo.width < 1 || photo.height < 1) {
    throw Error(kWhere, "the photo is empty");
  }
  if (photo.channels < 1 || photo.channels > 4 ||
      photo.pixels.size() != static_cast<size_t>(photo.width) * photo.height * photo.channels) {
    throw Error(kWhere, fmt::format("the photo has {} values for {}x{} pixels of {} channels",
                                    photo.pixels.size(), photo.width, photo.height,
                                    photo.channels));
  }
  if (rest.rows() != deformed.rows()) {
    throw Error(kWhere, fmt::format("{} rest positions but {} deformed positions", rest.rows(),
                                    deformed.rows()));
  }
  if (faces.rows() == 0) throw Error(kWhere, "the mesh has no faces");
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (faces(f, k) < 0 || faces(f, k) >= rest.rows()) {
        throw Error(kWhere, fmt::format("face {} references vertex {}, but there are {} vertices",
                                        f, faces(f, k), rest.rows()));
      }
    }
  }
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    if (!rest.row(v).head<2>().allFinite()) {
      throw Error(kWhere, fmt::format("rest vertex {} is not finite", v));
    }
    if (!deformed.row(v).head<2>().allFinite()) {
      throw Error(kWhere, fmt::format("deformed vertex {} is not finite", v));
    }
  }
  if (options.width < 0 || options.height < 0 || options.width > kMaxOutputSide ||
      options.height > kMaxOutputSide) {
    throw Error(kWhere, fmt::format("output size {}x{} is outside [0, {}]", options.width,
                                    options.height, kMaxOutputSide));
  }
  if (options.supersampling < 1 || options.supersampling > 8) {
    throw Error(kWhere, fmt::format("supersampling {} is outside [1, 8]", options.supersampling));
  }
  for (int c = 0; c < 4; ++c) {
    if (!(options.background[c] >= 0 && options.background[c] <= 255)) {
      throw Error(kWhere, fmt::format("background value {} is outside [0, 255]",
                                      options.background[c]));
    }
  }
}

}  // namespace

ImageWarp WarpImage(const Image& photo, const Positions& rest, const Positions& deformed,
                    const FaceIndices& faces, const ImageWarpOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  CheckInputs(photo, rest, deformed, faces, options);
  const ValidTriangles valid = FindValidTriangles(rest, deformed, faces);
  if (valid.faces.empty()) {
    throw Error(kWhere, fmt::format("all {} triangles have zero or inverted deformed area",
                                    faces.rows()));
  }

  ImageWarp warp;
  int width = options.width > 0 ? options.width : photo.width;
  int height = options.height > 0 ? options.height : photo.height;
  const Eigen::Vector2d extent = valid.max - valid.min;
  switch (options.framing) {
    case ImageFraming::kKeepSize:
      break;
    case ImageFraming::kFitAll: {
      warp.frame.scale = std::min(width / extent.x(), height / extent.y());
      warp.frame.offset = Eigen::Vector2d(width, height) / 2 -
                          warp.frame.scale * (valid.min + valid.max) / 2;
      break;
    }
    case ImageFraming::kCropValid: {
      // A coarse mask (a quarter of the resolution that fits the whole domain into the output)
      // finds the crop roughly, hence the output scale; the mask at that scale, where its cells
      // are output pixels (within the cap on its size), finds it exactly.
      const double max_mask_scale =
          std::sqrt(static_cast<double>(kMaxMaskCells) / (extent.x() * extent.y()));
      double mask_scale =
          std::min(0.25 * std::min(width / extent.x(), height / extent.y()), max_mask_scale);
      Eigen::AlignedBox2d rectangle;
      for (int pass = 0; pass < 2; ++pass) {
        if (!LargestCoveredRectangle(rest, deformed, faces, valid, mask_scale, &rectangle)) {
          if (pass == 0) {  // too coarse to hold a cell: go straight to the output resolution
            mask_scale = std::min(4 * mask_scale, max_mask_scale);
            continue;
          }
          throw Error(kWhere, "kCropValid: the deformed domain covers no axis-aligned rectangle "
                              "of at least one mask cell");
        }
        FrameCrop(rectangle, options, photo, &width, &height, &warp.frame);
        if (pass == 1) break;
        mask_scale = std::min(warp.frame.scale, max_mask_scale);
      }
      break;
    }
  }

  const std::vector<FramedTriangle> triangles =
      FrameTriangles(rest, deformed, faces, valid, warp.frame);
  const int channels = photo.channels;
  const bool photo_alpha = channels == 2 || channels == 4;
  const int colour_channels = photo_alpha ? channels - 1 : channels;
  const size_t num_pixels = static_cast<size_t>(width) * height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  warp.source_x = Eigen::MatrixXf::Constant(height, width, nan);
  warp.source_y = Eigen::MatrixXf::Constant(height, width, nan);
  Composition composition;
  composition.supersampling = options.supersampling;
  composition.background = options.background;
  std::vector<std::uint8_t> staged(num_pixels * (colour_channels + 1));
  bool full = false;
  switch (channels) {
    case 1: full = Render<1>(photo, triangles, width, height, composition, &staged, &warp.source_x, &warp.source_y); break;
    case 2: full = Render<2>(photo, triangles, width, height, composition, &staged, &warp.source_x, &warp.source_y); break;
    case 3: full = Render<3>(photo, triangles, width, height, composition, &staged, &warp.source_x, &warp.source_y); break;
    default: full = Render<4>(photo, triangles, width, height, composition, &staged, &warp.source_x, &warp.source_y); break;
  }
  Image& out = warp.image;
  out.width = width;
  out.height = height;
  const bool keep_alpha = photo_alpha || (!full && options.background[3] < 255);
  if (keep_alpha) {
    out.channels = colour_channels + 1;
    out.pixels = std::move(staged);
  } else {
    out.channels = colour_channels;
    out.pixels.resize(num_pixels * colour_channels);
    for (size_t p = 0; p < num_pixels; ++p) {
      std::memcpy(&out.pixels[p * colour_channels], &staged[p * (colour_channels + 1)],
                  colour_channels);
    }
  }
  size_t covered_centres = 0;
  const float* sources = warp.source_x.data();
  for (size_t p = 0; p < num_pixels; ++p) covered_centres += std::isnan(sources[p]) ? 0 : 1;
  warp.coverage = num_pixels > 0 ? static_cast<double>(covered_centres) / num_pixels : 0.0;
  warp.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return warp;
}

void WriteDisplacementMap(const ImageWarp& warp, const std::string& path) {
  const Eigen::Index rows = warp.source_x.rows(), columns = warp.source_x.cols();
  if (rows == 0 || columns == 0) throw Error(path, "the warp has no pixels");
  if (warp.source_y.rows() != rows || warp.source_y.cols() != columns) {
    throw Error(path, fmt::format("source_x is {}x{} but source_y {}x{}", rows, columns,
                                  warp.source_y.rows(), warp.source_y.cols()));
  }
  // Little endian regardless of the host: bytes are assembled explicitly.
  std::string data = fmt::format("PF\n{} {}\n-1.0\n", columns, rows);
  const size_t header = data.size();
  data.resize(header + static_cast<size_t>(rows) * columns * 3 * 4);
  char* at = &data[header];
  auto put = [&](float value) {
    std::uint32_t bits;
    std::memcpy(&bits, &value, 4);
    for (int k = 0; k < 4; ++k) *at++ = static_cast<char>((bits >> (8 * k)) & 0xFF);
  };
  for (Eigen::Index y = rows - 1; y >= 0; --y) {  // PFM stores the bottom row first
    for (Eigen::Index x = 0; x < columns; ++x) {
      const float sx = warp.source_x(y, x), sy = warp.source_y(y, x);
      const bool valid = !std::isnan(sx) && !std::isnan(sy);
      put(valid ? sx - (static_cast<float>(x) + 0.5f) : 0.0f);
      put(valid ? sy - (static_cast<float>(y) + 0.5f) : 0.0f);
      put(valid ? 1.0f : 0.0f);
    }
  }
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw Error(path, "cannot create the file");
    stream.write(data.data(), static_cast<std::streamsize>(data.size()));
    stream.close();
    if (!stream) throw Error(path, "writing the file failed (disk full?)");
  });
}

}  // namespace formwork
