// SPDX-License-Identifier: MIT
// Parsing of image constraints files (docs/image_deformation.md) into an ImageDeformationSetup,
// with one-line messages naming the file, the entry and the problem.
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/image_deformation.h"
#include "json_entry.h"

namespace formwork {
namespace {

using Json = nlohmann::json;
using json_entry::Entry;

// A point [x, y] inside the image [0, w] x [0, h].
Eigen::Vector2d ParsePoint(const Entry& entry, int width, int height) {
  if (!entry.value().is_array() || entry.value().size() != 2) {
    entry.Fail(fmt::format("expected a point [x, y] in pixels, got {}", entry.value().dump()));
  }
  const Eigen::Vector2d p(entry.Element(0).Number(), entry.Element(1).Number());
  if (!(p.x() >= 0 && p.x() <= width && p.y() >= 0 && p.y() <= height)) {
    entry.Fail(fmt::format("({}, {}) is outside the {}x{} image", p.x(), p.y(), width, height));
  }
  return p;
}

std::vector<Eigen::Vector2d> ParsePoints(const Entry& entry, int width, int height) {
  if (!entry.value().is_array()) entry.Fail("expected a list of points [[x, y], ...]");
  std::vector<Eigen::Vector2d> points;
  for (size_t k = 0; k < entry.value().size(); ++k) points.push_back(ParsePoint(entry.Element(k), width, height));
  return points;
}

// Points that may lie anywhere (pin destinations), only finite.
std::vector<Eigen::Vector2d> ParseDestinations(const Entry& entry) {
  if (!entry.value().is_array()) entry.Fail("expected a list of points [[x, y], ...]");
  std::vector<Eigen::Vector2d> points;
  for (size_t k = 0; k < entry.value().size(); ++k) {
    const Entry e = entry.Element(k);
    if (!e.value().is_array() || e.value().size() != 2) e.Fail("expected a point [x, y] in pixels");
    points.emplace_back(e.Element(0).Number(), e.Element(1).Number());
  }
  return points;
}

// Orientation of (a, b, c): > 0 counter-clockwise in (x, y).
double Orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Closed segments ab and cd share a point.
bool SegmentsTouch(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double o1 = Orientation(a, b, c), o2 = Orientation(a, b, d);
  const double o3 = Orientation(c, d, a), o4 = Orientation(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  auto on_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
    return r.x() >= std::min(p.x(), q.x()) && r.x() <= std::max(p.x(), q.x()) && r.y() >= std::min(p.y(), q.y()) &&
           r.y() <= std::max(p.y(), q.y());
  };
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

// Polylines need two distinct points and no zero-length segment; polygons three points, a
// non-zero area and no self-intersection.
void CheckCurve(const Entry& entry, const std::vector<Eigen::Vector2d>& points, bool closed) {
  const size_t n = points.size();
  if (n < (closed ? 3u : 2u)) {
    entry.Fail(fmt::format("a {} needs at least {} points, got {}", closed ? "polygon" : "polyline", closed ? 3 : 2, n));
  }
  const size_t segments = closed ? n : n - 1;
  for (size_t i = 0; i < segments; ++i) {
    if ((points[(i + 1) % n] - points[i]).norm() == 0) {
      entry.Fail(fmt::format("points {} and {} coincide (a zero-length segment)", i, (i + 1) % n));
    }
  }
  if (!closed) return;
  double area = 0;
  for (size_t i = 0; i < n; ++i) area += Orientation(Eigen::Vector2d::Zero(), points[i], points[(i + 1) % n]);
  if (std::abs(area) == 0) entry.Fail("the polygon has zero area");
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      // Neighbouring edges share an endpoint by construction.
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;
      if (SegmentsTouch(points[i], points[(i + 1) % n], points[j], points[(j + 1) % n])) {
        entry.Fail(fmt::format("the polygon intersects itself (edges {} and {})", i, j));
      }
    }
  }
}

void ParseTargetOrFactor(const Entry& e, ImageConstraint& c) {
  if (e.Has("target") == e.Has("factor")) e.Fail("give exactly one of 'target' and 'factor'");
  if (e.Has("target")) c.target = e.Child("target").PositiveNumber();
  if (e.Has("factor")) c.factor = e.Child("factor").PositiveNumber();
}

ImageConstraint ParseConstraint(const Entry& entry, int width, int height, size_t index) {
  if (!entry.value().is_object() || !entry.Has("type")) entry.Fail("expected an object with a 'type'");
  ImageConstraint c;
  c.type = entry.Child("type").String();
  c.label = fmt::format("constraints[{}] ({})", index, c.type);
  if (entry.Has("weight")) c.weight = entry.Child("weight").PositiveNumber();
  if (c.type == "pin") {
    entry.RequireObject({"type", "points", "to", "soft", "weight"});
    c.points = ParsePoints(entry.Child("points"), width, height);
    if (c.points.empty()) entry.Child("points").Fail("no points");
    if (entry.Has("to")) {
      c.to = ParseDestinations(entry.Child("to"));
      if (c.to.size() != c.points.size()) {
        entry.Child("to").Fail(fmt::format("{} destinations for {} points", c.to.size(), c.points.size()));
      }
    }
    if (entry.Has("soft")) c.soft = entry.Child("soft").Boolean();
  } else if (c.type == "straight") {
    entry.RequireObject({"type", "polyline", "weight"});
    c.points = ParsePoints(entry.Child("polyline"), width, height);
    CheckCurve(entry.Child("polyline"), c.points, false);
  } else if (c.type == "path_curvature") {
    entry.RequireObject({"type", "polyline", "target", "weight"});
    c.points = ParsePoints(entry.Child("polyline"), width, height);
    CheckCurve(entry.Child("polyline"), c.points, false);
    c.target = entry.Child("target").NonNegativeNumber();
  } else if (c.type == "length") {
    entry.RequireObject({"type", "polyline", "target", "factor", "weight"});
    c.points = ParsePoints(entry.Child("polyline"), width, height);
    CheckCurve(entry.Child("polyline"), c.points, false);
    ParseTargetOrFactor(entry, c);
  } else if (c.type == "area") {
    entry.RequireObject({"type", "polygon", "target", "factor", "weight"});
    c.points = ParsePoints(entry.Child("polygon"), width, height);
    CheckCurve(entry.Child("polygon"), c.points, true);
    ParseTargetOrFactor(entry, c);
  } else if (c.type == "triangles") {
    entry.RequireObject({"type", "polygon", "angle_deg", "keep_area", "weight"});
    if (entry.Has("polygon")) {
      c.points = ParsePoints(entry.Child("polygon"), width, height);
      CheckCurve(entry.Child("polygon"), c.points, true);
    }
    if (entry.Has("angle_deg")) {
      const double angle = entry.Child("angle_deg").PositiveNumber();
      if (angle >= 180) entry.Child("angle_deg").Fail(fmt::format("must be below 180, got {}", angle));
      c.angle_deg = angle;
    }
    if (entry.Has("keep_area")) c.keep_area = entry.Child("keep_area").Boolean();
    if (!c.angle_deg && !c.keep_area) entry.Fail("give 'angle_deg', 'keep_area': true, or both");
  } else {
    entry.Child("type").Fail(fmt::format(
        "unknown constraint type '{}' (expected pin, straight, path_curvature, length, area or triangles)", c.type));
  }
  return c;
}

void ParseMesh(const Entry& entry, ImageMeshOptions& options) {
  entry.RequireObject({"max_edge_px", "curve_edge_px", "min_angle_deg"});
  if (entry.Has("max_edge_px")) options.max_edge_px = entry.Child("max_edge_px").PositiveNumber();
  if (entry.Has("curve_edge_px")) {
    options.curve_edge_px = entry.Child("curve_edge_px").PositiveNumber();
    if (options.curve_edge_px > options.max_edge_px) {
      entry.Child("curve_edge_px").Fail(fmt::format("must not exceed max_edge_px ({})", options.max_edge_px));
    }
  }
  if (entry.Has("min_angle_deg")) {
    options.min_angle_deg = entry.Child("min_angle_deg").PositiveNumber();
    if (options.min_angle_deg > 30) entry.Child("min_angle_deg").Fail("must be at most 30 degrees");
  }
}

void ParseWeights(const Entry& entry, DeformationWeights& weights) {
  entry.RequireObject({"conformal", "areal", "position", "conformal_form"});
  if (entry.Has("conformal")) weights.conformal = entry.Child("conformal").NonNegativeNumber();
  if (entry.Has("areal")) weights.areal = entry.Child("areal").NonNegativeNumber();
  if (entry.Has("position")) weights.position = entry.Child("position").NonNegativeNumber();
  if (entry.Has("conformal_form")) weights.conformal_form = json_entry::ConformalForm(entry.Child("conformal_form"));
}

void ParseSalience(const Entry& entry, const std::string& source, ImageSalience& salience) {
  entry.RequireObject({"image", "min", "max"});
  const std::filesystem::path image = entry.Child("image").String();
  salience.image = image.is_absolute() ? image.string()
                                       : (std::filesystem::path(source).parent_path() / image).string();
  if (entry.Has("min")) salience.min = entry.Child("min").NonNegativeNumber();
  if (entry.Has("max")) salience.max = entry.Child("max").NonNegativeNumber();
  if (salience.max < salience.min) entry.Fail(fmt::format("max ({}) is below min ({})", salience.max, salience.min));
}

void ParseOutput(const Entry& entry, ImageWarpOptions& output) {
  entry.RequireObject({"framing", "width", "height", "supersampling", "background"});
  if (entry.Has("framing")) {
    const Entry e = entry.Child("framing");
    const std::string name = e.String();
    if (name == "keep_size") {
      output.framing = ImageFraming::kKeepSize;
    } else if (name == "fit_all") {
      output.framing = ImageFraming::kFitAll;
    } else if (name == "crop") {
      output.framing = ImageFraming::kCropValid;
    } else {
      e.Fail(fmt::format("unknown framing '{}' (expected keep_size, fit_all or crop)", name));
    }
  }
  auto size = [&](const char* key, int& value) {
    if (!entry.Has(key)) return;
    value = entry.Child(key).Integer();
    if (value < 0 || value > 16384) entry.Child(key).Fail(fmt::format("must be in [0, 16384], got {}", value));
  };
  size("width", output.width);
  size("height", output.height);
  if (entry.Has("supersampling")) {
    output.supersampling = entry.Child("supersampling").Integer();
    if (output.supersampling < 1 || output.supersampling > 8) {
      entry.Child("supersampling").Fail(fmt::format("must be in [1, 8], got {}", output.supersampling));
    }
  }
  if (entry.Has("background")) {
    const Entry e = entry.Child("background");
    if (!e.value().is_array() || e.value().size() != 4) e.Fail("expected [r, g, b, a] in [0, 255]");
    for (size_t k = 0; k < 4; ++k) {
      const double v = e.Element(k).Number();
      if (!(v >= 0 && v <= 255)) e.Element(k).Fail(fmt::format("must be in [0, 255], got {}", v));
      output.background[static_cast<int>(k)] = static_cast<float>(v);
    }
  }
}

}  // namespace

