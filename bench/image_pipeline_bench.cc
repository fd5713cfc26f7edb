// SPDX-License-Identifier: MIT
// The phases of `formwork image` on the issue-5 fisheye case, each repeated in one process so
// that a shared machine's noise averages out: the triangulation alone (ImageSolveMesh) and the
// whole DeformImage (triangulation, solve, rendering), as wall time and, as a counter, the CPU
// seconds of all threads per run.
//
// The case is the one bench/run_image_bench.sh writes: FORMWORK_IMAGE_BENCH_CASE names its folder
// (default /tmp/formwork-image-bench, holding fisheye.png and fisheye.json). Plugins come from
// the engine's default folders, as for the CLI.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "process_cpu_time.h"
#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/plugin_loader.h"

namespace {

using formwork::bench::ProcessCpuSeconds;

struct FisheyeCase {
  formwork::Image photo;
  formwork::ImageDeformationSetup setup;
};

const FisheyeCase& Case() {
  static const FisheyeCase fisheye = [] {
    const char* folder = std::getenv("FORMWORK_IMAGE_BENCH_CASE");
    const std::string dir = folder != nullptr ? folder : "/tmp/formwork-image-bench";
    FisheyeCase c;
    c.photo = formwork::ReadImage(dir + "/fisheye.png");
    c.setup = formwork::ReadImageDeformationSetup(dir + "/fisheye.json", c.photo.width, c.photo.height);
    return c;
  }();
  return fisheye;
}

void BM_Triangulate(benchmark::State& state) {
  const FisheyeCase& c = Case();
  const double cpu_start = ProcessCpuSeconds();
  for (auto _ : state) {
    formwork::ImageMesh mesh = formwork::ImageSolveMesh(c.photo.width, c.photo.height, c.setup);
    benchmark::DoNotOptimize(mesh.mesh.num_vertices());
  }
  state.counters["cpu_s"] = (ProcessCpuSeconds() - cpu_start) / static_cast<double>(state.iterations());
}

void BM_DeformImage(benchmark::State& state) {
  const FisheyeCase& c = Case();
  formwork::PluginRegistry& registry = formwork::GlobalPluginRegistry();
  double triangulate = 0, solve = 0, render = 0;
  const double cpu_start = ProcessCpuSeconds();
  for (auto _ : state) {
    const formwork::ImageDeformationResult result = formwork::DeformImage(c.photo, c.setup, registry);
    triangulate += result.triangulate_seconds;
    solve += result.solve_seconds;
    render += result.render_seconds;
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["cpu_s"] = (ProcessCpuSeconds() - cpu_start) / runs;
  state.counters["triangulate_s"] = triangulate / runs;
  state.counters["solve_s"] = solve / runs;
  state.counters["render_s"] = render / runs;
}

}  // namespace

BENCHMARK(BM_Triangulate)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DeformImage)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

BENCHMARK_MAIN();
