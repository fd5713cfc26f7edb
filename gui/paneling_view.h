// SPDX-License-Identifier: MIT
// What the 3D view shows of a paneling result: every panel as its segment of the layout (the
// loop of curve-network samples around it, one polygon cell per panel) coloured by panel type
// or by mold with a legend, and the curve-network samples as points coloured by a per-sample
// quantity (divergence, kink, their thresholds) with a colour bar. The reference surface is
// hidden while panels are shown: the panels lie on it and would fight it for the same pixels.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <QPointer>
#include <QString>
#include <nlohmann/json.hpp>
#include <vtkActor.h>
#include <vtkLegendBoxActor.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkScalarBarActor.h>

#include "color_map.h"
#include "mesh_view.h"

namespace formwork_gui {


/// The colour of every panel of a report (in panel_results order) and the legend explaining it.
struct PanelColouring {
  std::vector<Eigen::Vector3d> colours;  ///< RGB in [0, 1], one per panel_results entry
  std::vector<std::pair<std::string, Eigen::Vector3d>> legend;  ///< label, colour
};

/// Colours by panel type (formwork::PanelTypeColour, the colours of panels.mtl); the legend has
/// one entry per type that occurs, "panel.plane: 4 panels", in the order of the report's by_type.
PanelColouring ColourPanelsByType(const nlohmann::json& report);
/// One colour per mold (hues spread by the golden angle, so neighbouring mold ids differ); the
/// legend lists the most used molds first, at most `max_legend` of them.
PanelColouring ColourPanelsByMold(const nlohmann::json& report, int max_legend = 10);

class PanelingOverlay {
 public:
  explicit PanelingOverlay(MeshView& view);
  ~PanelingOverlay();

  /// The geometry: per segment (layout face) its boundary loop, and the sample positions.
  void SetGeometry(std::vector<std::vector<Eigen::Vector3d>> segment_loops, Eigen::MatrixX3d samples);
  void ClearGeometry();
  int num_segments() const { return static_cast<int>(segment_loops_.size()); }
  int num_samples() const { return static_cast<int>(samples_.rows()); }

  /// Draws one polygon per entry of `report["panel_results"]` (its "segment"'s loop) in
  /// `colouring`'s colours, with its legend, and hides the reference surface. Throws
  /// formwork::Error "paneling view: ..." when the report names a segment the layout lacks.
  void ShowPanels(const nlohmann::json& report, const PanelColouring& colouring);
  void HidePanels();
  bool showing_panels() const { return showing_panels_; }

  /// Colours the samples by `values` (one per sample) over `range`, legend `title`.
  void ShowSamples(const Eigen::VectorXd& values, ColorScale scale, MapRange range, const QString& title);
  void HideSamples();
  bool showing_samples() const { return showing_samples_; }

  vtkActor* panel_actor() const { return panel_actor_; }
  vtkPolyData* panel_poly_data() const { return panel_data_; }
  vtkLegendBoxActor* legend() const { return legend_; }
  vtkActor* sample_actor() const { return sample_actor_; }
  vtkScalarBarActor* sample_bar() const { return sample_bar_; }

 private:
  MeshView& view_;
  QPointer<MeshView> alive_;
  std::vector<std::vector<Eigen::Vector3d>> segment_loops_;
  Eigen::MatrixX3d samples_;
  vtkNew<vtkPolyData> panel_data_;
  vtkNew<vtkActor> panel_actor_;
  vtkNew<vtkLegendBoxActor> legend_;
  vtkNew<vtkPolyData> legend_symbol_;
  vtkNew<vtkPolyData> sample_data_;
  vtkNew<vtkActor> sample_actor_;
  vtkNew<vtkScalarBarActor> sample_bar_;
  bool showing_panels_ = false;
  bool showing_samples_ = false;
};

}  // namespace formwork_gui
