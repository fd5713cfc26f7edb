// SPDX-License-Identifier: MIT
// VTK implementation of the curvature plots: an offscreen vtkRenderWindow (X11, so under Xvfb
// in CI) read back with vtkWindowToImageFilter and written with vtkPNGWriter. The histogram is
// a vtkChartXY inside a vtkContextActor, which needs no interactor and so no event loop.
#include "formwork/render/curvature_plots.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <fmt/format.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkChartXY.h>
#include <vtkColorTransferFunction.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPlot.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include "display_connection.h"
#include "window_png.h"
#include "formwork/curvature_field.h"
#include "formwork/error.h"
#include "formwork/geometry.h"

namespace formwork::render {

namespace fs = std::filesystem;

namespace {

vtkSmartPointer<vtkPolyData> PolyDataWithScalars(const Mesh& mesh, const Eigen::VectorXd& values) {
  // The GUI's MeshToPolyData lives in a Qt library; this copy keeps formwork_render Qt-free.
  const Positions positions = mesh.positions();
  const FaceIndices faces = mesh.faces();
  const vtkIdType nv = positions.rows(), nf = faces.rows();
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(nv);
  std::copy(positions.data(), positions.data() + 3 * nv, coordinates->GetPointer(0));
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(nf + 1);
  for (vtkIdType f = 0; f <= nf; ++f) offsets->SetValue(f, 3 * f);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(3 * nf);
  std::copy(faces.data(), faces.data() + 3 * nf, connectivity->GetPointer(0));
  vtkNew<vtkCellArray> triangles;
  triangles->SetData(offsets, connectivity);
  const Positions vertex_normals = VertexNormals(mesh);
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(nv);
  std::copy(vertex_normals.data(), vertex_normals.data() + 3 * nv, normals->GetPointer(0));
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("values");
  scalars->SetNumberOfValues(nv);
  std::copy(values.data(), values.data() + nv, scalars->GetPointer(0));
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(triangles);
  poly->GetPointData()->SetNormals(normals);
  poly->GetPointData()->SetScalars(scalars);
  return poly;
}

std::string CountLabel(int decade) {
  // 1, 10, 100, 1000, 10000, then 1e5...: short labels keep the axis narrow.
  if (decade <= 4) return fmt::format("{}", static_cast<long>(std::llround(std::pow(10, decade))));
  return fmt::format("1e{}", decade);
}

}  // namespace

double SymmetricColourRange(const Eigen::VectorXd& values, const std::vector<bool>& mask,
                            double percentile) {
  std::vector<double> magnitudes;
  magnitudes.reserve(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if ((mask.empty() || mask[i]) && std::isfinite(values[i])) {
      magnitudes.push_back(std::abs(values[i]));
    }
  }
  double range = Percentile(magnitudes, percentile);
  if (!(range > 0) && !magnitudes.empty()) {
    range = *std::max_element(magnitudes.begin(), magnitudes.end());
  }
  return range > 0 ? range : 1.0;
}

std::pair<double, double> SequentialColourRange(const Eigen::VectorXd& values, const std::vector<bool>& mask,
                                                double percentile) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if ((mask.empty() || mask[i]) && std::isfinite(values[i])) finite.push_back(values[i]);
  }
  if (finite.empty()) return {0.0, 1.0};
  const double p = std::clamp(percentile, 0.0, 50.0);
  double low = Percentile(finite, p), high = Percentile(finite, 100 - p);
  if (!(low < high)) {
    low = *std::min_element(finite.begin(), finite.end());
    high = *std::max_element(finite.begin(), finite.end());
  }
  if (!(low < high)) low -= 0.5, high += 0.5;
  return {low, high};
}

std::pair<double, double> ScalarFieldColourRange(const Eigen::VectorXd& values,
                                                 const ScalarFieldRenderOptions& options) {
  if (options.colour_map == ScalarColourMap::kSequential) {
    if (options.range_min < options.range_max) return {options.range_min, options.range_max};
    return SequentialColourRange(values, options.mask, 100 - options.range_percentile);
  }
  const double range = options.range > 0 ? options.range
                                         : SymmetricColourRange(values, options.mask, options.range_percentile);
  return {-range, range};
}

