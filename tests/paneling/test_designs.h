// SPDX-License-Identifier: MIT
// Designs with known answers, built in code for the paneling tests: a parametric surface
// sampled on a grid; the layout is the grid's quads at panel size, the reference surface the
// same grid refined `refine` times and triangulated, so every layout vertex lies on F.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formwork/mesh.h"
#include "formwork/paneling_design.h"

namespace formwork::paneling_test {

using Surface = std::function<Eigen::Vector3d(double u, double v)>;

inline PanelingDesign GridDesign(const Surface& surface, int nu, int nv, int refine = 4) {
  PanelingDesign design;
  design.path = "test-design";
  const int fu = nu * refine, fv = nv * refine;
  Positions positions((fu + 1) * (fv + 1), 3);
  for (int j = 0; j <= fv; ++j) {
    for (int i = 0; i <= fu; ++i) {
      positions.row(j * (fu + 1) + i) = surface(static_cast<double>(i) / fu, static_cast<double>(j) / fv).transpose();
    }
  }
  FaceIndices faces(2 * fu * fv, 3);
  int f = 0;
  for (int j = 0; j < fv; ++j) {
    for (int i = 0; i < fu; ++i) {
      const int a = j * (fu + 1) + i, b = a + 1, c = a + fu + 2, d = a + fu + 1;
      faces.row(f++) << a, b, c;
      faces.row(f++) << a, c, d;
    }
  }
  design.reference = Mesh::FromArrays(positions, faces, "test reference");
  design.layout.path = "test-layout";
  design.layout.positions.resize((nu + 1) * (nv + 1), 3);
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      design.layout.positions.row(j * (nu + 1) + i) =
          surface(static_cast<double>(i) / nu, static_cast<double>(j) / nv).transpose();
    }
  }
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const int a = j * (nu + 1) + i;
      design.layout.faces.push_back({a, a + 1, a + nu + 2, a + nu + 1});
      design.layout.face_lines.push_back(0);
    }
  }
  // A simple cost set in the spirit of glass: planes need no mold, single-curved molds are
  // cheap, double-curved dear, freeform dearest.
  design.costs.name = "test";
  design.costs.types["panel.plane"] = {0.0, 1.0, false};
  design.costs.types["panel.cylinder"] = {5.0, 1.5, false};
  design.costs.types["panel.paraboloid"] = {20.0, 2.0, false};
  design.costs.types["panel.torus"] = {20.0, 2.0, false};
  design.costs.types["panel.cubic"] = {50.0, 3.0, false};
  design.panel_types = {"panel.plane", "panel.cylinder", "panel.paraboloid", "panel.torus", "panel.cubic"};
  return design;
}

/// Hyperbolic paraboloid z = sag (x^2/(W/2)^2 - y^2/(H/2)^2) over W x H metres.
inline PanelingDesign HyparDesign(double width, double height, double sag, double panel) {
  const int nu = static_cast<int>(std::lround(width / panel)), nv = static_cast<int>(std::lround(height / panel));
  return GridDesign(
      [=](double u, double v) {
        const double x = (u - 0.5) * width, y = (v - 0.5) * height;
        return Eigen::Vector3d(x, y, sag * (x * x / (0.25 * width * width) - y * y / (0.25 * height * height)));
      },
      nu, nv);
}

/// A cylinder of `radius` around the y axis, `angle` radians of arc, `height` along the axis.
inline PanelingDesign CylinderDesign(double radius, double angle, double height, double panel) {
  const int nu = static_cast<int>(std::lround(radius * angle / panel)), nv = static_cast<int>(std::lround(height / panel));
  return GridDesign(
      [=](double u, double v) {
        const double phi = (u - 0.5) * angle;
        return Eigen::Vector3d(radius * std::sin(phi), v * height, radius * std::cos(phi));
      },
      nu, nv);
}

/// A freeform roof: one Gaussian bump z = rise exp(-(x^2 + y^2) / (2 sigma^2)) over W x H
/// metres centred at the origin, the kind of design of Fig. 4.11 (no panel type fits every
/// segment, curvature of both signs).
inline PanelingDesign BumpDesign(double width, double height, double rise, double sigma, double panel) {
  const int nu = static_cast<int>(std::lround(width / panel)), nv = static_cast<int>(std::lround(height / panel));
  return GridDesign(
      [=](double u, double v) {
        const double x = (u - 0.5) * width, y = (v - 0.5) * height;
        return Eigen::Vector3d(x, y, rise * std::exp(-(x * x + y * y) / (2 * sigma * sigma)));
      },
      nu, nv);
}

/// A flat plane W x H.
inline PanelingDesign PlaneDesign(double width, double height, double panel) {
  const int nu = static_cast<int>(std::lround(width / panel)), nv = static_cast<int>(std::lround(height / panel));
  return GridDesign([=](double u, double v) { return Eigen::Vector3d(u * width, v * height, 0.0); }, nu, nv);
}

}  // namespace formwork::paneling_test
