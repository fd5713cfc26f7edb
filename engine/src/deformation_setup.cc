// SPDX-License-Identifier: MIT
// Parsing of constraints files into a DeformationSetup, with messages that name the file, the
// entry and the problem.
#include "formwork/deformation_setup.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/selection.h"
#include "json_entry.h"
#include "linear_solver_entry.h"

namespace formwork {

namespace {

using Json = nlohmann::json;
using json_entry::Entry;
using json_entry::ParseVertexSelector;
using json_entry::SelectorKind;

SurfacePath ParsePathSelector(const Entry& entry, const Mesh& mesh) {
  const std::string kind = SelectorKind(entry, {"plane", "vertices"});
  if (kind == "plane") {
    entry.RequireObject({"plane"});
    const Entry e = entry.Child("plane");
    e.RequireObject({"point", "normal"});
    const Eigen::Vector3d point = e.Child("point").Vector3(), normal = e.Child("normal").Vector3();
    if (normal.norm() == 0) e.Child("normal").Fail("the normal must not be zero");
    return e.Select([&] { return PlaneSection(mesh, point, normal); });
  }
  entry.RequireObject({"vertices", "closed"});
  const bool closed = entry.Has("closed") && entry.Child("closed").Boolean();
  const Entry e = entry.Child("vertices");
  const std::vector<int> vertices = e.Integers();
  if (vertices.size() < 2) e.Fail("a path needs at least two vertices");
  return e.Select([&] { return ShortestSurfacePath(mesh, vertices, closed); });
}

std::vector<int> ParsePatchSelector(const Entry& entry, const Mesh& mesh) {
  const std::string kind = SelectorKind(entry, {"sphere", "box", "faces", "inside_path"});
  entry.RequireObject({kind});
  const Entry e = entry.Child(kind);
  if (kind == "sphere") {
    e.RequireObject({"center", "radius"});
    const Eigen::Vector3d center = e.Child("center").Vector3();
    const double radius = e.Child("radius").PositiveNumber();
    return e.Select([&] { return SelectFacesInSphere(mesh, center, radius); });
  }
  if (kind == "box") {
    e.RequireObject({"min", "max"});
    const Eigen::Vector3d min = e.Child("min").Vector3(), max = e.Child("max").Vector3();
    return e.Select([&] { return SelectFacesInBox(mesh, min, max); });
  }
  if (kind == "faces") return e.Select([&] { return SelectFaces(mesh, e.Integers()); });
  e.RequireObject({"path", "seed_face"});
  const SurfacePath boundary = ParsePathSelector(e.Child("path"), mesh);
  const int seed = e.Child("seed_face").Integer();
  return e.Select([&] { return SelectFacesInsidePath(mesh, boundary, seed); });
}

void ParseWeights(const Entry& entry, const Mesh& mesh, DeformationWeights& weights) {
  entry.RequireObject({"conformal", "areal", "curvature", "position", "conformal_form", "per_vertex"});
  if (entry.Has("conformal")) weights.conformal = entry.Child("conformal").NonNegativeNumber();
  if (entry.Has("areal")) weights.areal = entry.Child("areal").NonNegativeNumber();
  if (entry.Has("curvature")) weights.curvature = entry.Child("curvature").NonNegativeNumber();
  if (entry.Has("position")) weights.position = entry.Child("position").NonNegativeNumber();
  if (entry.Has("conformal_form")) weights.conformal_form = json_entry::ConformalForm(entry.Child("conformal_form"));
  if (entry.Has("per_vertex")) {
    const Entry list = entry.Child("per_vertex");
    if (!list.value().is_array() || static_cast<int>(list.value().size()) != mesh.num_vertices()) {
      list.Fail(fmt::format("expected a list of {} numbers (one per vertex)", mesh.num_vertices()));
    }
    Eigen::VectorXd values(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) values[v] = list.Element(v).NonNegativeNumber();
    weights.vertex_weights = values;
  }
}

}  // namespace

void json_entry::ParseSolverEntry(const Entry& entry, DeformationSetup& setup,
                                  const std::set<std::string>& extra_keys) {
  std::set<std::string> keys = {"minimizer",          "max_iterations", "gradient_tolerance", "step_tolerance",
                                "function_tolerance", "threads",        "reinitializations"};
  keys.insert(extra_keys.begin(), extra_keys.end());
  keys.insert(LinearSolverKeys().begin(), LinearSolverKeys().end());
  entry.RequireObject(keys);
  SolverOptions& options = setup.solver;
  ParseLinearSolverKeys(entry, options);
  if (entry.Has("minimizer")) {
    const Entry e = entry.Child("minimizer");
    const std::string name = e.String();
    if (name == "gauss_newton") {
      options.minimizer = SolverOptions::Minimizer::kGaussNewton;
    } else if (name == "levenberg_marquardt") {
      options.minimizer = SolverOptions::Minimizer::kLevenbergMarquardt;
    } else {
      e.Fail(fmt::format("unknown minimizer '{}' (expected gauss_newton or levenberg_marquardt)", name));
    }
  }
  if (entry.Has("max_iterations")) {
    options.max_iterations = entry.Child("max_iterations").Integer();
    if (options.max_iterations < 0) entry.Child("max_iterations").Fail("must not be negative");
  }
  if (entry.Has("gradient_tolerance")) options.gradient_tolerance = entry.Child("gradient_tolerance").NonNegativeNumber();
  if (entry.Has("step_tolerance")) options.step_tolerance = entry.Child("step_tolerance").NonNegativeNumber();
  if (entry.Has("function_tolerance")) options.function_tolerance = entry.Child("function_tolerance").NonNegativeNumber();
  if (entry.Has("threads")) {
    options.num_threads = entry.Child("threads").Integer();
    if (options.num_threads < 1) entry.Child("threads").Fail("must be at least 1");
  }
  if (entry.Has("reinitializations")) {
    setup.reinitializations = entry.Child("reinitializations").Integer();
    if (setup.reinitializations < 0) entry.Child("reinitializations").Fail("must not be negative");
  }
}

namespace {

// The generic entry {"type": "energy", "id": ..., "parameters": {...}, selectors, "targets"}:
// any registered energy block, its parameters as JSON scalars (checked against the block's
// declaration when the deformation creates it, where the registry is known).
void ParseGenericEnergy(const Entry& entry, const Mesh& mesh, DeformationConstraint& c) {
  c.energy_id = entry.Child("id").String();
  if (c.energy_id.empty()) entry.Child("id").Fail("must name an energy block (see formwork plugins)");
  if (entry.Has("parameters")) {
    const Entry parameters = entry.Child("parameters");
    if (!parameters.value().is_object()) parameters.Fail("expected an object of parameter values");
    for (const auto& [name, value] : parameters.value().items()) {
      if (value.is_boolean()) {
        c.parameters[name] = value.get<bool>();
      } else if (value.is_number_integer()) {
        c.parameters[name] = value.get<std::int64_t>();
      } else if (value.is_number()) {
        c.parameters[name] = value.get<double>();
      } else if (value.is_string()) {
        c.parameters[name] = value.get<std::string>();
      } else {
        parameters.Child(name).Fail("expected a bool, a number or a string, got " + value.dump());
      }
    }
  }
  if (entry.Has("path")) c.path = ParsePathSelector(entry.Child("path"), mesh);
  if (entry.Has("patch")) c.faces = ParsePatchSelector(entry.Child("patch"), mesh);
  if (entry.Has("vertices")) c.vertices = ParseVertexSelector(entry.Child("vertices"), mesh);
  if (entry.Has("targets")) {
    const Entry targets = entry.Child("targets");
    if (!targets.value().is_array()) targets.Fail("expected a list of numbers");
    c.element_targets.resize(static_cast<Eigen::Index>(targets.value().size()));
    for (size_t k = 0; k < targets.value().size(); ++k) c.element_targets[k] = targets.Element(k).Number();
  }
}

DeformationConstraint ParseConstraint(const Entry& entry, const Mesh& mesh, size_t index) {
  if (!entry.value().is_object()) entry.Fail("expected an object");
  DeformationConstraint c;
  c.type = entry.Child("type").String();
  c.label = fmt::format("constraints[{}] ({})", index, c.type);
  const std::set<std::string> scalar_keys = {"type", "target", "factor", "weight", "name"};
  auto with = [&](std::set<std::string> keys, std::initializer_list<const char*> extra) {
    for (const char* k : extra) keys.insert(k);
    return keys;
  };
  if (c.type == "length" || c.type == "normal_curvature" || c.type == "path_curvature") {
    entry.RequireObject(with(scalar_keys, {"path"}));
    c.path = ParsePathSelector(entry.Child("path"), mesh);
  } else if (c.type == "area") {
    entry.RequireObject(with(scalar_keys, {"patch"}));
    c.faces = ParsePatchSelector(entry.Child("patch"), mesh);
  } else if (c.type == "position") {
    entry.RequireObject({"type", "vertices", "translate", "soft", "weight", "name"});
    c.vertices = ParseVertexSelector(entry.Child("vertices"), mesh);
    if (entry.Has("translate")) c.translate = entry.Child("translate").Vector3();
    if (entry.Has("soft")) c.soft = entry.Child("soft").Boolean();
  } else if (c.type == "triangle_metric") {
    entry.RequireObject({"type", "patch", "targets", "weight", "name"});
    c.faces = ParsePatchSelector(entry.Child("patch"), mesh);
    const Entry targets = entry.Child("targets");
    if (!targets.value().is_array()) targets.Fail("expected a list of numbers");
    c.element_targets.resize(static_cast<Eigen::Index>(targets.value().size()));
    for (size_t k = 0; k < targets.value().size(); ++k) c.element_targets[k] = targets.Element(k).Number();
  } else if (c.type == "energy") {
    entry.RequireObject(with(scalar_keys, {"id", "parameters", "path", "patch", "vertices", "targets"}));
    ParseGenericEnergy(entry, mesh, c);
  } else {
    entry.Child("type").Fail(fmt::format(
        "unknown constraint type '{}' (expected length, area, normal_curvature, path_curvature, "
        "position, triangle_metric or energy)", c.type));
  }
  const std::string kind = c.type == "energy" ? "energy " + c.energy_id : c.type;
  c.label = fmt::format("constraints[{}] ({})", index, kind);
  if (entry.Has("name")) c.label = fmt::format("constraints[{}] ({} '{}')", index, kind, entry.Child("name").String());
  if (entry.Has("weight")) c.weight = entry.Child("weight").NonNegativeNumber();
  if (c.type == "energy") {
    if (c.weight) {
      if (c.parameters.count("weight")) entry.Child("weight").Fail("give the weight here or in 'parameters', not both");
      c.parameters["weight"] = *c.weight;
    }
    if (entry.Has("target") && entry.Has("factor")) entry.Fail("give at most one of 'target' and 'factor'");
    if (entry.Has("target")) c.target = entry.Child("target").Number();
    if (entry.Has("factor")) c.factor = entry.Child("factor").Number();
    return c;
  }
  const bool scalar = c.type != "position" && c.type != "triangle_metric";
  if (scalar) {
    const bool has_target = entry.Has("target"), has_factor = entry.Has("factor");
    if (has_target == has_factor) {
      entry.Fail(c.type == "path_curvature" && !has_target
                     ? "give 'target' (0 straightens the path) or 'factor'"
                     : "give exactly one of 'target' (absolute) and 'factor' (of the current value)");
    }
    if (has_target) c.target = entry.Child("target").Number();
    if (has_factor) c.factor = entry.Child("factor").Number();
    if ((c.type == "length" || c.type == "area") && ((c.target && *c.target <= 0) || (c.factor && *c.factor <= 0))) {
      entry.Child(has_target ? "target" : "factor").Fail(fmt::format("a {} target must be positive", c.type));
    }
  }
  return c;
}


}  // namespace

DeformationSetup ParseDeformationSetup(const Json& document, const Mesh& mesh, const std::string& source) {
  const Entry root(document, source, "");
  root.RequireObject({"weights", "fixed", "constraints", "solver", "description"});
  DeformationSetup setup;
  if (root.Has("weights")) ParseWeights(root.Child("weights"), mesh, setup.weights);
  if (root.Has("fixed")) {
    const Entry fixed = root.Child("fixed");
    if (!fixed.value().is_array()) fixed.Fail("expected a list of vertex selectors");
    std::set<int> all;
    for (size_t k = 0; k < fixed.value().size(); ++k) {
      for (int v : ParseVertexSelector(fixed.Element(k), mesh)) all.insert(v);
    }
    setup.fixed.assign(all.begin(), all.end());
  }
  if (root.Has("constraints")) {
    const Entry list = root.Child("constraints");
    if (!list.value().is_array()) list.Fail("expected a list of constraints");
    for (size_t k = 0; k < list.value().size(); ++k) {
      setup.constraints.push_back(ParseConstraint(list.Element(k), mesh, k));
    }
  }
  if (root.Has("solver")) json_entry::ParseSolverEntry(root.Child("solver"), setup);
  return setup;
}

DeformationSetup ReadDeformationSetup(const std::string& path, const Mesh& mesh) {
  return ParseDeformationSetup(json_entry::ReadJsonFile(path, "constraints file"), mesh, path);
}

}  // namespace formwork
