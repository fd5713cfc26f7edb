// SPDX-License-Identifier: MIT
// VTK implementation of the paneling plots, on the same offscreen machinery as the curvature
// plots (the shared X display connection, an offscreen vtkRenderWindow read back with
// vtkWindowToImageFilter, a PNG written to a temporary and renamed). The panels are one
// vtkPolyData with a colour per triangle; the histogram is one stacked vtkPlotBar (one series
// per mold type) in a vtkChartXY inside a vtkContextActor.
#include "formwork/render/paneling_plots.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <unistd.h>

#include <fmt/format.h>
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkColor.h>
#include <vtkColorSeries.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkCoordinate.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPlotBar.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "display_connection.h"
#include "window_png.h"
#include "formwork/error.h"
#include "formwork/paneling_output.h"

namespace formwork::render {

namespace fs = std::filesystem;

namespace {

void CheckSize(int width, int height, const std::string& path) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw Error(path, fmt::format("image size {}x{} is outside 16 to 8192 pixels", width, height));
  }
}

vtkColor3ub Bytes(const Eigen::Vector3d& colour) {
  auto byte = [](double c) { return static_cast<unsigned char>(std::lround(255.0 * std::clamp(c, 0.0, 1.0))); };
  return vtkColor3ub(byte(colour.x()), byte(colour.y()), byte(colour.z()));
}

}  // namespace

