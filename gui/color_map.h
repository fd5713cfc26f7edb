// SPDX-License-Identifier: MIT
// Colour maps of the workbench's scalar maps: a diverging blue-white-red map for signed
// quantities that must read as "below / at / above zero" (curvatures, changes), centred at zero
// by a symmetric range, and a sequential map (viridis-like, perceptually ordered) for
// magnitudes and painted weights. The ranges follow the values robustly by default, so that a
// few extreme vertices (spikes, creases) do not wash out the rest.
#pragma once

#include <Eigen/Core>
#include <vtkLookupTable.h>
#include <vtkSmartPointer.h>

namespace formwork_gui {

enum class ColorScale {
  kSequential,  ///< dark violet (min) -> blue -> green -> yellow (max)
  kDiverging,   ///< blue (min) -> light grey (middle) -> red (max); centred when min = -max
};

/// A closed value interval [min, max] with min < max.
struct MapRange {
  double min = 0.0;
  double max = 1.0;
};

/// The automatic range of `values`: the 5th to 95th percentile (formwork::Percentile), and
/// for `symmetric` quantities [-m, m] with m the larger magnitude of the two, so that zero is
/// the middle colour. Widened to a non-empty interval around the values when they are all
/// equal (or there are none).
MapRange AutoMapRange(const Eigen::VectorXd& values, bool symmetric);

/// [-m, m] with m = max(|range.min|, |range.max|) (and m > 0).
MapRange SymmetricRange(MapRange range);

/// A 256-entry lookup table of `scale` over `range`; values outside clamp to the end colours.
vtkSmartPointer<vtkLookupTable> MakeLookupTable(ColorScale scale, MapRange range);

}  // namespace formwork_gui