double RenderScalarField(const Mesh& mesh, const Eigen::VectorXd& values, const std::string& path,
                         const ScalarFieldRenderOptions& options) {
  const bool shaded = values.size() == 0;
  if (!shaded && values.size() != mesh.num_vertices()) {
    throw Error(path, fmt::format("{} values for a mesh of {} vertices", values.size(),
                                  mesh.num_vertices()));
  }
  if (options.width < 16 || options.height < 16) {
    throw Error(path, fmt::format("image size {}x{} is too small", options.width, options.height));
  }
  RequireWritableTarget(path);
  void* const display = SharedDisplayConnection(path);
  const auto [low, high] = shaded ? std::pair<double, double>(0, 0) : ScalarFieldColourRange(values, options);

  vtkNew<vtkColorTransferFunction> colours;
  if (options.colour_map == ScalarColourMap::kSequential) {
    // viridis (van der Walt and Smith), sampled at nine points: interpolating them in RGB stays
    // within a few percent of the full table.
    static const double kViridis[9][3] = {
        {0.267, 0.005, 0.329}, {0.279, 0.175, 0.483}, {0.230, 0.322, 0.546},
        {0.173, 0.449, 0.558}, {0.128, 0.567, 0.551}, {0.158, 0.684, 0.502},
        {0.369, 0.789, 0.383}, {0.678, 0.864, 0.190}, {0.993, 0.906, 0.144}};
    for (int i = 0; i < 9; ++i) {
      colours->AddRGBPoint(low + (high - low) * i / 8.0, kViridis[i][0], kViridis[i][1], kViridis[i][2]);
    }
  } else {
    // Moreland's cool-to-warm diverging map, interpolated in its diverging (Msh) space so the
    // neutral grey sits exactly at 0 and both halves have the same perceived contrast.
    colours->SetColorSpaceToDiverging();
    colours->AddRGBPoint(low, 0.230, 0.299, 0.754);
    colours->AddRGBPoint(high, 0.706, 0.016, 0.150);
  }
  colours->ClampingOn();

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(
      PolyDataWithScalars(mesh, shaded ? Eigen::VectorXd(Eigen::VectorXd::Zero(mesh.num_vertices())) : values));
  mapper->SetLookupTable(colours);
  mapper->SetScalarRange(low, high);
  mapper->SetScalarModeToUsePointData();
  mapper->SetScalarVisibility(shaded ? 0 : 1);
  // Interpolating the scalar (not the colour) keeps the diverging map's colours inside faces.
  mapper->InterpolateScalarsBeforeMappingOn();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetInterpolationToPhong();
  actor->GetProperty()->SetSpecular(0.1);
  // Some ambient light keeps faces seen at a grazing angle to the headlight readable: their
  // colour is the data.
  actor->GetProperty()->SetAmbient(0.3);
  actor->GetProperty()->SetDiffuse(0.7);
  if (shaded) actor->GetProperty()->SetColor(0.85, 0.80, 0.70);

  vtkNew<vtkScalarBarActor> legend;
  legend->SetLookupTable(colours);
  legend->SetTitle(options.title.c_str());
  legend->SetNumberOfLabels(5);
  legend->SetLabelFormat("%-#.3g");
  legend->SetPosition(0.15, 0.1);
  legend->SetPosition2(0.8, 0.8);
  legend->GetTitleTextProperty()->SetColor(0.1, 0.1, 0.1);
  legend->GetLabelTextProperty()->SetColor(0.1, 0.1, 0.1);
  legend->GetTitleTextProperty()->ShadowOff();
  legend->GetLabelTextProperty()->ShadowOff();

  // The mesh and the legend get separate viewports, so the camera fit never puts the mesh
  // under the legend.
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->SetViewport(0.0, 0.0, shaded ? 1.0 : 0.84, 1.0);
  vtkNew<vtkRenderer> legend_renderer;
  legend_renderer->AddActor2D(legend);
  legend_renderer->SetBackground(1.0, 1.0, 1.0);
  legend_renderer->SetViewport(0.84, 0.0, 1.0, 1.0);
  renderer->ResetCamera();
  // A three-quarter view shows more of a shape than a view along an axis.
  renderer->GetActiveCamera()->Elevation(25);
  renderer->GetActiveCamera()->Azimuth(35);
  renderer->GetActiveCamera()->OrthogonalizeViewUp();
  renderer->ResetCamera();
  // ResetCamera fits the bounding sphere, which leaves a wide margin.
  renderer->GetActiveCamera()->Zoom(1.2);

  vtkNew<vtkRenderWindow> window;
  window->SetDisplayId(display);
  window->SetOffScreenRendering(1);
  window->SetSize(options.width, options.height);
  window->AddRenderer(renderer);
  if (!shaded) window->AddRenderer(legend_renderer);
  WriteWindowPng(window, path);
  return high;
}

