// SPDX-License-Identifier: MIT
// Internal to the Python module: the Bind* functions module.cc calls, one per bound concept,
// and the numpy <-> Eigen checks they share. Not a public header.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "formwork/image.h"
#include "formwork/mesh.h"
#include "formwork/solver.h"

namespace formwork::python {

namespace py = pybind11;

void BindError(py::module_& m);
void BindMesh(py::module_& m);
void BindMeshIo(py::module_& m);
void BindGeometry(py::module_& m);
void BindTopology(py::module_& m);
void BindGenerators(py::module_& m);
void BindPluginRegistry(py::module_& m);
void BindDeformation(py::module_& m);
void BindCurvatureField(py::module_& m);
void BindCurvatureProcessing(py::module_& m);
void BindImage(py::module_& m);
void BindImageDeformation(py::module_& m);
void BindPaneling(py::module_& m);
void BindSurfacePath(py::module_& m);
void BindSelection(py::module_& m);
void BindSolver(py::module_& m);
void BindEnergyBlock(py::module_& m);
void BindEnergyProblem(py::module_& m);
void BindDerivativeCheck(py::module_& m);
void BindSession(py::module_& m);
void BindCurvatureFilter(py::module_& m);
void BindPanelType(py::module_& m);
void BindRender(py::module_& m);

// pybind11's Eigen caster rejects a wrongly shaped array with a generic TypeError listing the
// overloads; these converters instead throw formwork::Error naming the argument and the shape
// that was given, so the message says what to fix. `what` names the argument.

/// Any array-like of numbers with shape (#V, 3), converted to float64.
Positions PositionsFromArray(const py::handle& object, const std::string& what);
/// An integer array-like with shape (#F, 3); values must fit 32-bit indices (range against #V is
/// checked by the engine, which knows #V).
FaceIndices FaceIndicesFromArray(const py::handle& object, const std::string& what);
/// A one-dimensional array-like of numbers with `expected_size` entries, converted to float64.
Eigen::VectorXd VectorFromArray(const py::handle& object, const std::string& what,
                                Eigen::Index expected_size);

/// A one-dimensional integer array-like (list, tuple, numpy array; empty allowed) of indices
/// that fit 32 bits, in the given order. Range against the mesh is the caller's check.
std::vector<int> IndicesFromArray(const py::handle& object, const std::string& what);

/// An image from a numpy-like array (height, width[, channels 1-4]) of values in [0, 255].
Image ImageFromArray(const py::handle& object, const std::string& what);
/// A uint8 array (height, width) for one channel, else (height, width, channels); a copy.
py::array_t<std::uint8_t> ImageToArray(const Image& image);

/// A Python str from engine text, which is UTF-8 except possibly for file names taken from the
/// file system: undecodable bytes are replaced rather than turning an error into another one.
py::str Utf8(const std::string& text);

/// The Python value (dict, list, str, int, float, bool, None) of a JSON document, through its
/// text and Python's json module: exact, and the same data the CLI prints with --json.
py::object JsonToPython(const nlohmann::json& json);

/// The JSON document of a Python dict, list, str, number, bool or None (numpy arrays and scalars
/// through their tolist()), so dicts are validated by exactly the parsers of the corresponding
/// files. Non-finite floats become the strings "nan", "inf", "-inf", which those parsers refuse
/// with a message naming the entry. Throws formwork::Error for other types.
nlohmann::json PythonToJson(const py::object& object);

/// Bridges a Python progress callable to SolverOptions::callback. The callable gets a dict
/// (iteration, cost, max_gradient, step_size, evaluate_seconds, factor_seconds) and returns
/// False to cancel (None or True continue). It runs with the GIL re-acquired; a Python exception
/// must not unwind through the solver, so it cancels the solve and is kept here: call
/// RethrowIfFailed() after the solve returns. The callback also checks for Ctrl-C
/// (PyErr_CheckSignals) at every iteration, with or without a callable: a SIGINT during the
/// solve cancels it there and RethrowIfFailed() raises KeyboardInterrupt.
class ProgressBridge {
 public:
  explicit ProgressBridge(py::object progress) : progress_(std::move(progress)) {}
  /// Never empty: without a callable it still checks for Ctrl-C.
  std::function<bool(const IterationReport&)> Callback();
  void RethrowIfFailed() const;

 private:
  py::object progress_;
  std::exception_ptr error_;
};

/// The options of a formwork.SolverOptions object, or `defaults` if `options` is None; throws
/// formwork.Error naming `what` for any other type.
SolverOptions SolverOptionsFromPython(const py::object& options, const SolverOptions& defaults,
                                      const std::string& what);

/// A SolverSummary as a dict: converged, termination, iterations, initial_cost, final_cost,
/// seconds, minimizer, symbolic_factorizations, numeric_factorizations and iterations_report
/// (a list of dicts with every IterationReport field, block_energies as a dict).
py::dict SolverSummaryToPython(const SolverSummary& summary);

}  // namespace formwork::python
