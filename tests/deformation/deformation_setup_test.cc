// SPDX-License-Identifier: MIT
// Constraints files: the issue's example parses as written; every mistake gets one line naming
// the file, the entry and the problem.
#include "formwork/deformation_setup.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/generators.h"

namespace formwork {
namespace {

using Json = nlohmann::json;

std::string ErrorOf(const Json& document, const Mesh& mesh) {
  try {
    ParseDeformationSetup(document, mesh, "c.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DeformationSetup, ParsesTheIssueExampleAsWritten) {
  const Mesh sphere = MakeIcosphere(1.0, 4);
  const Json document = Json::parse(R"({
    "weights": {"conformal": 1.0, "areal": 1.0, "curvature": 1e-5, "position": 0.0},
    "fixed": [{"below_plane": {"point": [0, 0, -0.4], "normal": [0, 0, 1]}}],
    "constraints": [
      {"type": "length", "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}, "factor": 0.5},
      {"type": "position", "vertices": {"box": {"min": [-1, -1, 0.9], "max": [1, 1, 2]}}, "translate": [0.15, 0, 0]},
      {"type": "area", "patch": {"sphere": {"center": [0, 0, 1], "radius": 0.3}}, "factor": 2.5},
      {"type": "normal_curvature", "path": {"vertices": [12, 507, 988]}, "factor": 2.0}
    ],
    "solver": {"minimizer": "gauss_newton", "max_iterations": 50}
  })");
  const DeformationSetup setup = ParseDeformationSetup(document, sphere, "example.json");
  EXPECT_DOUBLE_EQ(setup.weights.curvature, 1e-5);
  ASSERT_EQ(setup.constraints.size(), 4u);
  EXPECT_FALSE(setup.fixed.empty());
  for (int v : setup.fixed) EXPECT_LT(sphere.point(v).z(), -0.4);
  const DeformationConstraint& length = setup.constraints[0];
  EXPECT_EQ(length.type, "length");
  EXPECT_TRUE(length.path.closed);
  EXPECT_NEAR(length.path.Length(sphere), 2 * M_PI, 0.02);  // the equator of the unit sphere
  EXPECT_DOUBLE_EQ(*length.factor, 0.5);
  const DeformationConstraint& position = setup.constraints[1];
  EXPECT_FALSE(position.soft);
  EXPECT_TRUE(position.translate.isApprox(Eigen::Vector3d(0.15, 0, 0)));
  for (int v : position.vertices) EXPECT_GE(sphere.point(v).z(), 0.9);
  EXPECT_FALSE(setup.constraints[2].faces.empty());
  EXPECT_GE(setup.constraints[3].path.points.size(), 3u);
  EXPECT_EQ(setup.solver.minimizer, SolverOptions::Minimizer::kGaussNewton);
  EXPECT_EQ(setup.solver.max_iterations, 50);
}

TEST(DeformationSetup, MistakesNameTheEntry) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  EXPECT_EQ(ErrorOf(Json::parse(R"({"weigths": {}})"), sphere),
            "c.json: unknown key 'weigths' (expected one of: constraints, description, fixed, solver, weights)");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"weights": {"areal": -1}})"), sphere),
            "c.json: weights.areal: must not be negative, got -1");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"constraints": [{"type": "lenght"}]})"), sphere),
            "c.json: constraints[0].type: unknown constraint type 'lenght' (expected length, area, "
            "normal_curvature, path_curvature, position, triangle_metric or energy)");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"constraints": [{"type": "length", "path": {"vertices": [1, 2]},
                                    "factor": 2, "target": 1}]})"), sphere),
            "c.json: constraints[0]: give exactly one of 'target' (absolute) and 'factor' (of the current value)");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"constraints": [{"type": "area", "patch": {"cube": {}}, "factor": 2}]})"), sphere),
            "c.json: constraints[0].patch: no selector (expected one of: box, faces, inside_path, sphere)");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"constraints": [{"type": "length",
                                    "path": {"plane": {"point": [0, 0, 0], "norml": [0, 0, 1]}}, "factor": 2}]})"), sphere),
            "c.json: constraints[0].path.plane: unknown key 'norml' (expected one of: normal, point)");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"constraints": [{"type": "length", "path": {"vertices": [1, 2]}, "factor": -2}]})"), sphere),
            "c.json: constraints[0].factor: a length target must be positive");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"solver": {"minimizer": "newton"}})"), sphere),
            "c.json: solver.minimizer: unknown minimizer 'newton' (expected gauss_newton or levenberg_marquardt)");
  EXPECT_EQ(ErrorOf(Json::parse(R"({"fixed": [{"box": {"min": [0, 0], "max": [1, 1, 1]}}]})"), sphere),
            "c.json: fixed[0].box.min: expected [x, y, z], got [0,0]");
  // A selector's own error keeps its words, prefixed by where it was used.
  const std::string empty = ErrorOf(Json::parse(R"({"fixed": [{"box": {"min": [5, 5, 5], "max": [6, 6, 6]}}]})"), sphere);
  EXPECT_EQ(empty.rfind("c.json: fixed[0].box: ", 0), 0u) << empty;
  const std::string range = ErrorOf(Json::parse(R"({"fixed": [[0, 99999]]})"), sphere);
  EXPECT_NE(range.find("99999"), std::string::npos) << range;
}

