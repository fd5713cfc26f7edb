// SPDX-License-Identifier: MIT
// Python binding of the minimizer's options and summary (formwork/solver.h):
// formwork.SolverOptions, whose attributes are checked on assignment, and the summary dict that
// deform() and minimize() report.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bindings.h"
#include "formwork/deformation_setup.h"
#include "formwork/error.h"

namespace formwork::python {
namespace {

std::string TypeName(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

std::string Field(const char* name) { return std::string("SolverOptions.") + name; }

// numpy.bool_ is no Python bool subclass, but means the same.
bool IsBool(const py::handle& value) {
  return py::isinstance<py::bool_>(value) || TypeName(value) == "bool_";
}

[[noreturn]] void Refuse(const char* name, const char* expected, const py::handle& value) {
  throw Error(Field(name), std::string("expected ") + expected + ", got " + TypeName(value) + " " +
                               py::repr(value).cast<std::string>());
}

// Python's bool is an int subclass: True must not pass for max_iterations = 1, nor 1.0 for an
// int. numpy integers are accepted through __index__ (operator.index), floats are not.
int IntValue(const char* name, const py::handle& value) {
  if (IsBool(value) || PyFloat_Check(value.ptr()) || !PyIndex_Check(value.ptr())) Refuse(name, "an int", value);
  const py::int_ index = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  // Beyond long long the cast itself fails; beyond int the field cannot hold it.
  long long v = 0;
  try {
    v = index.cast<long long>();
  } catch (const py::cast_error&) {
    v = std::numeric_limits<long long>::max();
  }
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    throw Error(Field(name), py::repr(index).cast<std::string>() + " is out of range for an int");
  }
  return static_cast<int>(v);
}

// An int is a number here (tolerance=0 is natural); a bool is not.
double DoubleValue(const char* name, const py::handle& value) {
  if (IsBool(value) || py::isinstance<py::str>(value) ||
      !(PyFloat_Check(value.ptr()) || PyIndex_Check(value.ptr()) || py::hasattr(value, "__float__"))) {
    Refuse(name, "a number", value);
  }
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

bool BoolValue(const char* name, const py::handle& value) {
  if (!IsBool(value)) Refuse(name, "True or False", value);
  return PyObject_IsTrue(value.ptr()) == 1;
}

const char* MinimizerName(SolverOptions::Minimizer minimizer) {
  return minimizer == SolverOptions::Minimizer::kGaussNewton ? "gauss_newton" : "levenberg_marquardt";
}

// One attribute: a getter, a checked setter (type here, range by the engine's own
// ValidateSolverOptions on a copy, so an invalid value never reaches the object), and its
// documentation.
struct Attribute {
  const char* name;
  const char* doc;
  py::object (*get)(const SolverOptions&);
  void (*set)(SolverOptions&, const py::handle&);
};

#define FORMWORK_INT_ATTRIBUTE(field, doc)                                                 \
  Attribute {                                                                              \
    #field, doc, [](const SolverOptions& o) -> py::object { return py::int_(o.field); },   \
        [](SolverOptions& o, const py::handle& v) { o.field = IntValue(#field, v); }       \
  }
#define FORMWORK_DOUBLE_ATTRIBUTE(field, doc)                                              \
  Attribute {                                                                              \
    #field, doc, [](const SolverOptions& o) -> py::object { return py::float_(o.field); }, \
        [](SolverOptions& o, const py::handle& v) { o.field = DoubleValue(#field, v); }    \
  }

const std::vector<Attribute>& Attributes() {
  static const std::vector<Attribute> attributes = {
      Attribute{"minimizer",
                "\"gauss_newton\" (the thesis's method: normal equations and line search, 2.2.1, "
                "2.2.3) or \"levenberg_marquardt\" (Ceres' trust region).",
                [](const SolverOptions& o) -> py::object { return py::str(MinimizerName(o.minimizer)); },
                [](SolverOptions& o, const py::handle& v) {
                  const std::string name = py::isinstance<py::str>(v) ? v.cast<std::string>() : "";
                  if (name == "gauss_newton") {
                    o.minimizer = SolverOptions::Minimizer::kGaussNewton;
                  } else if (name == "levenberg_marquardt") {
                    o.minimizer = SolverOptions::Minimizer::kLevenbergMarquardt;
                  } else {
                    throw Error(Field("minimizer"),
                                "expected \"gauss_newton\" or \"levenberg_marquardt\", got " +
                                    py::repr(v).cast<std::string>());
                  }
                }},
      FORMWORK_INT_ATTRIBUTE(max_iterations,
                             "Maximum number of steps (iteration 0, the initial evaluation, does not "
                             "count); int >= 0."),
      FORMWORK_DOUBLE_ATTRIBUTE(gradient_tolerance,
                                "eps_grad of 2.45: stop when max |J^T f| <= eps_grad (1 + F); >= 0."),
      FORMWORK_DOUBLE_ATTRIBUTE(step_tolerance,
                                "eps_x of 2.46: stop when the step |alpha d| <= eps_x (|x| + eps_x); >= 0."),
      FORMWORK_DOUBLE_ATTRIBUTE(function_tolerance,
                                "eps_F of 2.47: stop when |F_new - F| <= eps_F F; >= 0."),
      Attribute{"reuse_factorization",
                "Gauss-Newton on problems with >= 2000 free vertices: solve steps by conjugate "
                "gradients preconditioned with the last factorization (same steps to "
                "linear_tolerance, less work); bool.",
                [](const SolverOptions& o) -> py::object { return py::bool_(o.reuse_factorization); },
                [](SolverOptions& o, const py::handle& v) { o.reuse_factorization = BoolValue("reuse_factorization", v); }},
      FORMWORK_DOUBLE_ATTRIBUTE(linear_tolerance,
                                "Relative residual of the conjugate-gradient step solves; in (0, 1)."),
      FORMWORK_INT_ATTRIBUTE(max_linear_iterations,
                             "Conjugate-gradient iterations per step before factorizing; int >= 1."),
      Attribute{"linear_solver",
                "Gauss-Newton's step: \"cholesky\" (one factorization of J^T J per step) or "
                "\"sparsified_cg\" (conjugate gradients preconditioned by the factor of J^T J "
                "sparsified to the vertex pairs that share a face; for wide-stencil energies).",
                [](const SolverOptions& o) -> py::object {
                  return py::str(o.linear_solver == SolverOptions::LinearSolver::kCholesky ? "cholesky"
                                                                                          : "sparsified_cg");
                },
                [](SolverOptions& o, const py::handle& v) {
                  const std::string name = py::isinstance<py::str>(v) ? v.cast<std::string>() : "";
                  if (name == "cholesky") {
                    o.linear_solver = SolverOptions::LinearSolver::kCholesky;
                  } else if (name == "sparsified_cg") {
                    o.linear_solver = SolverOptions::LinearSolver::kSparsifiedCg;
                  } else {
                    throw Error(Field("linear_solver"), "expected \"cholesky\" or \"sparsified_cg\", got " +
                                                            py::repr(v).cast<std::string>());
                  }
                }},
      FORMWORK_DOUBLE_ATTRIBUTE(sparsified_cg_tolerance,
                                "Relative residual of the sparsified_cg step solves; in (0, 1)."),
      FORMWORK_INT_ATTRIBUTE(sparsified_cg_max_iterations,
                             "sparsified_cg iterations per step before solving it exactly; int >= 1."),
      FORMWORK_INT_ATTRIBUTE(num_threads,
                             "Threads for residual and Jacobian evaluation (and OpenBLAS under "
                             "CHOLMOD); int >= 1."),
  };
  return attributes;
}

#undef FORMWORK_INT_ATTRIBUTE
#undef FORMWORK_DOUBLE_ATTRIBUTE

void SetChecked(SolverOptions& options, const Attribute& attribute, const py::handle& value) {
  SolverOptions candidate = options;
  attribute.set(candidate, value);
  ValidateSolverOptions(candidate);
  options = candidate;
}

const Attribute& FindAttribute(const std::string& name) {
  std::string known;
  for (const Attribute& attribute : Attributes()) {
    if (name == attribute.name) return attribute;
    known += (known.empty() ? "" : ", ") + std::string(attribute.name);
  }
  throw Error("SolverOptions", "unknown option '" + name + "' (known: " + known + ")");
}

py::dict IterationToPython(const IterationReport& r) {
  py::dict report;
  report["iteration"] = r.iteration;
  report["cost"] = r.cost;
  report["max_gradient"] = r.max_gradient;
  report["step_size"] = r.step_size;
  report["step_norm"] = r.step_norm;
  report["evaluate_seconds"] = r.evaluate_seconds;
  report["assemble_seconds"] = r.assemble_seconds;
  report["factor_seconds"] = r.factor_seconds;
  report["regularization"] = r.regularization;
  report["line_search_evaluations"] = r.line_search_evaluations;
  report["linear_iterations"] = r.linear_iterations;
  report["factorized"] = r.factorized;
  py::dict energies;
  for (const auto& [name, value] : r.block_energies) energies[Utf8(name)] = value;
  report["block_energies"] = energies;
  return report;
}

}  // namespace

SolverOptions SolverOptionsFromPython(const py::object& options, const SolverOptions& defaults,
                                      const std::string& what) {
  if (options.is_none()) return defaults;
  if (!py::isinstance<SolverOptions>(options)) {
    throw Error(what, "expected a formwork.SolverOptions or None, got " + TypeName(options));
  }
  SolverOptions result = options.cast<SolverOptions>();
  result.callback = nullptr;  // the caller's progress bridge sets its own
  return result;
}

py::dict SolverSummaryToPython(const SolverSummary& summary) {
  py::dict result;
  result["converged"] = summary.converged;
  result["termination"] = Utf8(summary.termination);
  result["iterations"] = summary.iterations;
  result["initial_cost"] = summary.initial_cost;
  result["final_cost"] = summary.final_cost;
  result["seconds"] = summary.seconds;
  result["minimizer"] = summary.minimizer;
  result["symbolic_factorizations"] = summary.symbolic_factorizations;
  result["numeric_factorizations"] = summary.numeric_factorizations;
  py::list iterations;
  for (const IterationReport& r : summary.iterations_report) iterations.append(IterationToPython(r));
  result["iterations_report"] = iterations;
  return result;
}

void BindSolver(py::module_& m) {
  py::class_<SolverOptions> options(m, "SolverOptions", R"doc(
Options of the minimizer (C++ formwork::SolverOptions, thesis 2.2): for deform(..., options=)
and minimize(..., options=). Every attribute is checked when it is set: a wrong type (a bool
or float for an int, a bool or str for a number) or an invalid value raises formwork.Error
naming the field, e.g. "SolverOptions.max_iterations: must be >= 0, got -1", and leaves the
object unchanged.

SolverOptions(**fields) starts from the C++ defaults (eps_F = 1e-12);
SolverOptions.for_deformation(**fields) from the defaults deform() and minimize() use without
options (eps_F = 1e-7: the preservation energies have a non-zero minimum, and the near-rigid
drift after the shape has settled lowers F by ~1e-9 per step for hundreds of steps).
Progress callbacks are not options: pass `progress=` to the call.

Example::

    options = formwork.SolverOptions(max_iterations=20, minimizer="levenberg_marquardt")
    deformed, report = formwork.deform(mesh, setup, options=options)
)doc");

  auto apply = [](SolverOptions& o, const py::kwargs& fields) {
    for (const auto& [key, value] : fields) SetChecked(o, FindAttribute(key.cast<std::string>()), value);
  };
  options.def(py::init([apply](const py::kwargs& fields) {
                SolverOptions o;
                apply(o, fields);
                return o;
              }),
              "SolverOptions(**fields): the C++ defaults with `fields` set (checked as on assignment).");
  options.def_static(
      "for_deformation",
      [apply](const py::kwargs& fields) {
        SolverOptions o = DeformationSetup().solver;
        apply(o, fields);
        return o;
      },
      "The defaults of deform() and minimize() (function_tolerance = 1e-7) with `fields` set.");

  for (const Attribute& attribute : Attributes()) {
    const Attribute* a = &attribute;  // the list is static
    options.def_property(
        a->name, [a](const SolverOptions& o) { return a->get(o); },
        [a](SolverOptions& o, const py::handle& value) { SetChecked(o, *a, value); }, a->doc);
  }
  options.def("to_dict", [](const SolverOptions& o) {
    py::dict d;
    for (const Attribute& a : Attributes()) d[a.name] = a.get(o);
    return d;
  }, "The options as a dict {field: value}, in declaration order.");
  options.def("__eq__", [](const SolverOptions& a, const py::object& b) -> py::object {
    if (!py::isinstance<SolverOptions>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
    const SolverOptions& o = b.cast<const SolverOptions&>();
    for (const Attribute& attribute : Attributes()) {
      if (!attribute.get(a).equal(attribute.get(o))) return py::bool_(false);
    }
    return py::bool_(true);
  });
  options.attr("__hash__") = py::none();
  options.def("__repr__", [](const SolverOptions& o) {
    std::string text = "formwork.SolverOptions(";
    bool first = true;
    for (const Attribute& a : Attributes()) {
      text += (first ? "" : ", ") + std::string(a.name) + "=" + py::repr(a.get(o)).cast<std::string>();
      first = false;
    }
    return text + ")";
  });
  options.def(py::pickle(
      [](const SolverOptions& o) {
        py::dict d;
        for (const Attribute& a : Attributes()) d[a.name] = a.get(o);
        return d;
      },
      [](const py::dict& d) {
        SolverOptions o;
        for (const auto& [key, value] : d) SetChecked(o, FindAttribute(key.cast<std::string>()), value);
        return o;
      }));
}

}  // namespace formwork::python
