// SPDX-License-Identifier: MIT
#include "histogram_widget.h"

#include <algorithm>
#include <cmath>

#include <QPaintEvent>
#include <QPainter>

namespace formwork_gui {

HistogramWidget::HistogramWidget(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void HistogramWidget::SetData(const Eigen::VectorXd& values, MapRange range,
                              vtkLookupTable* colors) {
  values_ = values;
  range_ = range;
  colors_ = colors;
  Rebin();
}

void HistogramWidget::Clear() {
  values_.resize(0);
  colors_ = nullptr;
  counts_.clear();
  update();
}

void HistogramWidget::set_bin_count(int bins) {
  bins_ = std::max(1, bins);
  Rebin();
}

void HistogramWidget::Rebin() {
  counts_.assign(bins_, 0);
  const double width = range_.max - range_.min;
  for (Eigen::Index i = 0; i < values_.size(); ++i) {
    int bin = width > 0 ? static_cast<int>(std::floor((values_[i] - range_.min) / width * bins_)) : 0;
    counts_[std::clamp(bin, 0, bins_ - 1)] += 1;
  }
  if (values_.size() == 0) counts_.clear();
  update();
}

void HistogramWidget::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().base());
  if (counts_.empty()) {
    painter.setPen(palette().color(QPalette::Disabled, QPalette::Text));
    painter.drawText(rect(), Qt::AlignCenter, tr("No map"));
    return;
  }
  const QFontMetrics metrics(font());
  const int text_height = metrics.height();
  const QRect plot = rect().adjusted(4, 4, -4, -(text_height + 6));
  const int highest = *std::max_element(counts_.begin(), counts_.end());
  const double bar_width = static_cast<double>(plot.width()) / bins_;
  for (int b = 0; b < bins_; ++b) {
    const double centre = range_.min + (b + 0.5) * (range_.max - range_.min) / bins_;
    double rgb[3] = {0.5, 0.5, 0.5};
    if (colors_) colors_->GetColor(centre, rgb);
    const double height = highest > 0 ? plot.height() * static_cast<double>(counts_[b]) / highest : 0;
    const QRectF bar(plot.left() + b * bar_width, plot.bottom() - height, std::max(1.0, bar_width - 1),
                     height);
    painter.fillRect(bar, QColor::fromRgbF(rgb[0], rgb[1], rgb[2]));
  }
  painter.setPen(palette().color(QPalette::Text));
  painter.drawLine(plot.bottomLeft(), plot.bottomRight());
  const QRect labels(plot.left(), plot.bottom() + 3, plot.width(), text_height);
  painter.drawText(labels, Qt::AlignLeft, QString::number(range_.min, 'g', 4));
  painter.drawText(labels, Qt::AlignRight, QString::number(range_.max, 'g', 4));
  painter.drawText(labels, Qt::AlignHCenter, tr("%1 values").arg(values_.size()));
}

}  // namespace formwork_gui
