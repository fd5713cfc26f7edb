// SPDX-License-Identifier: MIT
// Closest points on a subdivision-surface reference (BENCHMARKS.md): reading a subd_roof design
// (cage, patch table, tessellation, refined layout) and closest-point queries near F on the
// limit surface against the same queries on the tessellation mesh alone.
//   python3 scripts/make_panel_design.py subd_roof --panel-size 2 --out /tmp/subd_roof
//   FORMWORK_SUBD_DESIGN=/tmp/subd_roof/subd_roof.json <build>/bench/subdivision_closest_bench
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "formwork/paneling_design.h"
#include "formwork/reference_surface.h"
#include "formwork/subdivision_surface.h"

namespace {

using formwork::PanelingDesign;
using formwork::ReferenceSurface;

const char* DesignPath() {
  const char* path = std::getenv("FORMWORK_SUBD_DESIGN");
  return path && *path ? path : nullptr;
}

const PanelingDesign& Design() {
  static const PanelingDesign design = formwork::ReadPanelingDesign(DesignPath());
  return design;
}

// Layout vertices moved by up to 5 cm in every coordinate: queries like the curve network's.
std::vector<Eigen::Vector3d> Queries() {
  std::mt19937 random(1);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  std::vector<Eigen::Vector3d> queries;
  const Eigen::MatrixX3d& p = Design().layout.positions;
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    queries.push_back(p.row(v).transpose() + Eigen::Vector3d(offset(random), offset(random), offset(random)));
  }
  return queries;
}

void BM_ReadDesign(benchmark::State& state) {
  if (!DesignPath()) return state.SkipWithError("set FORMWORK_SUBD_DESIGN to a subd_roof.json");
  for (auto _ : state) benchmark::DoNotOptimize(formwork::ReadPanelingDesign(DesignPath()));
  state.counters["panels"] = static_cast<double>(Design().layout.faces.size());
  state.counters["triangles"] = Design().reference.num_faces();
}

void BM_ClosestOnLimit(benchmark::State& state) {
  if (!DesignPath()) return state.SkipWithError("set FORMWORK_SUBD_DESIGN to a subd_roof.json");
  const ReferenceSurface reference(Design().limit_surface);
  const std::vector<Eigen::Vector3d> queries = Queries();
  for (auto _ : state) {
    for (const Eigen::Vector3d& q : queries) benchmark::DoNotOptimize(reference.Closest(q));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(queries.size()));
}

void BM_ClosestOnTessellation(benchmark::State& state) {
  if (!DesignPath()) return state.SkipWithError("set FORMWORK_SUBD_DESIGN to a subd_roof.json");
  const ReferenceSurface reference(Design().reference);
  const std::vector<Eigen::Vector3d> queries = Queries();
  for (auto _ : state) {
    for (const Eigen::Vector3d& q : queries) benchmark::DoNotOptimize(reference.Closest(q));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(queries.size()));
}

BENCHMARK(BM_ReadDesign)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosestOnLimit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosestOnTessellation)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
