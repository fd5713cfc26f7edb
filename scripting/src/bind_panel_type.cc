// SPDX-License-Identifier: MIT
// Python binding of panel types (formwork/panel_type.h) created generically from the plugin
// registry: formwork.make_panel_type(id, **parameters) -> formwork.PanelType, to fit panels of a
// type to points, measure how far points are from a fitted panel, and look at the canonical
// surface, e.g. to check a new panel type plugin from a script before paneling with it.
#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <pybind11/eigen.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/panel_type.h"
#include "formwork/plugin_loader.h"
#include "parameter_conversion.h"

namespace formwork::python {
namespace {

using PointRows = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// A configured panel type: its descriptor (owned by the registry, which lives as long as the
// process) and resolved parameters, with the instance the factory made from them.
struct PythonPanelType {
  const PanelTypeDescriptor* descriptor = nullptr;
  ParameterValues parameters;
  std::shared_ptr<const PanelType> type;
};

PointRows FinitePoints(const py::handle& object, const std::string& what) {
  const Positions rows = PositionsFromArray(object, what);
  if (!rows.allFinite()) throw Error(what, "every coordinate must be finite");
  return rows;
}

Eigen::VectorXd CheckedShape(const PythonPanelType& t, const py::handle& object) {
  py::array array = py::array::ensure(object);
  if (!array || array.ndim() != 1) throw Error(t.descriptor->id, "shape: expected a one-dimensional array");
  const Eigen::VectorXd shape = VectorFromArray(array, t.descriptor->id + ": shape", array.shape(0));
  if (shape.size() != t.type->num_shape_parameters()) {
    throw Error(t.descriptor->id, fmt::format("shape: has {} values, the type has {} shape parameters", shape.size(),
                                              t.type->num_shape_parameters()));
  }
  if (!t.type->IsValidShape(shape)) {
    throw Error(t.descriptor->id, "shape: not a valid shape of this type (non-finite, or outside its domain)");
  }
  return shape;
}

Eigen::Isometry3d FrameFromPython(const std::string& owner, const py::handle& object) {
  const Eigen::Matrix4d m = py::cast<Eigen::Matrix4d>(object);
  if (!m.allFinite()) throw Error(owner, "frame: every entry must be finite");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      m.row(3).cwiseAbs().sum() - 1.0 > 1e-12 || m(3, 3) != 1.0) {
    throw Error(owner, "frame: expected a 4 x 4 rigid motion (orthonormal rotation, last row 0 0 0 1)");
  }
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = r;
  frame.translation() = m.topRightCorner<3, 1>();
  return frame;
}

}  // namespace