void RenderPanels(const PanelingResult& result, const PluginRegistry& registry, const std::string& path,
                  const PanelsRenderOptions& options) {
  CheckSize(options.width, options.height, path);
  if (result.panels.empty()) throw Error(path, "there are no panels to render");
  RequireWritableTarget(path);
  void* const display = SharedDisplayConnection(path);
  const std::vector<TrimmedPanel> trimmed = TrimPanels(result, registry);

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  vtkNew<vtkCellArray> triangles;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("type colour");
  colours->SetNumberOfComponents(3);
  vtkNew<vtkPoints> seam_points;
  seam_points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> seams;
  for (size_t i = 0; i < trimmed.size(); ++i) {
    const TrimmedPanel& t = trimmed[i];
    const vtkIdType offset = points->GetNumberOfPoints();
    for (Eigen::Index v = 0; v < t.vertices.rows(); ++v) {
      points->InsertNextPoint(t.vertices(v, 0), t.vertices(v, 1), t.vertices(v, 2));
      normals->InsertNextTuple3(t.normals(v, 0), t.normals(v, 1), t.normals(v, 2));
    }
    const vtkColor3ub colour = Bytes(PanelTypeColour(result.panels[i].type));
    for (Eigen::Index f = 0; f < t.triangles.rows(); ++f) {
      const vtkIdType ids[3] = {offset + t.triangles(f, 0), offset + t.triangles(f, 1), offset + t.triangles(f, 2)};
      triangles->InsertNextCell(3, ids);
      colours->InsertNextTypedTuple(colour.GetData());
    }
    // The seam: the boundary loop on the mold, closed.
    if (t.boundary_vertices >= 2) {
      const vtkIdType seam_offset = seam_points->GetNumberOfPoints();
      seams->InsertNextCell(t.boundary_vertices + 1);
      for (int v = 0; v < t.boundary_vertices; ++v) {
        seam_points->InsertNextPoint(t.vertices(v, 0), t.vertices(v, 1), t.vertices(v, 2));
        seams->InsertCellPoint(seam_offset + v);
      }
      seams->InsertCellPoint(seam_offset);
    }
  }
  vtkNew<vtkPolyData> surface;
  surface->SetPoints(points);
  surface->SetPolys(triangles);
  surface->GetPointData()->SetNormals(normals);
  surface->GetCellData()->SetScalars(colours);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(surface);
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetInterpolationToPhong();
  actor->GetProperty()->SetSpecular(0.15);
  actor->GetProperty()->SetAmbient(0.3);
  actor->GetProperty()->SetDiffuse(0.7);
  // Both sides lit: a roof seen from below its normals should not turn black.
  actor->GetProperty()->BackfaceCullingOff();

  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetTwoSidedLighting(true);
  if (options.seams) {
    vtkNew<vtkPolyData> seam_data;
    seam_data->SetPoints(seam_points);
    seam_data->SetLines(seams);
    vtkNew<vtkPolyDataMapper> seam_mapper;
    seam_mapper->SetInputData(seam_data);
    seam_mapper->ScalarVisibilityOff();
    // Drawn slightly in front of the surface they lie on, so the depth test keeps them.
    seam_mapper->SetRelativeCoincidentTopologyLineOffsetParameters(0, -4);
    vtkNew<vtkActor> seam_actor;
    seam_actor->SetMapper(seam_mapper);
    seam_actor->GetProperty()->SetColor(0.15, 0.15, 0.15);
    seam_actor->GetProperty()->SetLineWidth(1.5);
    seam_actor->GetProperty()->LightingOff();
    renderer->AddActor(seam_actor);
  }
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->SetViewport(0.0, 0.0, 0.76, 1.0);

  // An oblique view from above, +z up as architectural models are: from the front left,
  // 35 degrees above the horizon.
  double bounds[6];
  surface->GetBounds(bounds);
  const Eigen::Vector3d centre(0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                               0.5 * (bounds[4] + bounds[5]));
  const Eigen::Vector3d direction = Eigen::Vector3d(-0.55, -0.8, 0.7).normalized();
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  const Eigen::Vector3d eye = centre + direction;
  camera->SetPosition(eye.data());
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCamera();
  camera->Zoom(1.25);

  // Legend: every type present, with its panels and molds, sorted by id.
  std::map<std::string, PanelingResult::TypeCount> counts;
  for (const PanelResult& panel : result.panels) ++counts[panel.type].panels;
  for (const MoldResult& mold : result.molds) {
    if (counts.count(mold.type)) ++counts[mold.type].molds;
  }
  // Drawn by hand rather than with vtkLegendBoxActor, which writes each label in its entry's
  // colour (light grey on white for planes): a swatch in the type colour, dark text beside it.
  vtkNew<vtkRenderer> legend_renderer;
  legend_renderer->SetBackground(1.0, 1.0, 1.0);
  legend_renderer->SetViewport(0.76, 0.0, 1.0, 1.0);
  const double row = std::min(0.12, 0.8 / std::max<size_t>(1, counts.size()));
  double top = 0.5 + 0.5 * row * counts.size();
  const int font = std::max(10, options.height / 50);
  for (const auto& [type, count] : counts) {
    vtkNew<vtkPoints> corners;
    const double size = 0.3 * row;
    corners->InsertNextPoint(0.06, top - size, 0);
    corners->InsertNextPoint(0.06 + size * options.height / (0.24 * options.width), top - size, 0);
    corners->InsertNextPoint(0.06 + size * options.height / (0.24 * options.width), top, 0);
    corners->InsertNextPoint(0.06, top, 0);
    vtkNew<vtkCellArray> square;
    const vtkIdType ids[4] = {0, 1, 2, 3};
    square->InsertNextCell(4, ids);
    vtkNew<vtkPolyData> swatch;
    swatch->SetPoints(corners);
    swatch->SetPolys(square);
    vtkNew<vtkCoordinate> normalized;
    normalized->SetCoordinateSystemToNormalizedViewport();
    vtkNew<vtkPolyDataMapper2D> swatch_mapper;
    swatch_mapper->SetInputData(swatch);
    swatch_mapper->SetTransformCoordinate(normalized);
    vtkNew<vtkActor2D> swatch_actor;
    swatch_actor->SetMapper(swatch_mapper);
    const Eigen::Vector3d colour = PanelTypeColour(type);
    swatch_actor->GetProperty()->SetColor(colour.x(), colour.y(), colour.z());
    legend_renderer->AddActor2D(swatch_actor);

    vtkNew<vtkTextActor> label;
    label->SetInput(fmt::format("{}\n{} panel{}, {} mold{}", type, count.panels, count.panels == 1 ? "" : "s",
                                count.molds, count.molds == 1 ? "" : "s")
                        .c_str());
    label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
    label->GetTextProperty()->SetFontSize(font);
    label->GetTextProperty()->ShadowOff();
    label->GetTextProperty()->SetVerticalJustificationToTop();
    label->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    label->GetPositionCoordinate()->SetValue(0.06 + 1.6 * size * options.height / (0.24 * options.width), top);
    legend_renderer->AddActor2D(label);
    top -= row;
  }

  vtkNew<vtkRenderWindow> window;
  window->SetDisplayId(display);
  window->SetOffScreenRendering(1);
  window->SetSize(options.width, options.height);
  window->AddRenderer(renderer);
  window->AddRenderer(legend_renderer);
  vtkNew<vtkTextActor> title;
  if (!options.title.empty()) {
    title->SetInput(options.title.c_str());
    title->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
    title->GetTextProperty()->SetFontSize(std::max(12, options.height / 40));
    title->GetTextProperty()->ShadowOff();
    title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    title->GetPositionCoordinate()->SetValue(0.02, 0.95);
    renderer->AddActor2D(title);
  }
  WriteWindowPng(window, path);
}

