// SPDX-License-Identifier: MIT
#include "strip_design.h"

#include <fstream>
#include <tuple>

namespace formwork_gui {
namespace testing {

std::string WriteStripDesign(const QString& folder) {
  const double width = 8.0, height = 4.0;
  const int nu = 4, nv = 2, refine = 4;
  auto surface = [&](double u, double v) {
    const double x = (u - 0.5) * width, y = (v - 0.5) * height;
    return std::make_tuple(x, y, x > 0 ? 0.08 * x * x : 0.0);
  };
  auto write_grid = [&](const std::string& path, int cu, int cv, bool triangles) {
    std::ofstream out(path);
    out.precision(17);
    for (int j = 0; j <= cv; ++j) {
      for (int i = 0; i <= cu; ++i) {
        const auto [x, y, z] = surface(static_cast<double>(i) / cu, static_cast<double>(j) / cv);
        out << "v " << x << ' ' << y << ' ' << z << '\n';
      }
    }
    for (int j = 0; j < cv; ++j) {
      for (int i = 0; i < cu; ++i) {
        const int a = j * (cu + 1) + i + 1, b = a + 1, c = a + cu + 2, d = a + cu + 1;
        if (triangles) {
          out << "f " << a << ' ' << b << ' ' << c << "\nf " << a << ' ' << c << ' ' << d << '\n';
        } else {
          out << "f " << a << ' ' << b << ' ' << c << ' ' << d << '\n';
        }
      }
    }
  };
  const std::string dir = folder.toStdString();
  write_grid(dir + "/strip_reference.obj", nu * refine, nv * refine, true);
  write_grid(dir + "/strip_layout.obj", nu, nv, false);
  const std::string design = dir + "/strip.json";
  std::ofstream(design) << R"({"reference": "strip_reference.obj", "layout": "strip_layout.obj",
    "panel_types": ["panel.plane", "panel.cylinder", "panel.paraboloid"], "iterations": 2})";
  return design;
}

}  // namespace testing
}  // namespace formwork_gui
