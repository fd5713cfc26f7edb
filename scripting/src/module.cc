// SPDX-License-Identifier: MIT
// Entry point of the compiled extension `formwork._formwork`. The Python package `formwork`
// (scripting/python/formwork/__init__.py) re-exports everything defined here.
#include "bindings.h"
#include "formwork/version.h"

PYBIND11_MODULE(_formwork, m) {
  namespace fp = formwork::python;
  m.doc() =
      "Compiled core of the formwork package: meshes, mesh files, geometry, topology, fixture\n"
      "meshes and the plugin registry of the Formwork engine. Import `formwork` instead.";
  m.attr("__version__") = FORMWORK_VERSION_STRING;
  // The exception first: every later binding may raise it.
  fp::BindError(m);
  fp::BindMesh(m);
  fp::BindMeshIo(m);
  fp::BindGeometry(m);
  fp::BindTopology(m);
  fp::BindGenerators(m);
  fp::BindPluginRegistry(m);
  fp::BindDeformation(m);
  fp::BindCurvatureField(m);
  fp::BindCurvatureProcessing(m);
  fp::BindImage(m);
  fp::BindImageDeformation(m);
  fp::BindPaneling(m);
  fp::BindSurfacePath(m);
  fp::BindSelection(m);
  // SolverOptions before the energies and minimize(), whose signatures name it.
  fp::BindSolver(m);
  fp::BindEnergyBlock(m);
  fp::BindEnergyProblem(m);
  fp::BindDerivativeCheck(m);
  fp::BindSession(m);
  fp::BindCurvatureFilter(m);
  fp::BindPanelType(m);
  fp::BindRender(m);
}
