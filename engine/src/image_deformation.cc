// SPDX-License-Identifier: MIT
// The image deformation pipeline: constraints in pixels -> triangulation with the curves as
// constraint edges -> planar deformation (DeformationSetup::planar) -> rendering.
#include "formwork/image_deformation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <regex>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/geometry.h"
#include "formwork/surface_path.h"
#include "formwork/image_straight_start.h"

namespace formwork {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Straightness must dominate the preservation energies (Fig. 3.14) so that lines come out
// straight to a fraction of a pixel; the deviation falls about as 1 / weight (fisheye case of
// tests/python/test_image.py: 0.10 px RMS at weight 1, 0.034 at 3, 0.01 at 10). From the
// photo's mesh higher weights cost Gauss-Newton iterations (the line search shortens the first
// steps: 7 on the 1000-pixel fisheye case at weight 1, 9 at 5, 10 at 10, 28 at 300, 37 at
// 1000); from the straight-line start it takes 2 or 3 at any of these weights.
constexpr double kStraightDefaultWeight = 5.0;
// Pins are hard unless `soft`; a soft pin's default weight.
constexpr double kSoftPinDefaultWeight = 1.0;

// Where each constraint's geometry went in the triangulation input.
struct ConstraintGeometry {
  int curve = -1;           // index into the curves given to TriangulateImage
  int first_point = -1;     // pins: index of the first pinned point
};

bool UsesCurve(const ImageConstraint& c) {
  return c.type == "straight" || c.type == "path_curvature" || c.type == "length" || c.type == "area" ||
         (c.type == "triangles" && !c.points.empty());
}

SurfacePath PathThrough(const Mesh& mesh, const std::vector<int>& vertices) {
  SurfacePath path;
  for (int v : vertices) path.points.push_back(MeshPointAtVertex(mesh, v));
  return path;
}

std::vector<Eigen::Vector2d> ChainPoints(const Positions& positions, const std::vector<int>& vertices) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(vertices.size());
  for (int v : vertices) points.emplace_back(positions(v, 0), positions(v, 1));
  return points;
}

// Rewrites "curves[k]" / "points[k]" in a triangulation error into the constraint's label.
[[noreturn]] void RethrowWithLabels(const Error& error, const std::vector<std::string>& curve_labels,
                                    const std::vector<std::string>& point_labels) {
  std::string message = error.what();
  auto replace = [&](const char* name, const std::vector<std::string>& labels) {
    const std::regex pattern(std::string(name) + "\\[(\\d+)\\]");
    std::smatch match;
    if (std::regex_search(message, match, pattern)) {
      const size_t k = std::stoul(match[1].str());
      if (k < labels.size()) message.replace(match.position(0), match.length(0), labels[k]);
    }
  };
  replace("curves", curve_labels);
  replace("points", point_labels);
  throw Error("image", message);
}

// Angles of face f at its three corners (radians), in Mesh::faces() order.
Eigen::Vector3d FaceAngles(const Positions& p, const FaceIndices& faces, int f) {
  Eigen::Vector3d angles;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d a = p.row(faces(f, i)), b = p.row(faces(f, (i + 1) % 3)), c = p.row(faces(f, (i + 2) % 3));
    angles[i] = std::atan2((b - a).cross(c - a).norm(), (b - a).dot(c - a));
  }
  return angles;
}

// RMS deviation of the corner angles of `faces` from `target` (degrees).
double AngleDeviationDeg(const Positions& p, const FaceIndices& all, const std::vector<int>& faces, double target) {
  double sum = 0;
  for (int f : faces) sum += (FaceAngles(p, all, f).array() * (180.0 / M_PI) - target).square().sum();
  return faces.empty() ? 0 : std::sqrt(sum / (3.0 * faces.size()));
}

// RMS relative change of the areas of `faces` between two geometries.
double AreaChange(const Positions& before, const Positions& after, const FaceIndices& all, const std::vector<int>& faces) {
  double sum = 0;
  for (int f : faces) {
    const Eigen::Vector3d a0 = before.row(all(f, 0)), b0 = before.row(all(f, 1)), c0 = before.row(all(f, 2));
    const Eigen::Vector3d a1 = after.row(all(f, 0)), b1 = after.row(all(f, 1)), c1 = after.row(all(f, 2));
    const double area0 = (b0 - a0).cross(c0 - a0).norm(), area1 = (b1 - a1).cross(c1 - a1).norm();
    sum += std::pow(area1 / area0 - 1.0, 2);
  }
  return faces.empty() ? 0 : std::sqrt(sum / faces.size());
}


