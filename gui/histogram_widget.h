// SPDX-License-Identifier: MIT
// The histogram of the scalar map on screen: the values counted in equal bins over the map's
// range (values outside it counted in the end bins, as the colours clamp there too), each bar
// in the colour of its bin centre, with the range and counts written under it.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <QWidget>
#include <vtkLookupTable.h>
#include <vtkSmartPointer.h>

#include "color_map.h"

namespace formwork_gui {

class HistogramWidget : public QWidget {
  Q_OBJECT

 public:
  explicit HistogramWidget(QWidget* parent = nullptr);

  /// Shows `values` binned over `range` (clamped into the end bins), bars coloured by `colors`.
  void SetData(const Eigen::VectorXd& values, MapRange range, vtkLookupTable* colors);
  void Clear();

  void set_bin_count(int bins);
  /// The counts drawn, one per bin (empty when cleared). They add up to the number of values.
  const std::vector<int>& counts() const { return counts_; }
  MapRange range() const { return range_; }

  QSize sizeHint() const override { return QSize(260, 160); }
  QSize minimumSizeHint() const override { return QSize(120, 80); }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  void Rebin();

  Eigen::VectorXd values_;
  MapRange range_;
  vtkSmartPointer<vtkLookupTable> colors_;
  int bins_ = 48;
  std::vector<int> counts_;
};

}  // namespace formwork_gui