long Histogram::total() const {
  long sum = 0;
  for (long c : counts) sum += c;
  return sum;
}

Histogram ComputeHistogram(const Eigen::VectorXd& values, const std::vector<bool>& mask, int bins,
                           double min, double max) {
  if (bins < 1) throw Error("histogram", fmt::format("needs at least one bin, got {}", bins));
  Histogram histogram;
  if (!(min < max)) {
    min = INFINITY;
    max = -INFINITY;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      if ((mask.empty() || mask[i]) && std::isfinite(values[i])) {
        min = std::min(min, values[i]);
        max = std::max(max, values[i]);
      }
    }
    if (!(min <= max)) min = max = 0;  // no values
    if (min == max) {
      min -= 0.5;
      max += 0.5;
    }
  }
  histogram.min = min;
  histogram.max = max;
  histogram.counts.assign(bins, 0);
  const double width = (max - min) / bins;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!(mask.empty() || mask[i])) continue;
    const double x = values[i];
    if (!(x >= min && x <= max)) continue;
    const int bin = std::min(bins - 1, static_cast<int>((x - min) / width));
    ++histogram.counts[bin];
  }
  return histogram;
}

void RenderHistogram(const Histogram& histogram, const std::string& path,
                     const HistogramRenderOptions& options) {
  if (histogram.counts.empty()) throw Error(path, "the histogram has no bins");
  if (options.width < 16 || options.height < 16) {
    throw Error(path, fmt::format("image size {}x{} is too small", options.width, options.height));
  }
  RequireWritableTarget(path);
  void* const display = SharedDisplayConnection(path);
  const int bins = static_cast<int>(histogram.counts.size());
  const double width = (histogram.max - histogram.min) / bins;
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> centres;
  centres->SetName(options.x_label.empty() ? "value" : options.x_label.c_str());
  vtkNew<vtkDoubleArray> heights;
  heights->SetName("log10(count) + 1");
  table->AddColumn(centres);
  table->AddColumn(heights);
  table->SetNumberOfRows(bins);
  long largest = 0;
  for (int b = 0; b < bins; ++b) {
    const long count = histogram.counts[b];
    largest = std::max(largest, count);
    table->SetValue(b, 0, histogram.min + (b + 0.5) * width);
    // log10(count) + 1: a bin with one value still shows a bar of height 1 (one decade above
    // the axis at 0.1); an empty bin shows none.
    table->SetValue(b, 1, count > 0 ? std::log10(static_cast<double>(count)) + 1 : 0.0);
  }

  vtkNew<vtkChartXY> chart;
  chart->SetTitle(options.title.c_str());
  chart->SetBarWidthFraction(0.95f);
  chart->SetShowLegend(false);
  vtkPlot* bars = chart->AddPlot(vtkChart::BAR);
  bars->SetInputData(table, 0, 1);
  bars->SetColor(70, 110, 180, 255);

  const int decades = std::max(1, static_cast<int>(std::ceil(std::log10(std::max(1L, largest)))));
  vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
  left->SetTitle("count (log scale)");
  vtkNew<vtkDoubleArray> ticks;
  vtkNew<vtkStringArray> labels;
  for (int d = 0; d <= decades; ++d) {
    ticks->InsertNextValue(d + 1);
    labels->InsertNextValue(CountLabel(d));
  }
  left->SetCustomTickPositions(ticks, labels);
  left->SetBehavior(vtkAxis::FIXED);
  left->SetRange(0, decades + 1.15);
  vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
  bottom->SetTitle(options.x_label.c_str());
  bottom->SetBehavior(vtkAxis::FIXED);
  bottom->SetRange(histogram.min, histogram.max);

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

}  // namespace formwork::render