TEST(DeformationSetup, FileErrorsNameTheLine) {
  const Mesh sphere = MakeIcosphere(1.0, 1);
  const std::string path = (std::filesystem::temp_directory_path() / "formwork-bad-constraints.json").string();
  {
    std::ofstream stream(path);
    stream << "{\n  \"weights\": {\n    \"areal\": 1.0,\n  }\n}\n";
  }
  try {
    ReadDeformationSetup(path, sphere);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ":4: invalid JSON", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  // A number beyond double's range is nlohmann's out_of_range, not a parse error: it must
  // still be one line naming the file and the line of the number.
  {
    std::ofstream stream(path);
    stream << "{\n  \"weights\": {\n    \"areal\": 1e999\n  }\n}\n";
  }
  try {
    ReadDeformationSetup(path, sphere);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ":3: invalid JSON: number overflow", 0), 0u) << message;
    EXPECT_NE(message.find("1e999"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  std::filesystem::remove(path);
  EXPECT_THROW(ReadDeformationSetup("/nonexistent/c.json", sphere), Error);
}

}  // namespace
}  // namespace formwork

namespace formwork {
namespace {

TEST(DeformationSetup, GenericEnergyEntryNamesAnyBlockWithItsParameters) {
  const Mesh sphere = MakeIcosphere(1.0, 2);
  const Json document = Json::parse(R"({"constraints": [
      {"type": "energy", "id": "energy.bending", "parameters": {"weight": 0.5, "flag": true, "n": 3, "s": "x"},
       "name": "keep bends"},
      {"type": "energy", "id": "energy.length", "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}},
       "factor": 0.8, "weight": 2},
      {"type": "energy", "id": "energy.position", "vertices": [1, 2], "patch": {"faces": [0, 3]},
       "targets": [1, 2.5]}
  ]})");
  const DeformationSetup setup = ParseDeformationSetup(document, sphere, "c.json");
  ASSERT_EQ(setup.constraints.size(), 3u);
  const DeformationConstraint& bending = setup.constraints[0];
  EXPECT_EQ(bending.type, "energy");
  EXPECT_EQ(bending.energy_id, "energy.bending");
  EXPECT_EQ(bending.label, "constraints[0] (energy energy.bending 'keep bends')");
  EXPECT_EQ(std::get<double>(bending.parameters.at("weight")), 0.5);
  EXPECT_EQ(std::get<bool>(bending.parameters.at("flag")), true);
  EXPECT_EQ(std::get<std::int64_t>(bending.parameters.at("n")), 3);
  EXPECT_EQ(std::get<std::string>(bending.parameters.at("s")), "x");
  EXPECT_FALSE(bending.target || bending.factor);
  const DeformationConstraint& length = setup.constraints[1];
  EXPECT_EQ(length.label, "constraints[1] (energy energy.length)");
  EXPECT_DOUBLE_EQ(*length.factor, 0.8);
  EXPECT_EQ(std::get<double>(length.parameters.at("weight")), 2.0);  // `weight` goes in as a parameter
  EXPECT_GE(length.path.points.size(), 3u);
  const DeformationConstraint& position = setup.constraints[2];
  EXPECT_EQ(position.vertices, (std::vector<int>{1, 2}));
  EXPECT_EQ(position.faces, (std::vector<int>{0, 3}));
  ASSERT_EQ(position.element_targets.size(), 2);
  EXPECT_EQ(position.element_targets[1], 2.5);
}

TEST(DeformationSetup, GenericEnergyMistakesNameTheEntry) {
  const Mesh sphere = MakeIcosphere(1.0, 1);
  auto error = [&](const char* constraint) {
    return ErrorOf(Json::parse(std::string(R"({"constraints": [)") + constraint + "]}"), sphere);
  };
  EXPECT_EQ(error(R"({"type": "energy"})"), "c.json: constraints[0]: missing key 'id'");
  EXPECT_EQ(error(R"({"type": "energy", "id": ""})"),
            "c.json: constraints[0].id: must name an energy block (see formwork plugins)");
  EXPECT_EQ(error(R"({"type": "energy", "id": "energy.x", "parameters": [1]})"),
            "c.json: constraints[0].parameters: expected an object of parameter values");
  EXPECT_EQ(error(R"({"type": "energy", "id": "energy.x", "parameters": {"k": [1]}})"),
            "c.json: constraints[0].parameters.k: expected a bool, a number or a string, got [1]");
  EXPECT_EQ(error(R"({"type": "energy", "id": "energy.x", "weight": 1, "parameters": {"weight": 2}})"),
            "c.json: constraints[0].weight: give the weight here or in 'parameters', not both");
  EXPECT_EQ(error(R"({"type": "energy", "id": "energy.x", "target": 1, "factor": 2})"),
            "c.json: constraints[0]: give at most one of 'target' and 'factor'");
  EXPECT_NE(error(R"({"type": "energy", "id": "energy.x", "translate": [0, 0, 1]})").find("unknown key 'translate'"),
            std::string::npos);
}

}  // namespace
}  // namespace formwork
