// SPDX-License-Identifier: MIT
// The diverging map is Moreland's "cool to warm" (2009), interpolated in VTK's diverging
// (Msh) colour space so the middle stays neutral; the sequential control points sample
// matplotlib's viridis at 0, 1/4, 1/2, 3/4 and 1.
#include "color_map.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>

#include "formwork/curvature_field.h"

namespace formwork_gui {
namespace {

constexpr int kTableSize = 256;

MapRange NonEmpty(MapRange range) {
  if (!(range.max > range.min)) {
    const double centre = std::isfinite(range.min) ? range.min : 0.0;
    const double half = std::max(1e-12, 1e-6 * std::abs(centre));
    range = {centre - half, centre + half};
  }
  return range;
}

}  // namespace

MapRange SymmetricRange(MapRange range) {
  double m = std::max(std::abs(range.min), std::abs(range.max));
  if (!(m > 0.0)) m = 1e-12;
  return {-m, m};
}

MapRange AutoMapRange(const Eigen::VectorXd& values, bool symmetric) {
  const std::vector<double> list(values.data(), values.data() + values.size());
  MapRange range{formwork::Percentile(list, 5.0), formwork::Percentile(list, 95.0)};
  return symmetric ? SymmetricRange(range) : NonEmpty(range);
}

vtkSmartPointer<vtkLookupTable> MakeLookupTable(ColorScale scale, MapRange range) {
  range = NonEmpty(range);
  vtkNew<vtkColorTransferFunction> colors;
  if (scale == ColorScale::kDiverging) {
    colors->SetColorSpaceToDiverging();
    colors->AddRGBPoint(0.0, 0.230, 0.299, 0.754);
    colors->AddRGBPoint(1.0, 0.706, 0.016, 0.150);
  } else {
    colors->SetColorSpaceToRGB();
    colors->AddRGBPoint(0.00, 0.267, 0.005, 0.329);
    colors->AddRGBPoint(0.25, 0.229, 0.322, 0.546);
    colors->AddRGBPoint(0.50, 0.128, 0.567, 0.551);
    colors->AddRGBPoint(0.75, 0.369, 0.789, 0.383);
    colors->AddRGBPoint(1.00, 0.993, 0.906, 0.144);
  }
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  table->SetNumberOfTableValues(kTableSize);
  for (int i = 0; i < kTableSize; ++i) {
    double rgb[3];
    colors->GetColor(static_cast<double>(i) / (kTableSize - 1), rgb);
    table->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  table->SetTableRange(range.min, range.max);
  table->SetRampToLinear();
  return table;
}

}  // namespace formwork_gui
