// SPDX-License-Identifier: MIT
// Bad input to a deformation (issue 3, "Tests"): a path or patch that selects nothing, a factor
// <= 0, an unknown constraint type, conflicting hard constraints and degenerate faces give a
// one-line formwork::Error naming the culprit, from the constraints file and from the C++ API
// alike; never a crash or a NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "figures_support.h"
#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/error.h"
#include "formwork/generators.h"
#include "formwork/mesh_io.h"
#include "formwork/selection.h"

namespace formwork {
namespace {

using figures::Plugins;

// Runs `f`, which must throw formwork::Error with a one-line message containing `expected`.
void ExpectError(const std::string& what, const std::function<void()>& f, const std::string& expected) {
  try {
    f();
    ADD_FAILURE() << what << ": no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    std::cout << what << ": " << message << "\n";
    EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": not one line: " << message;
    EXPECT_NE(message.find(expected), std::string::npos) << what << ": " << message;
  }
}

const Mesh& Sphere() {
  static const Mesh sphere = MakeIcosphere(1.0, 2);
  return sphere;
}

// A constraints file with one constraint, parsed on the sphere.
void Parse(const std::string& constraint) {
  const nlohmann::json document = nlohmann::json::parse(R"({"constraints": [)" + constraint + "]}");
  ParseDeformationSetup(document, Sphere(), "bad.json");
}

DeformationSetup SetupWith(const DeformationConstraint& c) {
  DeformationSetup setup;
  setup.weights.position = 0.001;
  setup.solver.max_iterations = 5;
  setup.constraints.push_back(c);
  return setup;
}

DeformationConstraint Scalar(const std::string& type, double factor) {
  DeformationConstraint c;
  c.type = type;
  c.label = "constraints[0] (" + type + ")";
  c.factor = factor;
  return c;
}

TEST(BadInput, PathOrPatchSelectingNothing) {
  ExpectError("file: plane missing the mesh", [] {
    Parse(R"({"type": "length", "path": {"plane": {"point": [0, 0, 5], "normal": [0, 0, 1]}}, "factor": 0.5})");
  }, "does not cut the mesh");
  ExpectError("file: sphere patch with no face", [] {
    Parse(R"({"type": "area", "patch": {"sphere": {"center": [0, 0, 5], "radius": 0.1}}, "factor": 2})");
  }, "no face");
  ExpectError("selector: plane missing the mesh", [] {
    PlaneSection(Sphere(), Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::UnitZ());
  }, "plane");
  // The C++ API with empty selections built by hand.
  ExpectError("Deform: empty length path", [] { Deform(Sphere(), SetupWith(Scalar("length", 0.5)), Plugins()); },
              "the path has 0 points");
  ExpectError("Deform: empty normal-curvature path",
              [] { Deform(Sphere(), SetupWith(Scalar("normal_curvature", 2)), Plugins()); }, "the path has 0 points");
  ExpectError("Deform: empty area patch", [] { Deform(Sphere(), SetupWith(Scalar("area", 2)), Plugins()); },
              "no faces");
}

TEST(BadInput, FactorNotPositive) {
  for (const char* factor : {"0", "-1"}) {
    ExpectError(std::string("file: length factor ") + factor, [factor] {
      Parse(std::string(R"({"type": "length", "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}, "factor": )") +
            factor + "}");
    }, "must be positive");
    ExpectError(std::string("file: area factor ") + factor, [factor] {
      Parse(std::string(R"({"type": "area", "patch": {"sphere": {"center": [0, 0, 1], "radius": 0.5}}, "factor": )") +
            factor + "}");
    }, "must be positive");
  }
  for (double factor : {0.0, -1.0}) {
    DeformationConstraint length = Scalar("length", factor);
    length.path = PlaneSection(Sphere(), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
    ExpectError("Deform: length factor " + std::to_string(factor),
                [&] { Deform(Sphere(), SetupWith(length), Plugins()); }, "must be positive");
    DeformationConstraint area = Scalar("area", factor);
    area.faces = SelectFacesInSphere(Sphere(), Eigen::Vector3d(0, 0, 1), 0.5);
    ExpectError("Deform: area factor " + std::to_string(factor), [&] { Deform(Sphere(), SetupWith(area), Plugins()); },
                "must be positive");
  }
  // A normal curvature may be prescribed as 0 (flatten) or negative (turn convex into
  // concave): not an error, and the result is finite.
  DeformationConstraint flatten = Scalar("normal_curvature", 0.0);
  flatten.path = PlaneSection(Sphere(), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const DeformationResult result = Deform(Sphere(), SetupWith(flatten), Plugins());
  std::cout << "normal curvature factor 0: achieved " << result.constraints.at(0).achieved << " after "
            << result.summary.iterations << " iterations\n";
  EXPECT_TRUE(result.positions.allFinite());
  EXPECT_TRUE(std::isfinite(result.constraints.at(0).achieved));
}

TEST(BadInput, UnknownConstraintType) {
  ExpectError("file: unknown type", [] { Parse(R"({"type": "twist", "factor": 2})"); },
              "unknown constraint type 'twist'");
  ExpectError("Deform: unknown type", [] { Deform(Sphere(), SetupWith(Scalar("twist", 2)), Plugins()); },
              "energy.twist");
}

TEST(BadInput, ConflictingHardConstraints) {
  DeformationSetup setup;
  setup.fixed = {0, 1};
  DeformationConstraint move;
  move.type = "position";
  move.label = "constraints[0] (position)";
  move.vertices = {1, 2};
  move.translate = Eigen::Vector3d(0, 0, 0.1);
  setup.constraints.push_back(move);
  ExpectError("Deform: fixed vertex moved by a hard position", [&] { Deform(Sphere(), setup, Plugins()); },
              "conflicting hard constraints: vertex 1");
  // Two hard position constraints sending one vertex to two places.
  DeformationSetup two;
  two.constraints = {move, move};
  two.constraints[1].label = "constraints[1] (position)";
  two.constraints[1].translate = Eigen::Vector3d(0.1, 0, 0);
  ExpectError("Deform: one vertex, two hard targets", [&] { Deform(Sphere(), two, Plugins()); },
              "conflicting hard constraints");
  ExpectError("file: fixed set out of range", [] {
    ParseDeformationSetup(nlohmann::json::parse(R"({"fixed": [[100000]]})"), Sphere(), "bad.json");
  }, "100000");
  // Not a conflict: the same vertex held at the same place by both.
  setup.constraints[0].translate.setZero();
  EXPECT_NO_THROW(Deform(Sphere(), setup, Plugins()));
  // Measured, no error: a soft position on a fixed vertex. The hard constraint wins without a
  // message; only the report shows the soft target unmet (relative error ~1).
  setup.constraints[0].translate = Eigen::Vector3d(0, 0, 0.1);
  setup.constraints[0].soft = true;
  const DeformationResult soft = Deform(Sphere(), setup, Plugins());
  std::cout << "soft position on a fixed vertex: no error, relative error " << soft.constraints.at(0).relative_error << "\n";
  EXPECT_EQ(soft.positions.row(1), Sphere().positions().row(1));
  EXPECT_GT(soft.constraints.at(0).relative_error, 0.5);
}

// A 4 x 4 grid with vertex 6 moved onto vertex 5: its two faces have zero area.
Mesh GridWithDegenerateFaces() {
  const Mesh grid = MakePlaneGrid(1.0, 1.0, 4, 4);
  Positions p = grid.positions();
  p.row(6) = p.row(5);
  return Mesh::FromArrays(p, grid.faces(), "degenerate grid");
}

TEST(BadInput, DegenerateFaces) {
  const Mesh mesh = GridWithDegenerateFaces();
  ASSERT_EQ((FaceAreas(mesh).array() == 0).count(), 2);
  // From a file (the CLI's way in): refused with the file and line.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "formwork_figures_degenerate.off";
  std::filesystem::remove(file);
  WriteMesh(mesh, file.string());
  ExpectError("ReadMesh: zero-area faces", [&] { ReadMesh(file.string()); }, file.string());
  std::filesystem::remove(file);
  // Built in memory and deformed directly: MEASURED, no error and no warning. The metric
  // energies give a zero-area reference face the weight A_f / A_M = 0 (3.10) and skip it, so
  // the solve runs on the other faces and stays finite.
  DeformationSetup setup;
  setup.fixed = {0};
  DeformationConstraint length;
  length.type = "length";
  length.label = "constraints[0] (length)";
  length.path = ShortestSurfacePath(mesh, {0, 24}, false);
  length.factor = 1.2;
  setup.constraints.push_back(length);
  setup.solver.max_iterations = 20;
  const DeformationResult result = Deform(mesh, setup, Plugins());
  figures::Print("degenerate grid, length x1.2", result);
  EXPECT_TRUE(result.positions.allFinite());
  EXPECT_TRUE(std::isfinite(result.summary.final_cost));
  EXPECT_TRUE(std::isfinite(result.constraints.at(0).achieved));
}

}  // namespace
}  // namespace formwork