ImageDeformationSetup ParseImageDeformationSetup(const Json& document, int width, int height,
                                                 const std::string& source) {
  const Entry root(document, source, "");
  root.RequireObject({"mesh", "weights", "salience", "constraints", "output", "solver", "description"});
  ImageDeformationSetup setup;
  if (root.Has("mesh")) ParseMesh(root.Child("mesh"), setup.mesh);
  if (root.Has("weights")) ParseWeights(root.Child("weights"), setup.deformation.weights);
  if (root.Has("salience")) {
    setup.salience.emplace();
    ParseSalience(root.Child("salience"), source, *setup.salience);
  }
  if (root.Has("constraints")) {
    const Entry list = root.Child("constraints");
    if (!list.value().is_array()) list.Fail("expected a list of constraints");
    for (size_t k = 0; k < list.value().size(); ++k) {
      setup.constraints.push_back(ParseConstraint(list.Element(k), width, height, k));
    }
  }
  if (root.Has("output")) ParseOutput(root.Child("output"), setup.output);
  if (root.Has("solver")) {
    // The solver entry of deformation constraints files, plus the image-only start choice.
    const Entry solver = root.Child("solver");
    json_entry::ParseSolverEntry(solver, setup.deformation, {"straight_line_start"});
    if (solver.Has("straight_line_start")) {
      setup.straight_line_start = solver.Child("straight_line_start").Boolean();
    }
  }
  return setup;
}

ImageDeformationSetup ReadImageDeformationSetup(const std::string& path, int width, int height) {
  return ParseImageDeformationSetup(json_entry::ReadJsonFile(path, "image constraints file"), width, height, path);
}

}  // namespace formwork
