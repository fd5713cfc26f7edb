// SPDX-License-Identifier: MIT
// Offscreen plots of per-vertex scalar fields with VTK, without Qt: a colour-mapped render of a
// mesh with a legend, and a histogram on a logarithmic count scale (thesis Fig. 3.23). Used by
// `formwork curvature --render/--histogram`; the bin and range computations are plain
// functions so they are testable without a display.
//
// Debian's VTK renders through X11 only (no EGL or OSMesa backend): every render needs a
// display, under CI `xvfb-run -a -s '-screen 0 1280x800x24'`.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"

namespace formwork::render {

/// Throws formwork::Error("<where>: cannot render: ...") with a one-line hint to use xvfb-run
/// if DISPLAY is unset or the X server it names cannot be opened. The connection then stays
/// open for the process's renders (VTK draws on it instead of opening its own, which would
/// abort the process on failure). Every render function calls it before it touches VTK.
void RequireDisplay(const std::string& where);

/// Half-width r of the symmetric colour range [-r, r] of a diverging map: the `percentile`-th
/// percentile (0 to 100) of |values| over the entries where `mask` is true (all if empty). A
/// robust percentile rather than the maximum, because a few vertices at sharp corners carry
/// curvatures orders of magnitude above the rest and would wash every other vertex into the
/// neutral colour. Falls back to max |value| if the percentile is 0, and to 1 if all are 0.
double SymmetricColourRange(const Eigen::VectorXd& values, const std::vector<bool>& mask,
                            double percentile);

/// Lower and upper (P and 100 - P) `percentile`-th percentiles (0 to 50) of the finite
/// `values` where `mask` is true (all if empty): the colour range of a sequential map, robust
/// against a few outliers as SymmetricColourRange is. Falls back to the data's [min, max] if the
/// percentiles coincide, and widens an empty range to [v - 0.5, v + 0.5] ([0, 1] without values).
std::pair<double, double> SequentialColourRange(const Eigen::VectorXd& values,
                                                const std::vector<bool>& mask, double percentile);

/// The colour maps of RenderScalarField.
enum class ScalarColourMap {
  /// Signed quantities (mean, Gaussian, principal curvatures): Moreland's cool-to-warm map,
  /// blue - light grey - red, centred at 0 over [-range, range].
  kDiverging,
  /// Non-negative quantities (weights, distances): viridis, dark blue to yellow, over
  /// [range_min, range_max]; perceptually uniform, so equal steps look equal.
  kSequential,
};

/// Options of RenderScalarField.
struct ScalarFieldRenderOptions {
  int width = 1024, height = 768;  ///< image size in pixels
  std::string title;               ///< legend title (e.g. "mean curvature")
  ScalarColourMap colour_map = ScalarColourMap::kDiverging;
  /// Diverging: the half-width; range <= 0 means SymmetricColourRange(values, mask,
  /// range_percentile).
  double range = 0;
  /// Sequential: the range; range_min >= range_max means SequentialColourRange(values, mask,
  /// 100 - range_percentile).
  double range_min = 0, range_max = 0;
  double range_percentile = 98;
  std::vector<bool> mask;  ///< vertices the range is taken over (empty: all)
};

/// The colour range [min, max] RenderScalarField uses for `values` with `options`: [-r, r]
/// for the diverging map, [range_min, range_max] for the sequential one, each resolved as
/// documented in ScalarFieldRenderOptions.
std::pair<double, double> ScalarFieldColourRange(const Eigen::VectorXd& values,
                                                 const ScalarFieldRenderOptions& options);

/// Renders `mesh` coloured by the `#V` `values` (interpolated over the faces, clamped to the
/// range beyond it) with a colour legend (vtkScalarBarActor), a fixed three-quarter view, and
/// writes an RGB PNG of the given size to `path` (temporary file + rename). Empty `values`
/// render the mesh shaded in one light colour, without a legend. Returns the upper end of the
/// colour range used, ScalarFieldColourRange(...).second (the half-width of the diverging map;
/// 0 for a shaded render).
/// Throws formwork::Error naming `path` if there is no display (see RequireDisplay), `values`
/// has the wrong size, or the file cannot be written.
double RenderScalarField(const Mesh& mesh, const Eigen::VectorXd& values, const std::string& path,
                         const ScalarFieldRenderOptions& options = {});

/// Bin counts of a histogram with `bins` equal bins over [min, max] (a value equal to max goes
/// into the last bin; values outside are not counted).
struct Histogram {
  double min = 0, max = 0;
  std::vector<long> counts;
  long total() const;
};

/// Counts `values` (where `mask` is true, or all if empty) into `bins` bins. If min >= max
/// (e.g. both NaN-free defaults 0, 0), the range is the data's [min, max] (widened by 0.5 on
/// each side if all values are equal). Throws formwork::Error if bins < 1.
Histogram ComputeHistogram(const Eigen::VectorXd& values, const std::vector<bool>& mask, int bins,
                           double min = 0, double max = 0);

/// Options of RenderHistogram.
struct HistogramRenderOptions {
  int width = 1024, height = 600;
  std::string title;    ///< chart title
  std::string x_label;  ///< e.g. "kappa2"
};

/// Draws `histogram` as a bar chart with a logarithmic count axis (bar height log10(count) + 1,
/// axis labelled 1, 10, 100, ...; empty bins have no bar), as the histograms of Fig. 3.23, and
/// writes an RGB PNG to `path` (temporary file + rename). Throws formwork::Error naming `path`
/// if there is no display or the file cannot be written.
void RenderHistogram(const Histogram& histogram, const std::string& path,
                     const HistogramRenderOptions& options = {});

}  // namespace formwork::render