void BindPanelType(py::module_& m) {
  py::class_<PythonPanelType> panel_type(m, "PanelType", py::dynamic_attr(), R"doc(
A panel (mold) type from the plugin registry, configured: make it with
formwork.make_panel_type(id, **parameters). Each panel is the type's canonical surface with a
shape vector (e.g. [R] for a cylinder) placed by a rigid motion `frame` (world = frame *
canonical, a 4 x 4 matrix); help() on an instance shows the type's own description.
)doc");
  panel_type.def_property_readonly("id", [](const PythonPanelType& t) { return t.descriptor->id; });
  panel_type.def_property_readonly("label", [](const PythonPanelType& t) { return Utf8(t.descriptor->label); });
  panel_type.def_property_readonly("description", [](const PythonPanelType& t) { return Utf8(t.descriptor->description); });
  panel_type.def_property_readonly(
      "parameters", [](const PythonPanelType& t) { return ParametersToPython(t.parameters); },
      "The resolved parameters (a copy).");
  panel_type.def_property_readonly("num_shape_parameters", [](const PythonPanelType& t) { return t.type->num_shape_parameters(); });
  panel_type.def_property_readonly(
      "num_placement_parameters", [](const PythonPanelType& t) { return t.type->num_placement_parameters(); },
      "How many of the last shape parameters place a panel on its mold rather than shape the mold\n"
      "(the torus: sigma).");
  panel_type.def_property_readonly("uses_centering", [](const PythonPanelType& t) { return t.type->uses_centering(); });
  panel_type.def_property_readonly(
      "mold_cost", [](const PythonPanelType& t) { return t.type->mold_cost(); },
      "The type's own relative mold cost (paneling prices by the design's cost set instead).");
  panel_type.def("__repr__", [](const PythonPanelType& t) { return FactoryRepr("make_panel_type", t.descriptor->id, t.parameters); });

  panel_type.def(
      "fit",
      [](const PythonPanelType& t, const py::object& points) {
        const PointRows rows = FinitePoints(points, "points");
        PanelFit fit;
        {
          py::gil_scoped_release release;
          fit = t.type->Fit(rows);
        }
        py::dict out;
        out["shape"] = py::cast(fit.shape);
        out["frame"] = py::cast(Eigen::Matrix4d(fit.frame.matrix()));
        out["rms_distance"] = fit.rms_distance;
        return out;
      },
      py::arg("points"), R"doc(
Least-squares fit of a panel of this type to `points` (#P x 3, world coordinates). Returns a
dict {shape (float64 array), frame (4 x 4 rigid motion, world = frame * canonical),
rms_distance}. Raises formwork.Error if the points cannot determine a panel (too few, all
coincident) or are not finite.
)doc");
  panel_type.def(
      "closest_point",
      [](const PythonPanelType& t, const py::object& shape, const Eigen::Vector3d& point) {
        if (!point.allFinite()) throw Error(t.descriptor->id, "point: every coordinate must be finite");
        const SurfacePoint q = t.type->ClosestPoint(CheckedShape(t, shape), point);
        return py::make_tuple(q.point, q.normal);
      },
      py::arg("shape"), py::arg("point"),
      "The closest point on the canonical surface with `shape` to `point` (both in the canonical\n"
      "frame) and the unit normal there, as a tuple of two 3-vectors.");
  panel_type.def(
      "distances",
      [](const PythonPanelType& t, const py::object& shape, const py::object& frame, const py::object& points) {
        const Eigen::VectorXd s = CheckedShape(t, shape);
        const Eigen::Isometry3d f = FrameFromPython(t.descriptor->id, frame);
        const PointRows rows = FinitePoints(points, "points");
        Eigen::VectorXd d(rows.rows());
        {
          py::gil_scoped_release release;
          const Eigen::Isometry3d to_canonical = f.inverse();
          for (Eigen::Index i = 0; i < rows.rows(); ++i) {
            const Eigen::Vector3d p = to_canonical * Eigen::Vector3d(rows.row(i).transpose());
            d[i] = (t.type->ClosestPoint(s, p).point - p).norm();
          }
        }
        return d;
      },
      py::arg("shape"), py::arg("frame"), py::arg("points"),
      "Distance of each of `points` (#P x 3, world) to the panel (`shape`, `frame` as fit()\n"
      "returns them): a #P float64 array.");
  panel_type.def(
      "taylor_cubic",
      [](const PythonPanelType& t, const py::object& shape) {
        const PanelCubic c = t.type->TaylorCubic(CheckedShape(t, shape));
        py::dict out;
        out["a"] = c.a;
        out["b"] = c.b;
        out["c"] = c.c;
        out["d"] = c.d;
        out["e"] = c.e;
        out["f"] = c.f;
        return out;
      },
      py::arg("shape"),
      "The Taylor cubic z = a x^2 + b y^2 + c x^3 + d x^2 y + e x y^2 + f y^3 of the canonical\n"
      "surface at its origin (thesis Appendix B), the coordinates of the 6D pruning, as a dict.");
  panel_type.def(
      "is_valid_shape",
      [](const PythonPanelType& t, const py::object& shape) {
        py::array array = py::array::ensure(shape);
        if (!array || array.ndim() != 1) return false;
        const Eigen::VectorXd s = VectorFromArray(array, "shape", array.shape(0));
        return t.type->IsValidShape(s);
      },
      py::arg("shape"));

  m.def(
      "make_panel_type",
      [](const std::string& id, const py::kwargs& kwargs) {
        const PanelTypeDescriptor& descriptor = GlobalPluginRegistry().GetPanelType(id);  // lists known ids
        PythonPanelType t;
        t.descriptor = &descriptor;
        t.parameters = ResolveKeywordParameters(id, descriptor.parameters, kwargs);
        t.type = descriptor.create(t.parameters);
        py::object object = py::cast(std::move(t));
        object.attr("__doc__") =
            Utf8(DeclaredItemDoc(descriptor.label, descriptor.id, descriptor.description, descriptor.parameters));
        return object;
      },
      py::arg("id"), R"doc(
A panel type from the plugin registry, e.g. make_panel_type("panel.cylinder"). Keyword
arguments are its declared parameters (formwork.panel_type(id)["parameters"]); omitted ones
take their defaults. Raises formwork.Error naming the type and the parameter for an unknown
name, a wrong type or a value out of range, and listing the known ids for an unknown id.
)doc");
}

}  // namespace formwork::python