// Bilinear samples of a per-pixel weight map at the vertices (pixel centres at half-integers,
// clamped at the border like SampleBilinear), checked positive so the energies stay weighted.
Eigen::VectorXd SampleWeightMap(const Eigen::MatrixXf& map, const Positions& rest) {
  const int height = static_cast<int>(map.rows()), width = static_cast<int>(map.cols());
  Eigen::VectorXd weights(rest.rows());
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    const double x = std::clamp(rest(v, 0) - 0.5, 0.0, width - 1.0);
    const double y = std::clamp(rest(v, 1) - 0.5, 0.0, height - 1.0);
    const int x0 = std::min(static_cast<int>(x), width - 1), y0 = std::min(static_cast<int>(y), height - 1);
    const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
    const double fx = x - x0, fy = y - y0;
    weights[v] = (1 - fy) * ((1 - fx) * map(y0, x0) + fx * map(y0, x1)) + fy * ((1 - fx) * map(y1, x0) + fx * map(y1, x1));
    if (!(weights[v] > 0)) {
      throw Error("salience", fmt::format("the weight at vertex {} is {}; salience weights must be positive", v, weights[v]));
    }
  }
  return weights;
}
}  // namespace

std::pair<double, double> LineDeviation(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 3) return {0.0, 0.0};
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  // The line's normal is the eigenvector of the smallest eigenvalue (total least squares).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  const Eigen::Vector2d normal = eigen.eigenvectors().col(0);
  double sum = 0, worst = 0;
  for (const auto& p : points) {
    const double d = std::abs((p - mean).dot(normal));
    sum += d * d;
    worst = std::max(worst, d);
  }
  return {std::sqrt(sum / points.size()), worst};
}

namespace {

// The photo's triangulation for `setup`: every curve of a constraint and every pinned point
// are constraints of it (`geometry` says where each constraint's went). Triangulation errors
// name the constraint.
ImageMesh TriangulateForConstraints(int width, int height, const ImageDeformationSetup& setup,
                                    std::vector<ConstraintGeometry>* geometry) {
  std::vector<ImageCurve> curves;
  std::vector<Eigen::Vector2d> points;
  std::vector<std::string> curve_labels, point_labels;
  geometry->assign(setup.constraints.size(), ConstraintGeometry{});
  for (size_t k = 0; k < setup.constraints.size(); ++k) {
    const ImageConstraint& c = setup.constraints[k];
    if (c.type == "pin") {
      (*geometry)[k].first_point = static_cast<int>(points.size());
      for (size_t j = 0; j < c.points.size(); ++j) {
        points.push_back(c.points[j]);
        point_labels.push_back(fmt::format("{} point {}", c.label, j));
      }
    } else if (UsesCurve(c)) {
      (*geometry)[k].curve = static_cast<int>(curves.size());
      curves.push_back({c.points, c.type == "area" || c.type == "triangles"});
      curve_labels.push_back(c.label);
    }
  }
  try {
    return TriangulateImage(width, height, curves, points, setup.mesh);
  } catch (const Error& error) {
    RethrowWithLabels(error, curve_labels, point_labels);
  }
}

}  // namespace

ImageMesh ImageSolveMesh(int width, int height, const ImageDeformationSetup& setup) {
  std::vector<ConstraintGeometry> geometry;
  return TriangulateForConstraints(width, height, setup, &geometry);
}

