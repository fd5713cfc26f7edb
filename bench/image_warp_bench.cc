// SPDX-License-Identifier: MIT
// WarpImage (thesis 3.5) on a 1000 x 700 RGB photo triangulated as a 120 x 84 grid (20,160
// triangles) under a smooth bend, at supersampling 1 to 4, for each framing. Wall time per
// render (real time: the renderer is parallel) and, as a counter, the CPU seconds of all
// threads per render, which shared machines distort less than wall time.
// Arguments: framing (0 keep size, 1 fit all, 2 crop valid), supersampling.
#include <benchmark/benchmark.h>

#include <cmath>

#include "process_cpu_time.h"
#include "formwork/image_warp.h"

namespace {

using formwork::bench::ProcessCpuSeconds;

struct Scene {
  formwork::Image photo;
  formwork::Positions rest, deformed;
  formwork::FaceIndices faces;
};

const Scene& BentPhoto() {
  static const Scene scene = [] {
    Scene s;
    const int width = 1000, height = 700, columns = 120, rows = 84;
    s.photo.width = width;
    s.photo.height = height;
    s.photo.channels = 3;
    s.photo.pixels.resize(static_cast<size_t>(width) * height * 3);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        s.photo.at(x, y, 0) = static_cast<std::uint8_t>((x * 7 + y * 3) & 255);
        s.photo.at(x, y, 1) = static_cast<std::uint8_t>(128 + 100 * std::sin(x * 0.05));
        s.photo.at(x, y, 2) = static_cast<std::uint8_t>(((x / 16 + y / 16) % 2) * 200);
      }
    }
    s.rest.resize((columns + 1) * (rows + 1), 3);
    s.deformed.resize(s.rest.rows(), 3);
    for (int j = 0; j <= rows; ++j) {
      for (int i = 0; i <= columns; ++i) {
        const double x = double(width) * i / columns, y = double(height) * j / rows;
        s.rest.row(j * (columns + 1) + i) << x, y, 0;
        s.deformed.row(j * (columns + 1) + i) << x + 40 * std::sin(M_PI * y / height),
            y + 35 * std::sin(M_PI * x / width), 0;
      }
    }
    s.faces.resize(columns * rows * 2, 3);
    int f = 0;
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < columns; ++i) {
        const int a = j * (columns + 1) + i, b = a + 1, c = a + columns + 1, d = c + 1;
        s.faces.row(f++) << a, b, d;
        s.faces.row(f++) << a, d, c;
      }
    }
    return s;
  }();
  return scene;
}

void BM_WarpImage(benchmark::State& state) {
  const Scene& scene = BentPhoto();
  formwork::ImageWarpOptions options;
  options.framing = static_cast<formwork::ImageFraming>(state.range(0));
  options.supersampling = static_cast<int>(state.range(1));
  double cpu = 0, coverage = 0;
  for (auto _ : state) {
    const double before = ProcessCpuSeconds();
    const formwork::ImageWarp warp =
        formwork::WarpImage(scene.photo, scene.rest, scene.deformed, scene.faces, options);
    cpu += ProcessCpuSeconds() - before;
    coverage = warp.coverage;
    benchmark::DoNotOptimize(warp.image.pixels.data());
  }
  state.counters["cpu_s_per_render"] = cpu / state.iterations();
  state.counters["coverage"] = coverage;
  state.counters["triangles"] = static_cast<double>(scene.faces.rows());
}

BENCHMARK(BM_WarpImage)
    ->ArgsProduct({{0, 1, 2}, {1, 3}})
    ->Args({0, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
