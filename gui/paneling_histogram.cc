// SPDX-License-Identifier: MIT
#include "paneling_histogram.h"

#include <algorithm>

#include <QPainter>

#include "formwork/paneling_output.h"

namespace formwork_gui {

MoldReuseChart::MoldReuseChart(QWidget* parent) : QWidget(parent) {
  setToolTip(tr("Panels per mold, most reused first, coloured by panel type"));
}

void MoldReuseChart::SetReport(const nlohmann::json& report) {
  bars_.clear();
  if (report.is_object() && report.contains("mold_results") && report["mold_results"].is_array()) {
    for (const nlohmann::json& mold : report["mold_results"]) {
      const int panels = mold.value("panels", 0);
      if (panels <= 0) continue;
      bars_.push_back({mold.value("id", -1), mold.value("type", std::string("?")), panels});
    }
  }
  std::stable_sort(bars_.begin(), bars_.end(), [](const Bar& a, const Bar& b) {
    return a.panels != b.panels ? a.panels > b.panels : a.mold < b.mold;
  });
  update();
}

void MoldReuseChart::Clear() {
  bars_.clear();
  update();
}

void MoldReuseChart::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().base());
  const int text_height = fontMetrics().height() + 4;
  const QRect plot = rect().adjusted(6, 6, -6, -text_height - 4);
  int total = 0;
  for (const Bar& bar : bars_) total += bar.panels;
  if (bars_.empty() || plot.width() <= 0 || plot.height() <= 0) {
    painter.setPen(palette().text().color());
    painter.drawText(rect(), Qt::AlignCenter, tr("no paneling result"));
    return;
  }
  const int most = bars_.front().panels;
  const double width = static_cast<double>(plot.width()) / bars_.size();
  for (size_t i = 0; i < bars_.size(); ++i) {
    const Eigen::Vector3d c = formwork::PanelTypeColour(bars_[i].type);
    const int height = std::max(1, static_cast<int>(plot.height() * bars_[i].panels / static_cast<double>(most)));
    const QRectF bar(plot.left() + i * width, plot.bottom() - height + 1, std::max(1.0, width - (width > 3 ? 1 : 0)), height);
    painter.fillRect(bar, QColor::fromRgbF(c.x(), c.y(), c.z()));
  }
  painter.setPen(palette().text().color());
  painter.drawText(QRect(plot.left(), plot.bottom() + 4, plot.width(), text_height), Qt::AlignLeft,
                   tr("%1 molds, %2 panels, most reused %3").arg(bars_.size()).arg(total).arg(most));
}

}  // namespace formwork_gui