ImageDeformationResult DeformImage(const Image& photo, const ImageDeformationSetup& setup,
                                   const PluginRegistry& registry) {
  const auto start = Clock::now();
  if (photo.empty()) throw Error("image", "the photo is empty");
  if (setup.deformation.weights.curvature != 0) {
    throw Error("weights.curvature", "image deformation has no curvature energy (the domain is flat)");
  }

  // 1. The triangulation, with every constraint's curve and pinned points as constraints.
  ImageDeformationResult result;
  auto phase = Clock::now();
  std::vector<ConstraintGeometry> geometry;
  result.mesh = TriangulateForConstraints(photo.width, photo.height, setup, &geometry);
  result.triangulate_seconds = SecondsSince(phase);
  const Mesh& mesh = result.mesh.mesh;
  const Positions& rest = mesh.positions();
  const FaceIndices& faces = mesh.faces();

  // 2. The deformation setup on this mesh.
  DeformationSetup deformation = setup.deformation;
  deformation.planar = true;
  deformation.constraints.clear();
  deformation.fixed.clear();
  if (setup.salience && setup.salience->weight_map.size() > 0) {
    const Eigen::MatrixXf& map = setup.salience->weight_map;
    if (map.rows() != photo.height || map.cols() != photo.width) {
      throw Error("salience", fmt::format("the weight map is {} x {} pixels, the photo {} x {}", map.cols(),
                                          map.rows(), photo.width, photo.height));
    }
    deformation.weights.vertex_weights = SampleWeightMap(map, rest);
  } else if (setup.salience) {
    const Image salience = ReadImage(setup.salience->image);
    const Eigen::MatrixXf gray = ToGray(salience);
    Image gray_image;
    gray_image.width = salience.width;
    gray_image.height = salience.height;
    gray_image.channels = 1;
    gray_image.pixels.resize(static_cast<size_t>(gray.size()));
    for (int y = 0; y < gray_image.height; ++y) {
      for (int x = 0; x < gray_image.width; ++x) {
        gray_image.at(x, y, 0) = static_cast<std::uint8_t>(std::lround(std::clamp(gray(y, x), 0.0f, 1.0f) * 255));
      }
    }
    // The salience image is stretched over the photo, so a half-size map works too.
    const double sx = double(salience.width) / photo.width, sy = double(salience.height) / photo.height;
    Eigen::VectorXd weights(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double luminance = SampleBilinear(gray_image, rest(v, 0) * sx, rest(v, 1) * sy)[0] / 255.0;
      weights[v] = setup.salience->min + (setup.salience->max - setup.salience->min) * luminance;
    }
    deformation.weights.vertex_weights = weights;
  }
  // Per constraint: the indices of its entries in deformation.constraints.
  std::vector<std::vector<size_t>> entries(setup.constraints.size());
  std::vector<std::vector<int>> triangle_faces(setup.constraints.size());
  for (size_t k = 0; k < setup.constraints.size(); ++k) {
    const ImageConstraint& c = setup.constraints[k];
    auto add = [&](DeformationConstraint d) {
      d.label = c.label;
      entries[k].push_back(deformation.constraints.size());
      deformation.constraints.push_back(std::move(d));
    };
    if (c.type == "pin") {
      for (size_t j = 0; j < c.points.size(); ++j) {
        DeformationConstraint d;
        d.type = "position";
        d.vertices = {result.mesh.point_vertices[static_cast<size_t>(geometry[k].first_point) + j]};
        if (!c.to.empty()) d.translate = Eigen::Vector3d(c.to[j].x() - c.points[j].x(), c.to[j].y() - c.points[j].y(), 0);
        d.soft = c.soft;
        if (c.soft) d.weight = c.weight.value_or(kSoftPinDefaultWeight);
        add(std::move(d));
      }
      continue;
    }
    const std::vector<int>& chain = geometry[k].curve >= 0 ? result.mesh.curve_vertices[geometry[k].curve]
                                                           : std::vector<int>{};
    DeformationConstraint d;
    d.weight = c.weight;
    if ((c.type == "straight" || c.type == "path_curvature") && chain.size() < 3) {
      // The polyline became a single mesh edge: it is straight whatever happens, and it has no
      // interior point where a curvature could be prescribed.
      if (c.type == "straight") continue;
      throw Error(c.label, "the polyline is a single mesh edge, so it has no interior point to give a curvature; "
                           "make it longer or lower mesh.curve_edge_px");
    }
    if (c.type == "straight" || c.type == "path_curvature") {
      d.type = "path_curvature";
      d.path = PathThrough(mesh, chain);
      d.target = c.target.value_or(0.0);
      if (c.type == "straight" && !d.weight) d.weight = kStraightDefaultWeight;
    } else if (c.type == "length") {
      d.type = "length";
      d.path = PathThrough(mesh, chain);
      d.target = c.target;
      d.factor = c.factor;
    } else if (c.type == "area") {
      d.type = "area";
      d.faces = result.mesh.curve_interior_faces[geometry[k].curve];
      d.target = c.target;
      d.factor = c.factor;
    } else if (c.type == "triangles") {
      d.type = "triangle_metric";
      if (geometry[k].curve >= 0) {
        d.faces = result.mesh.curve_interior_faces[geometry[k].curve];
      } else {
        d.faces.resize(static_cast<size_t>(faces.rows()));
        for (int f = 0; f < faces.rows(); ++f) d.faces[f] = f;
      }
      d.element_targets.resize(4 * static_cast<Eigen::Index>(d.faces.size()));
      const Eigen::VectorXd areas = FaceAreas(mesh);
      for (size_t i = 0; i < d.faces.size(); ++i) {
        const double angle = c.angle_deg ? *c.angle_deg * M_PI / 180.0 : std::nan("");
        d.element_targets.segment<3>(4 * static_cast<Eigen::Index>(i)).setConstant(angle);
        d.element_targets[4 * static_cast<Eigen::Index>(i) + 3] = c.keep_area ? areas[d.faces[i]] : std::nan("");
      }
      triangle_faces[k] = d.faces;
    }
    if (d.type == "area" && d.faces.empty()) throw Error(c.label, "the polygon contains no triangle");
    add(std::move(d));
  }

  // Hard pins start at their destinations (3.3.2); if that alone folds a triangle the solver
  // cannot start, so say which pin does it.
  {
    Positions start = rest;
    std::vector<const std::string*> mover(static_cast<size_t>(mesh.num_vertices()), nullptr);
    for (const DeformationConstraint& d : deformation.constraints) {
      if (d.type != "position" || d.soft || d.translate.isZero()) continue;
      for (int v : d.vertices) {
        start.row(v) += d.translate.transpose();
        mover[v] = &d.label;
      }
    }
    for (int f = 0; f < faces.rows(); ++f) {
      auto signed_area = [&](const Positions& p) {
        const Eigen::Vector3d a = p.row(faces(f, 0)), b = p.row(faces(f, 1)), c = p.row(faces(f, 2));
        return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      };
      if (signed_area(start) * signed_area(rest) > 0) continue;
      for (int i = 0; i < 3; ++i) {
        if (mover[faces(f, i)] != nullptr) {
          throw Error(*mover[faces(f, i)], "moving the pinned point there folds the triangles around it before the "
                                           "solve can start; make the pin \"soft\": true or move it less");
        }
      }
    }
  }

  // 3. Solve, from the quadratic model's straightened lines when there are lines to straighten
  // (image_straight_start.h) and the caller gave no start of its own.
  // The start is computed on a second thread while Deform builds its problem.
  phase = Clock::now();
  std::vector<StraightChain> chains;
  if (setup.straight_line_start && !deformation.initial_positions) {
    for (size_t k = 0; k < setup.constraints.size(); ++k) {
      if (setup.constraints[k].type != "straight" || geometry[k].curve < 0) continue;
      const std::vector<int>& chain = result.mesh.curve_vertices[geometry[k].curve];
      if (chain.size() < 3) continue;
      chains.push_back({chain, setup.constraints[k].weight.value_or(kStraightDefaultWeight)});
    }
  }
  std::optional<DeformationSetup> start_setup;  // the start's own copy: its thread reads only that
  if (!chains.empty()) {
    // From the start the solve takes two or three steps, and the first moves the lines far
    // enough that CG preconditioned with the previous factor fails (fisheye case: not
    // converged after 4 iterations, 0.013 s, then the factorization anyway); factorizing
    // directly gives the same steps.
    deformation.solver.reuse_factorization = false;
    start_setup = deformation;
    deformation.initial_positions_provider = [&mesh, &start_setup, &chains, &result] {
      const auto start = Clock::now();
      std::optional<Positions> positions = StraightLineStart(mesh, *start_setup, chains);
      result.used_straight_line_start = positions.has_value();
      result.start_seconds = SecondsSince(start);
      return positions;
    };
  }
  result.deformation = Deform(mesh, deformation, registry);
  result.solve_seconds = SecondsSince(phase);
  result.deformed = result.deformation.positions;

  // 4. The report per constraint of the file.
  const Positions& x = result.deformed;
  for (size_t k = 0; k < setup.constraints.size(); ++k) {
    const ImageConstraint& c = setup.constraints[k];
    ImageConstraintOutcome outcome;
    outcome.type = c.type;
    outcome.label = c.label;
    if (c.type == "pin") {
      // Distance of the pinned points from where they were asked to go (px).
      double initial = 0, achieved = 0;
      for (size_t j = 0; j < c.points.size(); ++j) {
        const int v = result.mesh.point_vertices[static_cast<size_t>(geometry[k].first_point) + j];
        const Eigen::Vector2d to = c.to.empty() ? c.points[j] : c.to[j];
        initial = std::max(initial, (rest.row(v).head<2>().transpose() - to).norm());
        achieved = std::max(achieved, (x.row(v).head<2>().transpose() - to).norm());
      }
      outcome.initial = initial;
      outcome.achieved = achieved;
      outcome.relative_error = achieved;
    } else if (c.type == "triangles") {
      const double angle = c.angle_deg.value_or(60.0);
      outcome.target = 0;
      outcome.initial = c.angle_deg ? AngleDeviationDeg(rest, faces, triangle_faces[k], angle) : 0;
      outcome.achieved = c.angle_deg ? AngleDeviationDeg(x, faces, triangle_faces[k], angle)
                                     : AreaChange(rest, x, faces, triangle_faces[k]);
      outcome.relative_error = outcome.achieved;
    } else {
      // The deformation pipeline measured it with the constraint's own block.
      for (const ConstraintOutcome& o : result.deformation.constraints) {
        if (o.label != c.label) continue;
        outcome.target = o.target;
        outcome.initial = o.initial;
        outcome.achieved = o.achieved;
        outcome.relative_error = o.relative_error;
      }
      if (c.type == "straight" || c.type == "path_curvature") {
        const std::vector<int>& chain = result.mesh.curve_vertices[geometry[k].curve];
        std::tie(outcome.initial_rms_deviation_px, outcome.initial_max_deviation_px) =
            LineDeviation(ChainPoints(rest, chain));
        std::tie(outcome.rms_deviation_px, outcome.max_deviation_px) = LineDeviation(ChainPoints(x, chain));
      }
    }
    result.constraints.push_back(outcome);
  }

  // 5. Render.
  phase = Clock::now();
  result.warp = WarpImage(photo, rest, x, faces, setup.output);
  result.render_seconds = SecondsSince(phase);
  result.total_seconds = SecondsSince(start);
  return result;
}

