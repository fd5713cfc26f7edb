// SPDX-License-Identifier: MIT
// Image deformation (thesis 3.5, Figs. 3.14-3.18): a photo's domain is triangulated with the
// user's curves as constraint edges (image_mesh.h), deformed in the plane by the metric
// preservation energies and the constraints of an image constraints file (pins, straight
// lines, path curvature, lengths, areas, per-triangle angles and areas, salience weights), and
// the photo is rendered on the deformed mesh (image_warp.h). Schema: docs/image_deformation.md.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/image.h"
#include "formwork/image_mesh.h"
#include "formwork/image_warp.h"
#include "formwork/plugin_registry.h"

namespace formwork {

/// One entry of the `constraints` list, in pixel coordinates (origin top-left, y down).
struct ImageConstraint {
  /// "pin", "straight", "path_curvature", "length", "area" or "triangles".
  std::string type;
  /// "constraints[2] (area)", for messages and the report.
  std::string label;
  /// pin: the pinned points; straight, path_curvature, length: the polyline; area: the polygon;
  /// triangles: an optional polygon restricting it (empty: every triangle).
  std::vector<Eigen::Vector2d> points;
  /// pin: where each point goes (same length as `points`); empty means it stays.
  std::vector<Eigen::Vector2d> to;
  /// pin: soft (energy 3.19) instead of hard (3.3.2).
  bool soft = false;
  /// length (px), area (px^2), path_curvature (1/px): exactly one of target and factor for
  /// length and area; path_curvature takes a target only.
  std::optional<double> target;
  std::optional<double> factor;
  /// triangles: the target of every angle in degrees (unset: angles free), and whether each
  /// triangle keeps its area (Fig. 3.18: 60 degrees, areas kept).
  std::optional<double> angle_deg;
  bool keep_area = false;
  /// The weight of the constraint's energy; unset means the type's default (see
  /// docs/image_deformation.md).
  std::optional<double> weight;
};

/// Adaptive preservation weights from a grayscale image (Fig. 3.17): a vertex at photo point
/// p gets weight min + (max - min) * luminance(p), the salience image stretched over the photo.
struct ImageSalience {
  std::string image;  ///< path (relative paths are resolved against the constraints file)
  double min = 1.0;
  double max = 10.0;
  /// Instead of `image`, when not empty: the weights themselves per pixel of the photo
  /// (`height x width`, row y and column x, each > 0), sampled bilinearly at every vertex with
  /// pixel centres at half-integers; `min` and `max` do not apply. This is how a salience
  /// field painted on an image session reaches the solve (session_solve.h).
  Eigen::MatrixXf weight_map;
};

/// Everything an image constraints file asks for.
struct ImageDeformationSetup {
  ImageMeshOptions mesh;
  /// Preservation weights (k_conf, k_areal, k_pos; the curvature weight must stay 0) and
  /// solver options; its `constraints` and `fixed` stay empty (built from `constraints` below
  /// once the mesh exists). Defaults for images: conformal 1, areal 0.1, position 0.001 (the
  /// weak pull towards the photo that removes the rigid motions when nothing is pinned), and
  /// eps_F (2.47) 1e-5.
  DeformationSetup deformation = [] {
    DeformationSetup setup;
    setup.weights.conformal = 1.0;
    setup.weights.areal = 0.1;
    setup.weights.position = 0.001;
    // Sub-pixel accuracy is reached long before F settles to 1e-7 relative (F stays near the
    // conformal minimum 2, so 1e-5 is about 2e-5 absolute).
    setup.solver.function_tolerance = 1e-5;
    setup.planar = true;
    return setup;
  }();
  std::optional<ImageSalience> salience;
  std::vector<ImageConstraint> constraints;
  ImageWarpOptions output;
  /// With `straight` constraints and no deformation.initial_positions: start the solve from the
  /// minimizer of a quadratic model of the problem that puts the lines on straight lines (one
  /// sparse solve), instead of from the photo's mesh. The same energies are minimized either
  /// way; the start lets Gauss-Newton take full steps from the first. Off (`"solver":
  /// {"straight_line_start": false}` in the file): the rest shape, as for every other setup.
  bool straight_line_start = true;
};

/// Parses an image constraints file's document. `source` names it in messages and its folder
/// resolves relative paths; `width` x `height` is the photo's size, against which every point
/// is checked. Throws formwork::Error "<source>: constraints[2] (area): ..." for unknown keys,
/// wrong types, points outside the image, both or neither of target and factor, etc.
ImageDeformationSetup ParseImageDeformationSetup(const nlohmann::json& document, int width, int height,
                                                 const std::string& source);
ImageDeformationSetup ReadImageDeformationSetup(const std::string& path, int width, int height);

/// How one image constraint came out (pixels; areas in px^2, curvature in 1/px).
struct ImageConstraintOutcome {
  std::string type;
  std::string label;
  double target = 0;
  double initial = 0;
  double achieved = 0;
  double relative_error = 0;
  /// straight and path_curvature: deviation of the polyline's mesh vertices from their
  /// total-least-squares line, before and after (for straight lines the thing to look at).
  double initial_rms_deviation_px = 0, initial_max_deviation_px = 0;
  double rms_deviation_px = 0, max_deviation_px = 0;
};

struct ImageDeformationResult {
  ImageMesh mesh;            ///< the triangulated photo (rest positions in pixels)
  Positions deformed;        ///< `#V x 3`, z = 0, deformed pixel coordinates; always finite
  DeformationResult deformation;
  std::vector<ImageConstraintOutcome> constraints;  ///< in the order of the file
  ImageWarp warp;
  double triangulate_seconds = 0, solve_seconds = 0, render_seconds = 0, total_seconds = 0;
  /// Seconds of the straight-line start (ImageDeformationSetup). It runs on a second thread
  /// while the solver's problem is built, so it overlaps the rest of solve_seconds.
  double start_seconds = 0;
  /// Whether the solve started from the straight-line start.
  bool used_straight_line_start = false;

  /// The report of `formwork image --report`: mesh {vertices, faces}, timings (triangulate,
  /// solve, of it start, render, total), straight_line_start, solver summary
  /// (as formwork deform's report), constraints [{type, label, target, initial, achieved,
  /// relative_error, and for straight/path_curvature rms_deviation_px, max_deviation_px,
  /// initial_rms_deviation_px, initial_max_deviation_px}], output {width, height, coverage,
  /// scale, offset}.
  nlohmann::json ToJson() const;
};

/// The triangulation DeformImage solves on for `setup` on a `width` x `height` photo: the
/// constraints' curves and pinned points are constraint edges and vertices of it. The same
/// setup gives the same mesh, so a stored result's positions can be matched to it again.
/// Throws formwork::Error naming the constraint whose geometry cannot be triangulated.
ImageMesh ImageSolveMesh(int width, int height, const ImageDeformationSetup& setup);

/// Triangulates, deforms and renders. `setup.salience` images are read here. Progress goes to
/// `setup.deformation.solver.callback` (which may cancel). Throws formwork::Error for bad input.
ImageDeformationResult DeformImage(const Image& photo, const ImageDeformationSetup& setup,
                                   const PluginRegistry& registry);

/// Deviation of `points` from their total-least-squares line: (rms, max) distance.
std::pair<double, double> LineDeviation(const std::vector<Eigen::Vector2d>& points);

}  // namespace formwork