void RenderMoldReuseHistogram(const PanelingResult& result, const std::string& path,
                              const MoldReuseRenderOptions& options) {
  CheckSize(options.width, options.height, path);
  const std::vector<MoldReuseBin> bins = MoldReuseHistogram(result);
  if (bins.empty()) throw Error(path, "no panel has a mold; there is no mold reuse to plot");
  RequireWritableTarget(path);
  void* const display = SharedDisplayConnection(path);

  // One stacked series per mold type that occurs, sorted by id.
  std::vector<std::string> types;
  for (const MoldReuseBin& bin : bins) {
    for (const auto& [type, panels] : bin.panels_by_type) {
      if (std::find(types.begin(), types.end(), type) == types.end()) types.push_back(type);
    }
  }
  std::sort(types.begin(), types.end());
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> reuse;
  reuse->SetName("panels per mold");
  table->AddColumn(reuse);
  for (const std::string& type : types) {
    vtkNew<vtkDoubleArray> column;
    column->SetName(type.c_str());
    table->AddColumn(column);
  }
  // One row per reuse count 1..widest, empty ones included: vtkPlotBar makes every bar as wide
  // as the smallest spacing of the x values, so gaps in x would make wide bars.
  int largest = 0, total_panels = 0, total_molds = 0, widest = 0;
  for (const MoldReuseBin& bin : bins) {
    largest = std::max(largest, bin.panels);
    widest = std::max(widest, bin.panels_per_mold);
    total_panels += bin.panels;
    total_molds += bin.molds;
  }
  table->SetNumberOfRows(widest);
  for (int k = 1; k <= widest; ++k) {
    table->SetValue(k - 1, 0, k);
    for (size_t t = 0; t < types.size(); ++t) table->SetValue(k - 1, static_cast<vtkIdType>(t + 1), 0.0);
  }
  for (const MoldReuseBin& bin : bins) {
    for (size_t t = 0; t < types.size(); ++t) {
      const auto found = bin.panels_by_type.find(types[t]);
      if (found != bin.panels_by_type.end()) {
        table->SetValue(bin.panels_per_mold - 1, static_cast<vtkIdType>(t + 1), found->second);
      }
    }
  }

  vtkNew<vtkChartXY> chart;
  chart->SetTitle(options.title.empty()
                      ? fmt::format("mold reuse: {} panels from {} molds", total_panels, total_molds).c_str()
                      : options.title.c_str());
  chart->SetBarWidthFraction(0.8f);
  auto* bars = vtkPlotBar::SafeDownCast(chart->AddPlot(vtkChart::BAR));
  bars->SetInputData(table, 0, 1);
  for (size_t t = 1; t < types.size(); ++t) {
    bars->SetInputArray(static_cast<int>(t + 1), types[t]);
  }
  vtkNew<vtkColorSeries> series;
  series->SetColorSchemeByName("formwork panel types");  // a new, empty custom scheme
  series->ClearColors();
  vtkNew<vtkStringArray> labels;
  for (const std::string& type : types) {
    series->AddColor(Bytes(PanelTypeColour(type)));
    labels->InsertNextValue(type);
  }
  bars->SetColorSeries(series);
  const vtkColor3ub first = Bytes(PanelTypeColour(types[0]));
  bars->SetColor(first.GetRed(), first.GetGreen(), first.GetBlue(), 255);
  bars->SetLabels(labels);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);

  vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
  left->SetTitle("panels");
  left->SetBehavior(vtkAxis::FIXED);
  left->SetRange(0, 1.08 * largest);
  vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
  bottom->SetTitle("panels per mold");
  bottom->SetBehavior(vtkAxis::FIXED);
  bottom->SetRange(0.4, widest + 0.6);
  if (largest <= 10) {
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> tick_labels;
    for (int k = 0; k <= largest; ++k) {
      ticks->InsertNextValue(k);
      tick_labels->InsertNextValue(std::to_string(k));
    }
    left->SetCustomTickPositions(ticks, tick_labels);
  }
  if (widest <= 20) {
    // Integer ticks only: a mold makes a whole number of panels.
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> tick_labels;
    for (int k = 1; k <= widest; ++k) {
      ticks->InsertNextValue(k);
      tick_labels->InsertNextValue(std::to_string(k));
    }
    bottom->SetCustomTickPositions(ticks, tick_labels);
  }

  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(chart);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->AddActor(actor);
  vtkNew<vtkRenderWindow> window;
  window->SetDisplayId(display);
  window->SetOffScreenRendering(1);
  window->SetSize(options.width, options.height);
  window->AddRenderer(renderer);
  WriteWindowPng(window, path);
}

void RenderPanelingPlots(const PanelingResult& result, const PluginRegistry& registry,
                         const std::string& panels_png, const std::string& mold_reuse_png) {
  PanelsRenderOptions options;
  options.title = fmt::format("{} panels, {} molds, cost {:.6g}", result.panels.size(), result.molds.size(),
                              result.cost);
  RenderPanels(result, registry, panels_png, options);
  RenderMoldReuseHistogram(result, mold_reuse_png);
}

}  // namespace formwork::render