nlohmann::json ImageDeformationResult::ToJson() const {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json json = deformation.ToJson();
  nlohmann::json list = nlohmann::json::array();
  for (const ImageConstraintOutcome& c : constraints) {
    nlohmann::json entry = {{"type", c.type},         {"label", c.label},
                            {"target", number(c.target)}, {"initial", number(c.initial)},
                            {"achieved", number(c.achieved)}, {"relative_error", number(c.relative_error)}};
    if (c.type == "straight" || c.type == "path_curvature") {
      entry["rms_deviation_px"] = c.rms_deviation_px;
      entry["max_deviation_px"] = c.max_deviation_px;
      entry["initial_rms_deviation_px"] = c.initial_rms_deviation_px;
      entry["initial_max_deviation_px"] = c.initial_max_deviation_px;
    }
    list.push_back(entry);
  }
  json["constraints"] = list;
  json["mesh"] = {{"vertices", mesh.mesh.num_vertices()}, {"faces", mesh.mesh.num_faces()}};
  json["straight_line_start"] = used_straight_line_start;
  json["timings"] = {{"triangulate_seconds", triangulate_seconds},
                     {"solve_seconds", solve_seconds},
                     {"start_seconds", start_seconds},
                     {"render_seconds", render_seconds},
                     {"total_seconds", total_seconds}};
  json["output"] = {{"width", warp.image.width},
                    {"height", warp.image.height},
                    {"coverage", warp.coverage},
                    {"scale", warp.frame.scale},
                    {"offset", {warp.frame.offset.x(), warp.frame.offset.y()}}};
  return json;
}

}  // namespace formwork
