// SPDX-License-Identifier: MIT
// The deformation pipeline: energy blocks from plugins -> one ceres::Problem -> Solve ->
// constraint report. Hard constraints make parameter blocks constant (3.3.2).
#include "formwork/deformation.h"

#include <ceres/problem.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>

#include <fmt/format.h>

#include "formwork/energy_problem.h"
#include "formwork/face_energies.h"
#include "formwork/error.h"
#include "formwork/geometry.h"
#include "planar_deformation.h"

namespace formwork {

namespace {

// Energy block id for each scalar constraint type.
std::string BlockIdOf(const std::string& type) { return "energy." + type; }

// The block `id` from the registry with `parameters` resolved against its declaration;
// `owner` names the setup entry that asked for it.
std::unique_ptr<EnergyBlock> CreateBlock(const PluginRegistry& registry, const std::string& id,
                                         const ParameterValues& parameters, const std::string& owner) {
  const EnergyBlockDescriptor* descriptor = registry.FindEnergyBlock(id);
  if (descriptor == nullptr) {
    throw Error(owner, fmt::format("needs the energy block '{}', which no loaded plugin provides "
                                   "(see formwork plugins)", id));
  }
  return descriptor->create(ResolveParameters(id, descriptor->parameters, parameters));
}

ParameterValues WeightParameter(std::optional<double> weight) {
  ParameterValues values;
  if (weight) values["weight"] = *weight;
  return values;
}

// The block of a constraint: "energy.<type>" with its weight, or for the generic entry
// (type "energy") the named block with its parameters (the weight already among them).
std::string BlockIdOf(const DeformationConstraint& c) {
  return c.type == "energy" ? c.energy_id : BlockIdOf(c.type);
}
ParameterValues ParametersOf(const DeformationConstraint& c) {
  return c.type == "energy" ? c.parameters : WeightParameter(c.weight);
}

// What a generic energy entry selects: only the selectors it was given, so that a block that
// reads "no vertices" as "all vertices" (energy.position) sees null.
EnergySelection GenericSelection(const DeformationConstraint& c) {
  EnergySelection selection;
  if (!c.path.points.empty()) selection.path = &c.path;
  if (!c.faces.empty()) selection.faces = &c.faces;
  if (!c.vertices.empty()) selection.vertices = &c.vertices;
  if (c.element_targets.size() > 0) selection.targets_per_element = &c.element_targets;
  return selection;
}

double RelativeError(double achieved, double target) {
  const double error = std::abs(achieved - target);
  return target != 0.0 ? error / std::abs(target) : error;
}

// A scalar constraint with its block and resolved target.
struct ScalarConstraint {
  const DeformationConstraint* spec;
  std::unique_ptr<EnergyBlock> block;
  EnergySelection selection;
  double initial = 0;
  double target = 0;
};

// Where the position constraints put their vertices: targets of hard and soft positions
// (other vertices: undeformed) and which vertices are hard.
struct PositionTargets {
  Positions targets;
  std::vector<bool> hard;
};

PositionTargets ResolvePositionTargets(const Positions& undeformed, const DeformationSetup& setup) {
  const int num_vertices = static_cast<int>(undeformed.rows());
  PositionTargets out{undeformed, std::vector<bool>(num_vertices, false)};
  Positions& position_targets = out.targets;
  std::vector<bool>& hard = out.hard;
  // Who set each hard vertex, so two hard constraints asking for different places are refused
  // by name instead of one silently winning.
  std::vector<const std::string*> hard_owner(num_vertices, nullptr);
  static const std::string kFixed = "fixed";
  for (int v : setup.fixed) {
    if (v < 0 || v >= num_vertices) throw Error("fixed", fmt::format("vertex {} is out of range", v));
    hard[v] = true;
    hard_owner[v] = &kFixed;
  }
  for (const DeformationConstraint& c : setup.constraints) {
    if (c.type != "position") continue;
    for (int v : c.vertices) {
      if (v < 0 || v >= num_vertices) throw Error(c.label, fmt::format("vertex {} is out of range", v));
      const Eigen::RowVector3d target = undeformed.row(v) + c.translate.transpose();
      if (!c.soft) {
        if (hard[v] && (position_targets.row(v) - target).norm() > 0) {
          throw Error(c.label, fmt::format("conflicting hard constraints: vertex {} is also held by {} "
                                           "at another position", v, *hard_owner[v]));
        }
        hard[v] = true;
        hard_owner[v] = &c.label;
        position_targets.row(v) = target;
      } else if (!hard[v]) {
        position_targets.row(v) = target;
      }
    }
  }
  return out;
}

// Adds the terms of eq. 3.20 to `builder` (whose reference is `reference`, the original mesh
// or a re-initialized one) and holds the hard vertices. Targets and initial values of scalar
// constraints are measured on `reference_in`, the undeformed mesh, whatever the round.
// `undeformed` and `positions` must outlive the builder (the position energies point to them).
void AddDeformationTerms(EnergyProblem& builder, const Mesh& reference_in, const DeformationSetup& setup,
                         const Positions& undeformed, const PositionTargets& positions,
                         const PluginRegistry& registry, std::vector<ScalarConstraint>* scalars) {
  const Positions& position_targets = positions.targets;
  const DeformationWeights& w = setup.weights;
  if (w.conformal > 0) {
    ParameterValues p{{"weight", w.conformal}, {"form", w.conformal_form}};
    builder.Add("energy.conformal", CreateBlock(registry, "energy.conformal", p, "weights.conformal"), {});
  }
  if (w.areal > 0) {
    builder.Add("energy.areal", CreateBlock(registry, "energy.areal", {{"weight", w.areal}}, "weights.areal"), {});
  }
  if (w.curvature > 0) {
    builder.Add("energy.curvature", CreateBlock(registry, "energy.curvature", {{"weight", w.curvature}}, "weights.curvature"), {});
  }
  if (w.position > 0) {
    // Soft positions of all vertices towards the undeformed mesh, against rigid drift.
    builder.Add("energy.position", CreateBlock(registry, "energy.position", {{"weight", w.position}}, "weights.position"),
                {}, undeformed.data());
  }

  scalars->clear();
  for (const DeformationConstraint& c : setup.constraints) {
    if (c.type == "position") {
      if (!c.soft) continue;
      const double weight = c.weight ? *c.weight : (w.position > 0 ? w.position : 1.0);
      EnergySelection selection;
      selection.vertices = &c.vertices;
      builder.Add(c.label, CreateBlock(registry, "energy.position", {{"weight", weight}}, c.label), selection,
                  position_targets.data());
      continue;
    }
    if (c.type == "curvature") {
      // Curvature-domain processing (3.6): the targets kappa-hat are the manipulated property,
      // so they stay as given in every round while the metric energies are re-initialized
      // (3.4). Its outcome is the score sigma (3.23), which the caller computes.
      ParameterValues parameters = WeightParameter(c.weight);
      parameters["scale"] = c.scale;
      EnergySelection selection;
      selection.targets_per_element = &c.element_targets;
      if (c.element_upper_targets.size() > 0) selection.upper_targets_per_element = &c.element_upper_targets;
      builder.Add(c.label, CreateBlock(registry, "energy.curvature", parameters, c.label), selection);
      continue;
    }
    if (c.type == "energy" && !c.target && !c.factor) {
      // A generic energy without a target: a term like the preservation energies, with
      // nothing to report.
      builder.Add(c.label, CreateBlock(registry, c.energy_id, c.parameters, c.label), GenericSelection(c));
      continue;
    }
    ScalarConstraint s;
    s.spec = &c;
    s.block = CreateBlock(registry, BlockIdOf(c), ParametersOf(c), c.label);
    if (c.type == "energy") {
      s.selection = GenericSelection(c);
    } else {
      s.selection.path = &c.path;
      s.selection.faces = &c.faces;
      if (c.element_targets.size() > 0) s.selection.targets_per_element = &c.element_targets;
    }
    // Initial value and absolute target are measured on the undeformed mesh, once.
    EnergyContext measure_context;
    measure_context.reference = &reference_in;
    Positions undeformed_copy = undeformed;
    measure_context.positions = undeformed_copy.data();
    measure_context.selection = s.selection;
    const std::optional<double> initial = s.block->Measure(measure_context);
    if (c.factor && !initial) {
      throw Error(c.label, "this constraint type cannot measure its current value: give 'target'");
    }
    s.initial = initial.value_or(std::nan(""));
    s.target = c.target ? *c.target : *c.factor * s.initial;
    s.selection.target = s.target;
    scalars->push_back(std::move(s));
  }
  for (ScalarConstraint& s : *scalars) {
    // The builder owns a fresh block per round; `s.block` stays for measuring.
    builder.Add(s.spec->label, CreateBlock(registry, BlockIdOf(*s.spec), ParametersOf(*s.spec), s.spec->label),
                s.selection);
  }
  const int num_vertices = static_cast<int>(positions.hard.size());
  for (int v = 0; v < num_vertices; ++v) {
    if (positions.hard[v]) builder.SetConstant(v);
  }
}

const Eigen::VectorXd* VertexWeightsOf(const Mesh& reference, const DeformationSetup& setup) {
  const Eigen::VectorXd* vertex_weights =
      setup.weights.vertex_weights ? &*setup.weights.vertex_weights : nullptr;
  if (vertex_weights != nullptr && vertex_weights->size() != reference.num_vertices()) {
    throw Error("deform", fmt::format("{} per-vertex weights for {} vertices", vertex_weights->size(),
                                      reference.num_vertices()));
  }
  return vertex_weights;
}

// Checks a `#V x 3` position array given with the setup or to DeformationFaceEnergies.
void CheckPositions(const Positions& positions, const Mesh& reference, const char* what) {
  if (positions.rows() != reference.num_vertices()) {
    throw Error("deform", fmt::format("{}: {} positions for {} vertices", what, positions.rows(),
                                      reference.num_vertices()));
  }
  for (Eigen::Index v = 0; v < positions.rows(); ++v) {
    if (!positions.row(v).allFinite()) {
      throw Error("deform", fmt::format("{}: vertex {} is not finite", what, v));
    }
  }
}

}  // namespace

DeformationResult Deform(const Mesh& reference_in, const DeformationSetup& setup,
                         const PluginRegistry& registry) {
  if (reference_in.num_faces() == 0) throw Error("deform", "the mesh has no faces");
  const int num_vertices = reference_in.num_vertices();
  const Eigen::VectorXd* vertex_weights = VertexWeightsOf(reference_in, setup);

  // Targets of position constraints and the set of hard-constrained vertices.
  const Positions undeformed = reference_in.positions();
  const PositionTargets positions = ResolvePositionTargets(undeformed, setup);
  const Positions& position_targets = positions.targets;
  const std::vector<bool>& hard = positions.hard;
  auto check_start = [&](const Positions& start, const char* name) {
    CheckPositions(start, reference_in, name);
    if (setup.planar && (start.col(2).array() != undeformed.col(2).array()).any()) {
      throw Error("deform", fmt::format("{}: a planar deformation must start in the mesh's plane "
                                        "(z as in the mesh)", name));
    }
  };
  if (setup.initial_positions) check_start(*setup.initial_positions, "initial_positions");
  if (setup.initial_positions && setup.initial_positions_provider) {
    throw Error("deform", "give initial_positions or initial_positions_provider, not both");
  }
  // The provided start runs while the first problem is built (its terms need no positions).
  std::future<std::optional<Positions>> provided_start;
  if (setup.initial_positions_provider) {
    provided_start = std::async(std::launch::async, setup.initial_positions_provider);
  }

  DeformationResult result;
  // Inputs that are not errors but that a user would want to hear about.
  for (const DeformationConstraint& c : setup.constraints) {
    if (c.type != "position" || !c.soft) continue;
    const auto held = std::count_if(c.vertices.begin(), c.vertices.end(), [&](int v) { return hard[v]; });
    if (held > 0) {
      result.warnings.push_back(fmt::format("{}: {} of its {} vertices are held by hard constraints; "
                                            "the soft position has no effect there",
                                            c.label, held, c.vertices.size()));
    }
  }
  {
    const Eigen::VectorXd areas = FaceAreas(reference_in);
    const double threshold = 1e-14 * ComputeBoundingBox(reference_in).diagonal().squaredNorm();
    const auto degenerate = (areas.array() <= threshold).count();
    if (degenerate > 0) {
      result.warnings.push_back(fmt::format("the mesh has {} zero-area faces; they carry no areal or "
                                            "conformal energy", degenerate));
    }
  }
  Mesh reference = reference_in;  // re-initialization (3.4) replaces its geometry
  // Gauss-Newton starts from the given positions (a previous result, for live re-solves) or
  // from the reference; the energies measure against the reference either way.
  Positions x = setup.initial_positions ? *setup.initial_positions : undeformed;
  std::vector<ScalarConstraint> scalars;
  const int rounds = 1 + setup.reinitializations;
  for (int round = 0; round < rounds; ++round) {
    // Hard positions start at their targets; the solver never moves them.
    for (int v = 0; v < num_vertices; ++v) {
      if (hard[v]) x.row(v) = position_targets.row(v);
    }
    EnergyProblem builder(reference, x.data(), vertex_weights, setup.solver.num_threads);
    AddDeformationTerms(builder, reference_in, setup, undeformed, positions, registry, &scalars);
    if (provided_start.valid()) {
      // The blocks hold pointers into x, so the start is copied into x's own storage.
      if (const std::optional<Positions> start = provided_start.get()) {
        check_start(*start, "initial_positions_provider");
        x = *start;
        for (int v = 0; v < num_vertices; ++v) {
          if (hard[v]) x.row(v) = position_targets.row(v);
        }
      }
    }
    SolverOptions options = setup.solver;
    PlanarOrientation orientation;
    if (setup.planar) {
      orientation = ConstrainToPlane(reference, x.data(), builder.problem());
      // Gauss-Newton checks the orientations on each trial point directly; as residual blocks
      // (one per face) they were a third of the problem's blocks, and of its set-up.
      if (options.minimizer == SolverOptions::Minimizer::kGaussNewton) {
        options.point_is_admissible = [&orientation, &x] { return orientation.Holds(x.data()); };
      } else {
        orientation.AddGuards(x.data(), builder.problem());
      }
    }
    result.summary = Solve(builder.problem(), options, builder.Groups());
    result.total_iterations += result.summary.iterations;
    if (!x.allFinite()) {
      // Solve guarantees a finite iterate; this guards the contract of DeformationResult.
      throw Error("deform", "the solver returned non-finite positions");
    }
    if (result.summary.termination == "cancelled" || result.summary.termination.rfind("failed", 0) == 0) break;
    if (round + 1 < rounds) reference.SetPositions(x);
    result.solves = round + 1;
  }
  result.positions = x;

  // The report: scalar constraints measured by their blocks, positions by distance.
  for (ScalarConstraint& s : scalars) {
    EnergyContext context;
    context.reference = &reference_in;
    context.positions = x.data();
    context.selection = s.selection;
    ConstraintOutcome outcome;
    outcome.type = s.spec->type;
    outcome.label = s.spec->label;
    outcome.target = s.target;
    outcome.initial = s.initial;
    outcome.achieved = s.block->Measure(context).value_or(std::nan(""));
    outcome.relative_error = RelativeError(outcome.achieved, outcome.target);
    result.constraints.push_back(outcome);
  }
  for (const DeformationConstraint& c : setup.constraints) {
    if (c.type != "position") continue;
    ConstraintOutcome outcome;
    outcome.type = c.type;
    outcome.label = c.label;
    outcome.target = c.translate.norm();
    double displacement = 0, worst = 0;
    for (int v : c.vertices) {
      displacement += (x.row(v) - undeformed.row(v)).norm();
      worst = std::max(worst, (x.row(v) - position_targets.row(v)).norm());
    }
    outcome.achieved = c.vertices.empty() ? 0 : displacement / c.vertices.size();
    outcome.relative_error = outcome.target > 0 ? worst / outcome.target : worst;
    result.constraints.push_back(outcome);
  }
  return result;
}

FaceEnergies DeformationFaceEnergies(const Mesh& reference, const DeformationSetup& setup,
                                     const Positions& positions, const PluginRegistry& registry) {
  if (reference.num_faces() == 0) throw Error("deform", "the mesh has no faces");
  CheckPositions(positions, reference, "face energies");
  const Eigen::VectorXd* vertex_weights = VertexWeightsOf(reference, setup);
  const Positions undeformed = reference.positions();
  const PositionTargets targets = ResolvePositionTargets(undeformed, setup);
  Positions x = positions;
  EnergyProblem builder(reference, x.data(), vertex_weights, setup.solver.num_threads);
  std::vector<ScalarConstraint> scalars;
  AddDeformationTerms(builder, reference, setup, undeformed, targets, registry, &scalars);
  return EvaluateFaceEnergies(builder, reference, x.data());
}

nlohmann::json DeformationResult::ToJson() const {
  nlohmann::json json;
  json["converged"] = summary.converged;
  json["termination"] = summary.termination;
  json["iterations"] = summary.iterations;
  json["seconds"] = summary.seconds;
  json["minimizer"] = summary.minimizer;
  json["solves"] = solves;
  json["warnings"] = warnings;
  json["initial_cost"] = summary.initial_cost;
  json["final_cost"] = summary.final_cost;
  json["symbolic_factorizations"] = summary.symbolic_factorizations;
  // JSON has no NaN: a value that could not be measured is null.
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  json["constraints"] = nlohmann::json::array();
  for (const ConstraintOutcome& c : constraints) {
    json["constraints"].push_back({{"type", c.type}, {"label", c.label}, {"target", number(c.target)},
                                   {"initial", number(c.initial)}, {"achieved", number(c.achieved)},
                                   {"relative_error", number(c.relative_error)}});
  }
  json["iterations_report"] = nlohmann::json::array();
  for (const IterationReport& r : summary.iterations_report) {
    nlohmann::json energies = nlohmann::json::object();
    for (const auto& [name, value] : r.block_energies) energies[name] = value;
    json["iterations_report"].push_back({{"iteration", r.iteration}, {"cost", r.cost},
                                         {"max_gradient", r.max_gradient}, {"step_size", r.step_size},
                                         {"evaluate_seconds", r.evaluate_seconds},
                                         {"assemble_seconds", r.assemble_seconds},
                                         {"factor_seconds", r.factor_seconds},
                                         {"line_search_evaluations", r.line_search_evaluations},
                                         {"linear_iterations", r.linear_iterations},
                                         {"factorized", r.factorized},
                                         {"block_energies", energies}});
  }
  return json;
}

}  // namespace formwork
