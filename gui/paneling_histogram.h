// SPDX-License-Identifier: MIT
// The mold-reuse histogram of a paneling result (thesis Fig. 4.10 turned into one bar per
// mold): the panels each mold made, most reused first, each bar in its panel type's colour,
// with the totals written under it. The bars add up to the number of panels.
#pragma once

#include <string>
#include <vector>

#include <QWidget>
#include <nlohmann/json.hpp>

namespace formwork_gui {

class MoldReuseChart : public QWidget {
  Q_OBJECT

 public:
  explicit MoldReuseChart(QWidget* parent = nullptr);

  struct Bar {
    int mold = -1;
    std::string type;
    int panels = 0;
  };

  /// The bars of a paneling report: per mold of `mold_results` with at least one panel, its
  /// `panels`, sorted by decreasing panels (ties by mold id). An empty or foreign report clears.
  void SetReport(const nlohmann::json& report);
  void Clear();
  const std::vector<Bar>& bars() const { return bars_; }

  QSize sizeHint() const override { return QSize(260, 150); }
  QSize minimumSizeHint() const override { return QSize(120, 80); }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  std::vector<Bar> bars_;
};

}  // namespace formwork_gui
