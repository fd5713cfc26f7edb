// SPDX-License-Identifier: MIT
// What the workbench's solve buttons compute, in one place for the docks and for
// formwork.gui.solve(): the constraint dock's Solve and live re-solves, and the image mode's
// Deform, build their engine setups and store their results through these functions, so a
// solve echoed into the console as a line and run there gives the same numbers.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/image_deformation.h"
#include "formwork/mesh.h"
#include "formwork/session.h"
#include "workbench_document.h"

namespace formwork_gui {

/// The deformation of a mesh session: `setup` (a constraints document, docs/constraints.md)
/// parsed on `input` (messages name "constraints"), `adaptive_weights` (`#V`, the painted
/// field; 1 where nothing was painted) as the preservation energies' per-vertex weights, and,
/// when `start` is not null (`#V x 3`, the last result), the solver's starting point (the
/// live re-solves). Throws formwork::Error from the parser.
formwork::DeformationSetup MeshSolveSetup(const nlohmann::json& setup, const formwork::Mesh& input,
                                          const Eigen::VectorXd& adaptive_weights, const formwork::Positions* start);

/// What a mesh session stores of a deformation: the positions and the report (ToJson).
formwork::SessionResult MeshSolveResult(const formwork::DeformationResult& result);

/// What an image session stores of an image deformation: the solve's piecewise linear map at
/// the vertices of `shown` (the document's mesh, MapThroughDeformation of image_result.h) and
/// the report (ToJson).
formwork::SessionResult ImageSolveResult(const formwork::Mesh& shown, const formwork::ImageDeformationResult& result);

/// The same solve in the engine's session form (formwork::ImageSessionResult), with `setup`,
/// the setup it ran with: what the document saves (WorkbenchDocument::image_solve).
ImageSolveRecord ImageSolveRecordOf(const nlohmann::json& setup, const formwork::ImageDeformationResult& result);

}  // namespace formwork_gui
