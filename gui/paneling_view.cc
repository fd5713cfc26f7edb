// SPDX-License-Identifier: MIT
#include "paneling_view.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIdList.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkDoubleArray.h>

#include "formwork/error.h"
#include "formwork/paneling_output.h"
#include "mesh_view.h"

namespace formwork_gui {
namespace {

constexpr const char* kPanelColours = "formwork_panel_colours";
constexpr const char* kSampleValues = "formwork_sample_values";

// A colour on the hue circle at the golden angle times `k`: consecutive ids land far apart,
// so the molds of neighbouring panels are told apart without a fixed palette size.
Eigen::Vector3d MoldColour(int k) {
  const double hue = std::fmod(0.61803398875 * k, 1.0) * 6.0;
  const double s = 0.55 + 0.25 * ((k / 7) % 2), v = 0.95 - 0.2 * ((k / 3) % 2);
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

const nlohmann::json& PanelResults(const nlohmann::json& report) {
  static const nlohmann::json kEmpty = nlohmann::json::array();
  if (!report.is_object() || !report.contains("panel_results") || !report["panel_results"].is_array()) return kEmpty;
  return report["panel_results"];
}

}  // namespace

PanelColouring ColourPanelsByType(const nlohmann::json& report) {
  PanelColouring colouring;
  std::map<std::string, int> counts;
  for (const nlohmann::json& panel : PanelResults(report)) {
    const std::string type = panel.value("type", std::string("?"));
    colouring.colours.push_back(formwork::PanelTypeColour(type));
    ++counts[type];
  }
  for (const auto& [type, count] : counts) {
    colouring.legend.emplace_back(type + ": " + std::to_string(count) + (count == 1 ? " panel" : " panels"),
                                  formwork::PanelTypeColour(type));
  }
  return colouring;
}

PanelColouring ColourPanelsByMold(const nlohmann::json& report, int max_legend) {
  PanelColouring colouring;
  std::map<int, int> counts;
  std::map<int, std::string> types;
  for (const nlohmann::json& panel : PanelResults(report)) {
    const int mold = panel.contains("mold") && panel["mold"].is_number_integer() ? panel["mold"].get<int>() : -1;
    // A panel without a valid mold (never in the engine's reports) shows grey.
    colouring.colours.push_back(mold >= 0 ? MoldColour(mold) : Eigen::Vector3d(0.5, 0.5, 0.5));
    ++counts[mold];
    types[mold] = panel.value("type", std::string("?"));
  }
  std::vector<std::pair<int, int>> order(counts.begin(), counts.end());
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  for (const auto& [mold, count] : order) {
    if (static_cast<int>(colouring.legend.size()) == max_legend) break;
    colouring.legend.emplace_back("mold " + std::to_string(mold) + " (" + types[mold] + "): " + std::to_string(count),
                                  mold >= 0 ? MoldColour(mold) : Eigen::Vector3d(0.5, 0.5, 0.5));
  }
  return colouring;
}

PanelingOverlay::PanelingOverlay(MeshView& view) : view_(view), alive_(&view) {
  vtkNew<vtkPolyDataMapper> panel_mapper;
  panel_mapper->SetInputData(panel_data_);
  panel_mapper->SetScalarModeToUseCellFieldData();
  panel_mapper->SelectColorArray(kPanelColours);
  panel_mapper->SetColorModeToDirectScalars();
  panel_mapper->ScalarVisibilityOn();
  panel_actor_->SetMapper(panel_mapper);
  panel_actor_->GetProperty()->EdgeVisibilityOn();
  panel_actor_->GetProperty()->SetEdgeColor(0.1, 0.1, 0.1);
  panel_actor_->GetProperty()->SetLineWidth(1.5);
  panel_actor_->VisibilityOff();
  view_.renderer()->AddActor(panel_actor_);

  // A filled square as every entry's symbol, drawn in the entry's colour.
  vtkNew<vtkPoints> corners;
  corners->InsertNextPoint(0, 0, 0);
  corners->InsertNextPoint(1, 0, 0);
  corners->InsertNextPoint(1, 1, 0);
  corners->InsertNextPoint(0, 1, 0);
  vtkNew<vtkCellArray> square;
  const vtkIdType quad[4] = {0, 1, 2, 3};
  square->InsertNextCell(4, quad);
  legend_symbol_->SetPoints(corners);
  legend_symbol_->SetPolys(square);
  legend_->SetPosition(0.01, 0.70);
  legend_->SetPosition2(0.30, 0.28);
  legend_->BorderOff();
  // Entry texts take their entry's colour: a light box keeps dark blues readable.
  legend_->UseBackgroundOn();
  legend_->SetBackgroundColor(0.97, 0.97, 0.97);
  legend_->SetBackgroundOpacity(0.85);
  legend_->GetEntryTextProperty()->SetColor(0.05, 0.05, 0.05);
  legend_->GetEntryTextProperty()->ShadowOff();
  legend_->VisibilityOff();
  view_.renderer()->AddViewProp(legend_);

  vtkNew<vtkPolyDataMapper> sample_mapper;
  sample_mapper->SetInputData(sample_data_);
  sample_mapper->SetScalarModeToUsePointFieldData();
  sample_mapper->SelectColorArray(kSampleValues);
  sample_mapper->ScalarVisibilityOn();
  sample_actor_->SetMapper(sample_mapper);
  sample_actor_->GetProperty()->SetPointSize(7.0);
  sample_actor_->GetProperty()->RenderPointsAsSpheresOn();
  sample_actor_->VisibilityOff();
  view_.renderer()->AddActor(sample_actor_);

  sample_bar_->SetOrientationToVertical();
  sample_bar_->SetNumberOfLabels(5);
  sample_bar_->SetLabelFormat("%.3g");
  sample_bar_->SetPosition(0.02, 0.08);
  sample_bar_->SetPosition2(0.10, 0.55);
  sample_bar_->SetMaximumWidthInPixels(90);
  sample_bar_->UnconstrainedFontSizeOn();
  sample_bar_->GetTitleTextProperty()->SetFontSize(13);
  sample_bar_->GetLabelTextProperty()->SetFontSize(12);
  sample_bar_->GetTitleTextProperty()->ShadowOff();
  sample_bar_->GetLabelTextProperty()->ShadowOff();
  sample_bar_->VisibilityOff();
  view_.renderer()->AddViewProp(sample_bar_);
}

PanelingOverlay::~PanelingOverlay() {
  // The window may delete the view (its central widget) before the dock holding this.
  if (alive_.isNull()) return;
  view_.renderer()->RemoveActor(panel_actor_);
  view_.renderer()->RemoveViewProp(legend_);
  view_.renderer()->RemoveActor(sample_actor_);
  view_.renderer()->RemoveViewProp(sample_bar_);
}

void PanelingOverlay::SetGeometry(std::vector<std::vector<Eigen::Vector3d>> segment_loops, Eigen::MatrixX3d samples) {
  HidePanels();
  HideSamples();
  segment_loops_ = std::move(segment_loops);
  samples_ = std::move(samples);
}

void PanelingOverlay::ClearGeometry() { SetGeometry({}, Eigen::MatrixX3d()); }

void PanelingOverlay::ShowPanels(const nlohmann::json& report, const PanelColouring& colouring) {
  const nlohmann::json& panels = PanelResults(report);
  if (colouring.colours.size() != panels.size()) {
    throw formwork::Error("paneling view", "a colour per panel is needed");
  }
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> polygons;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName(kPanelColours);
  colours->SetNumberOfComponents(3);
  for (size_t i = 0; i < panels.size(); ++i) {
    const int segment = panels[i].value("segment", -1);
    if (segment < 0 || segment >= num_segments()) {
      throw formwork::Error("paneling view", "panel " + std::to_string(i) + " names segment " +
                                                 std::to_string(segment) + " of a layout of " +
                                                 std::to_string(num_segments()));
    }
    // Each panel gets its own points: neighbours share positions but not colours.
    const std::vector<Eigen::Vector3d>& loop = segment_loops_[segment];
    vtkNew<vtkIdList> ids;
    for (const Eigen::Vector3d& p : loop) ids->InsertNextId(points->InsertNextPoint(p.data()));
    polygons->InsertNextCell(ids);
    const Eigen::Vector3d& c = colouring.colours[i];
    const unsigned char rgb[3] = {static_cast<unsigned char>(std::lround(255 * std::clamp(c.x(), 0.0, 1.0))),
                                  static_cast<unsigned char>(std::lround(255 * std::clamp(c.y(), 0.0, 1.0))),
                                  static_cast<unsigned char>(std::lround(255 * std::clamp(c.z(), 0.0, 1.0)))};
    colours->InsertNextTypedTuple(rgb);
  }
  panel_data_->Initialize();
  panel_data_->SetPoints(points);
  panel_data_->SetPolys(polygons);
  panel_data_->GetCellData()->AddArray(colours);
  panel_data_->Modified();

  legend_->SetNumberOfEntries(static_cast<int>(colouring.legend.size()));
  for (size_t e = 0; e < colouring.legend.size(); ++e) {
    double rgb[3] = {colouring.legend[e].second.x(), colouring.legend[e].second.y(), colouring.legend[e].second.z()};
    legend_->SetEntry(static_cast<int>(e), legend_symbol_, colouring.legend[e].first.c_str(), rgb);
  }
  legend_->SetPosition2(0.30, std::min(0.28, 0.045 * colouring.legend.size()));
  legend_->SetPosition(0.01, 0.98 - std::min(0.28, 0.045 * colouring.legend.size()));
  legend_->SetVisibility(!colouring.legend.empty());
  panel_actor_->VisibilityOn();
  view_.actor()->VisibilityOff();
  showing_panels_ = true;
  view_.Redraw();
}

void PanelingOverlay::HidePanels() {
  if (!showing_panels_) return;
  panel_actor_->VisibilityOff();
  legend_->VisibilityOff();
  view_.actor()->VisibilityOn();
  showing_panels_ = false;
  view_.Redraw();
}

void PanelingOverlay::ShowSamples(const Eigen::VectorXd& values, ColorScale scale, MapRange range,
                                  const QString& title) {
  if (values.size() != samples_.rows()) {
    throw formwork::Error("paneling view", "a sample map needs " + std::to_string(samples_.rows()) +
                                               " values, got " + std::to_string(values.size()));
  }
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkDoubleArray> array;
  array->SetName(kSampleValues);
  for (Eigen::Index l = 0; l < samples_.rows(); ++l) {
    const vtkIdType id = points->InsertNextPoint(samples_(l, 0), samples_(l, 1), samples_(l, 2));
    vertices->InsertNextCell(1, &id);
    array->InsertNextValue(values[l]);
  }
  sample_data_->Initialize();
  sample_data_->SetPoints(points);
  sample_data_->SetVerts(vertices);
  sample_data_->GetPointData()->AddArray(array);
  sample_data_->Modified();
  vtkSmartPointer<vtkLookupTable> table = MakeLookupTable(scale, range);
  auto* mapper = vtkPolyDataMapper::SafeDownCast(sample_actor_->GetMapper());
  mapper->SetLookupTable(table);
  mapper->SetScalarRange(range.min, range.max);
  sample_bar_->SetLookupTable(table);
  const QByteArray text = title.toUtf8();
  sample_bar_->SetTitle(text.constData());
  sample_bar_->VisibilityOn();
  sample_actor_->VisibilityOn();
  showing_samples_ = true;
  view_.Redraw();
}

void PanelingOverlay::HideSamples() {
  if (!showing_samples_) return;
  sample_actor_->VisibilityOff();
  sample_bar_->VisibilityOff();
  showing_samples_ = false;
  view_.Redraw();
}

}  // namespace formwork_gui
