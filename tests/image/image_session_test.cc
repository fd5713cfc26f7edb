// SPDX-License-Identifier: MIT
// Image sessions with a painted salience field (session_solve.h): the field lives on the
// photo's constraint-free triangulation, reaches the solve as per-pixel weights, and protects
// the regions painted stiff; bad fields are refused with one line naming the session.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "build_tree_plugins.h"
#include "formwork/image.h"
#include "formwork/image_deformation.h"
#include "formwork/image_mesh.h"
#include "formwork/session.h"
#include "formwork/session_solve.h"
#include "image_test_support.h"
#include "test_files.h"

namespace formwork {
namespace {

using testing::TemporaryFolder;

constexpr int kWidth = 120;
constexpr int kHeight = 90;

// A square in the middle of the photo doubles its area: the rest of the photo is squeezed,
// symmetrically about x = 60 unless the weights say otherwise.
Session GrowingSquareSession(const std::string& photo) {
  Session session = NewSession(photo);
  session.setup = nlohmann::json::parse(R"({
    "mesh": {"max_edge_px": 8},
    "constraints": [{"type": "area", "polygon": [[50, 35], [70, 35], [70, 55], [50, 55]], "factor": 2.0}]})");
  return session;
}

// Mean |area ratio - 1| of the solve's triangles whose rest centroid is in the band
// 10 < |x - 60| < 40 on one side (left: x < 60) and outside the square's rows' neighbourhood.
double MeanAreaChange(const Session& session, const Mesh& rest, bool left) {
  const Positions& p0 = rest.positions();
  const Positions& p1 = session.result->positions;
  double sum = 0;
  int count = 0;
  for (Eigen::Index f = 0; f < rest.faces().rows(); ++f) {
    const int a = rest.faces()(f, 0), b = rest.faces()(f, 1), c = rest.faces()(f, 2);
    const double cx = (p0(a, 0) + p0(b, 0) + p0(c, 0)) / 3;
    const double d = std::abs(cx - 60);
    if (d < 10 || d > 40 || (cx < 60) != left) continue;
    auto area = [&](const Positions& p) {
      return (p(b, 0) - p(a, 0)) * (p(c, 1) - p(a, 1)) - (p(b, 1) - p(a, 1)) * (p(c, 0) - p(a, 0));
    };
    sum += std::abs(area(p1) / area(p0) - 1.0);
    ++count;
  }
  return sum / count;
}

// The rest triangulation of the solve, the mesh the result's positions belong to.
Mesh SolveMesh(const Session& session, const Image& photo) {
  return ImageSolveMesh(photo.width, photo.height, ImageSessionSetup(session, photo)).mesh;
}

// ImageSolveMesh rebuilds exactly the triangulation DeformImage solved on (a pin, a line and a
// polygon as its constraint vertices and edges), so a stored result can be matched to it.
TEST(ImageSession, ImageSolveMeshIsTheSolvesOwnTriangulation) {
  const TemporaryFolder folder;
  const std::string photo_path = folder.File("photo.png");
  const Image photo = testing::SmoothImage(kWidth, kHeight, 3);
  WriteImage(photo, photo_path);
  Session session = GrowingSquareSession(photo_path);
  session.setup["constraints"].push_back({{"type", "straight"}, {"polyline", {{10, 80}, {40, 76}, {100, 82}}}});
  session.setup["constraints"].push_back({{"type", "pin"}, {"points", {{15, 15}}}});
  const ImageDeformationSetup setup = ImageSessionSetup(session, photo);
  const ImageDeformationResult solved = DeformImage(photo, setup, testing::BuildTreePlugins());
  const ImageMesh again = ImageSolveMesh(photo.width, photo.height, setup);
  EXPECT_EQ(again.mesh.positions(), solved.mesh.mesh.positions());
  EXPECT_EQ(again.mesh.faces(), solved.mesh.mesh.faces());
  EXPECT_EQ(again.curve_vertices, solved.mesh.curve_vertices);
  EXPECT_EQ(again.point_vertices, solved.mesh.point_vertices);
}

TEST(ImageSession, PaintedSalienceProtectsTheStiffSide) {
  const TemporaryFolder folder;
  const std::string photo_path = folder.File("photo.png");
  const Image photo = testing::SmoothImage(kWidth, kHeight, 3);
  WriteImage(photo, photo_path);

  Session plain = GrowingSquareSession(photo_path);
  SolveSession(plain, testing::BuildTreePlugins());
  const Mesh rest = SolveMesh(plain, photo);
  ASSERT_EQ(plain.result->positions.rows(), rest.num_vertices());
  const double plain_left = MeanAreaChange(plain, rest, true), plain_right = MeanAreaChange(plain, rest, false);
  std::printf("no salience: mean area change left %.4f, right %.4f\n", plain_left, plain_right);
  // Symmetric problem, (nearly) symmetric answer: the triangulation itself is not exactly
  // mirror-symmetric.
  EXPECT_NEAR(plain_left / plain_right, 1.0, 0.15);

  // Weight 10 on the left half of the photo, 1 on the right, painted on the session's mesh.
  Session painted = GrowingSquareSession(photo_path);
  const Mesh field_mesh = ImageSessionMesh(kWidth, kHeight);
  SessionField salience;
  salience.values.resize(field_mesh.num_vertices());
  for (int v = 0; v < field_mesh.num_vertices(); ++v) {
    salience.values[v] = field_mesh.positions()(v, 0) < 60 ? 10.0 : 1.0;
  }
  painted.fields["salience"] = salience;
  SolveSession(painted, testing::BuildTreePlugins());
  ASSERT_EQ(painted.result->positions.rows(), rest.num_vertices());
  const double left = MeanAreaChange(painted, rest, true), right = MeanAreaChange(painted, rest, false);
  std::printf("salience 10 left, 1 right: mean area change left %.4f, right %.4f\n", left, right);
  EXPECT_LT(left, 0.5 * right);
  EXPECT_LT(left, plain_left);
  // The area target is still nearly met (measured 0.987 of it: the stiffer energies pull
  // against the constraint's default weight of 1).
  EXPECT_NEAR(painted.result->report["constraints"][0]["achieved"].get<double>() /
                  painted.result->report["constraints"][0]["target"].get<double>(),
              1.0, 0.03);
}

TEST(ImageSession, UniformSalienceOfOneChangesNothing) {
  // Weight 1 everywhere is what no salience means: the same solve bit for bit.
  const TemporaryFolder folder;
  const std::string photo_path = folder.File("photo.png");
  WriteImage(testing::SmoothImage(kWidth, kHeight, 3), photo_path);
  Session plain = GrowingSquareSession(photo_path);
  SolveSession(plain, testing::BuildTreePlugins());
  Session ones = GrowingSquareSession(photo_path);
  SessionField salience;
  salience.values = Eigen::VectorXd::Ones(ImageSessionMesh(kWidth, kHeight).num_vertices());
  ones.fields["salience"] = salience;
  SolveSession(ones, testing::BuildTreePlugins());
  EXPECT_EQ(ones.result->positions, plain.result->positions);
}

TEST(ImageSession, BadSalienceFieldsAreRefused) {
  const TemporaryFolder folder;
  const std::string photo_path = folder.File("photo.png");
  const Image photo = testing::SmoothImage(kWidth, kHeight, 3);
  WriteImage(photo, photo_path);
  const int vertices = ImageSessionMesh(kWidth, kHeight).num_vertices();
  SessionSolveOptions options;
  options.where = folder.File("photo.session.json");

  Session session = GrowingSquareSession(photo_path);
  session.fields["salience"].values = Eigen::VectorXd::Ones(vertices - 1);
  EXPECT_FORMWORK_ERROR(ImageSessionSetup(session, photo, options), "photo.session.json: field 'salience' has");

  session.fields["salience"].values = Eigen::VectorXd::Ones(vertices);
  session.fields["salience"].values[7] = 0;
  EXPECT_FORMWORK_ERROR(ImageSessionSetup(session, photo, options), "vertex 7 has weight 0");

  session.fields["salience"].values[7] = 1;
  session.fields["salience"].domain = "sample";
  EXPECT_FORMWORK_ERROR(ImageSessionSetup(session, photo, options), "must be per vertex");

  session.fields["salience"].domain = "vertex";
  WriteImage(photo, folder.File("weights.png"));
  session.setup["salience"] = {{"image", "weights.png"}};
  EXPECT_FORMWORK_ERROR(ImageSessionSetup(session, photo, options), "keep one");
  // A failed solve keeps the previous (absent) result.
  EXPECT_FORMWORK_ERROR(SolveSession(session, testing::BuildTreePlugins(), options), "keep one");
  EXPECT_FALSE(session.result.has_value());
}

}  // namespace
}  // namespace formwork
