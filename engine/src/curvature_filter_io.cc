// SPDX-License-Identifier: MIT
// Parsing of curvature filters files into a CurvatureProcessingSpec, with one-line messages that
// name the file, the entry and the problem (the style of the constraints file).
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "formwork/curvature_filter.h"
#include "formwork/error.h"
#include "json_entry.h"
#include "linear_solver_entry.h"

namespace formwork {

namespace {

using Json = nlohmann::json;
using json_entry::Entry;
using json_entry::ParseVertexSelector;

CurvatureFilter ParseFilter(const Entry& entry, const Mesh& mesh, const std::string& prefix, size_t index) {
  if (!entry.value().is_object()) entry.Fail("expected an object");
  CurvatureFilter f;
  f.type = entry.Child("type").String();
  f.label = fmt::format("{}[{}] ({})", prefix, index, f.type);
  std::set<std::string> keys = {"type", "region", "name"};
  auto allow = [&](std::initializer_list<const char*> extra) {
    for (const char* k : extra) keys.insert(k);
    entry.RequireObject(keys);
  };
  if (f.type == "scale") {
    allow({"kappa1", "kappa2"});
    if (!entry.Has("kappa1") && !entry.Has("kappa2")) entry.Fail("give 'kappa1' and/or 'kappa2' (factors)");
    if (entry.Has("kappa1")) f.kappa1 = entry.Child("kappa1").Number();
    if (entry.Has("kappa2")) f.kappa2 = entry.Child("kappa2").Number();
  } else if (f.type == "constant") {
    allow({"kappa1", "kappa2", "value"});
    if (entry.Has("value")) {
      if (entry.Has("kappa1") || entry.Has("kappa2")) entry.Fail("give 'value' (both) or 'kappa1'/'kappa2', not both");
      f.value1 = f.value2 = entry.Child("value").Number();
    } else {
      if (!entry.Has("kappa1") && !entry.Has("kappa2")) entry.Fail("give 'value', 'kappa1' or 'kappa2'");
      if (entry.Has("kappa1")) f.value1 = entry.Child("kappa1").Number();
      if (entry.Has("kappa2")) f.value2 = entry.Child("kappa2").Number();
    }
  } else if (f.type == "negate") {
    allow({"kappa1", "kappa2"});
    if (entry.Has("kappa1")) f.negate1 = entry.Child("kappa1").Boolean();
    if (entry.Has("kappa2")) f.negate2 = entry.Child("kappa2").Boolean();
    if (!f.negate1 && !f.negate2) entry.Fail("give \"kappa1\": true and/or \"kappa2\": true");
  } else if (f.type == "clamp") {
    allow({"min", "max", "as_bound", "reach"});
    if (!entry.Has("min") && !entry.Has("max")) entry.Fail("give 'min' and/or 'max'");
    if (entry.Has("as_bound")) f.as_bound = entry.Child("as_bound").Boolean();
    if (entry.Has("reach")) {
      if (!f.as_bound) entry.Child("reach").Fail("only with \"as_bound\": true");
      f.reach = entry.Child("reach").PositiveNumber();
    }
    if (entry.Has("min")) f.min = entry.Child("min").Number();
    if (entry.Has("max")) f.max = entry.Child("max").Number();
    if (f.min && f.max && *f.min > *f.max) entry.Fail(fmt::format("min {} is above max {}", *f.min, *f.max));
  } else if (f.type == "cross_scale") {
    allow({"radius"});
    if (entry.Has("radius")) f.radius = entry.Child("radius").PositiveNumber();
  } else if (f.type == "enhance") {
    allow({"amount"});
    if (entry.Has("amount")) f.amount = entry.Child("amount").NonNegativeNumber();
  } else if (f.type == "bilateral") {
    allow({"sigma_spatial", "sigma_curvature", "steps"});
    if (entry.Has("sigma_spatial")) f.sigma_spatial = entry.Child("sigma_spatial").PositiveNumber();
    if (entry.Has("sigma_curvature")) f.sigma_curvature = entry.Child("sigma_curvature").PositiveNumber();
    if (entry.Has("steps")) {
      f.steps = entry.Child("steps").Integer();
      if (f.steps < 1) entry.Child("steps").Fail("must be at least 1");
    }
  } else {
    entry.Child("type").Fail(fmt::format("unknown filter type '{}' (expected scale, constant, negate, clamp, "
                                         "cross_scale, enhance or bilateral)", f.type));
  }
  if (entry.Has("name")) f.label = fmt::format("{}[{}] ({} '{}')", prefix, index, f.type, entry.Child("name").String());
  if (entry.Has("region")) {
    f.restricted = true;
    f.region = ParseVertexSelector(entry.Child("region"), mesh);
  }
  return f;
}

std::vector<CurvatureFilter> ParseFilters(const Entry& list, const Mesh& mesh, const std::string& prefix) {
  if (!list.value().is_array()) list.Fail("expected a list of filters");
  std::vector<CurvatureFilter> filters;
  for (size_t k = 0; k < list.value().size(); ++k) {
    filters.push_back(ParseFilter(list.Element(k), mesh, prefix, k));
    // Refused here too, so that the message names the file before any curvature is computed.
    if (k > 0 && filters[k - 1].type == "clamp" && filters[k - 1].as_bound) {
      list.Element(k).Fail(fmt::format("comes after {}, a clamp with as_bound, which must be the last filter",
                                       filters[k - 1].label));
    }
  }
  return filters;
}


}  // namespace

CurvatureProcessingSpec ParseCurvatureProcessingSpec(const Json& document, const Mesh& mesh,
                                                     const std::string& source) {
  const Entry root(document, source, "");
  root.RequireObject({"fixed", "filters", "scales", "weights", "solver", "description"});
  CurvatureProcessingSpec spec;
  double curvature_weight = 1.0;
  if (root.Has("weights")) {
    const Entry w = root.Child("weights");
    w.RequireObject({"conformal", "areal", "curvature", "position"});
    if (w.Has("conformal")) spec.conformal = w.Child("conformal").NonNegativeNumber();
    if (w.Has("areal")) spec.areal = w.Child("areal").NonNegativeNumber();
    if (w.Has("curvature")) curvature_weight = w.Child("curvature").PositiveNumber();
    if (w.Has("position")) spec.position = w.Child("position").NonNegativeNumber();
  }
  if (root.Has("fixed")) {
    const Entry fixed = root.Child("fixed");
    if (!fixed.value().is_array()) fixed.Fail("expected a list of vertex selectors");
    std::set<int> all;
    for (size_t k = 0; k < fixed.value().size(); ++k) {
      for (int v : ParseVertexSelector(fixed.Element(k), mesh)) all.insert(v);
    }
    spec.fixed.assign(all.begin(), all.end());
  }
  if (root.Has("filters")) {
    CurvatureLayer layer;
    layer.weight = curvature_weight;
    layer.filters = ParseFilters(root.Child("filters"), mesh, "filters");
    spec.layers.push_back(std::move(layer));
  }
  if (root.Has("scales")) {
    const Entry scales = root.Child("scales");
    if (!scales.value().is_array()) scales.Fail("expected a list of scales");
    for (size_t k = 0; k < scales.value().size(); ++k) {
      const Entry s = scales.Element(k);
      s.RequireObject({"radius", "weight", "filters"});
      CurvatureLayer layer;
      layer.radius = s.Child("radius").NonNegativeNumber();
      layer.weight = s.Has("weight") ? s.Child("weight").PositiveNumber() : curvature_weight;
      if (s.Has("filters")) {
        layer.filters = ParseFilters(s.Child("filters"), mesh, fmt::format("scales[{}].filters", k));
      }
      spec.layers.push_back(std::move(layer));
    }
  }
  if (spec.layers.empty()) root.Fail("no targets: give 'filters' (a list, may be empty) or 'scales'");
  if (root.Has("solver")) {
    const Entry s = root.Child("solver");
    std::set<std::string> keys = {"minimizer",         "max_iterations", "function_tolerance", "reinitializations",
                                  "threads",           "sigma_tolerance", "sigma_window",      "sigma_goal"};
    keys.insert(json_entry::LinearSolverKeys().begin(), json_entry::LinearSolverKeys().end());
    s.RequireObject(keys);
    json_entry::ParseLinearSolverKeys(s, spec.solver);
    if (s.Has("minimizer")) {
      const Entry e = s.Child("minimizer");
      const std::string name = e.String();
      if (name == "gauss_newton") {
        spec.solver.minimizer = SolverOptions::Minimizer::kGaussNewton;
      } else if (name == "levenberg_marquardt") {
        spec.solver.minimizer = SolverOptions::Minimizer::kLevenbergMarquardt;
      } else {
        e.Fail(fmt::format("unknown minimizer '{}' (expected gauss_newton or levenberg_marquardt)", name));
      }
    }
    if (s.Has("max_iterations")) {
      spec.solver.max_iterations = s.Child("max_iterations").Integer();
      if (spec.solver.max_iterations < 0) s.Child("max_iterations").Fail("must not be negative");
    }
    if (s.Has("function_tolerance")) spec.solver.function_tolerance = s.Child("function_tolerance").NonNegativeNumber();
    if (s.Has("reinitializations")) {
      spec.reinitializations = s.Child("reinitializations").Integer();
      if (spec.reinitializations < 0) s.Child("reinitializations").Fail("must not be negative");
    }
    if (s.Has("sigma_tolerance")) spec.sigma_tolerance = s.Child("sigma_tolerance").NonNegativeNumber();
    if (s.Has("sigma_window")) {
      spec.sigma_window = s.Child("sigma_window").Integer();
      if (spec.sigma_window < 1) s.Child("sigma_window").Fail("must be at least 1");
    }
    if (s.Has("sigma_goal")) {
      spec.sigma_goal = s.Child("sigma_goal").NonNegativeNumber();
      if (spec.sigma_goal > 1) s.Child("sigma_goal").Fail("must be at most 1 (sigma is 1 when every target is met)");
    }
    if (s.Has("threads")) {
      spec.solver.num_threads = s.Child("threads").Integer();
      if (spec.solver.num_threads < 1) s.Child("threads").Fail("must be at least 1");
    }
  }
  return spec;
}

CurvatureProcessingSpec ReadCurvatureProcessingSpec(const std::string& path, const Mesh& mesh) {
  return ParseCurvatureProcessingSpec(json_entry::ReadJsonFile(path, "filters file"), mesh, path);
}

}  // namespace formwork
