// SPDX-License-Identifier: MIT
// Shared checks for the selector tests: one-line errors that name the selector, and paths that
// run along mesh edges.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "formwork/error.h"
#include "formwork/mesh.h"
#include "formwork/surface_path.h"

namespace formwork::testing {

/// Expects `statement` to throw formwork::Error whose one-line message starts with `where: `
/// and contains `fragment`.
#define EXPECT_SELECTOR_ERROR(statement, where, fragment)                                   \
  do {                                                                                      \
    try {                                                                                   \
      statement;                                                                            \
      ADD_FAILURE() << "expected formwork::Error from " << (where);                        \
    } catch (const formwork::Error& e) {                                                    \
      const std::string message = e.what();                                                 \
      EXPECT_EQ(message.rfind(std::string(where) + ": ", 0), 0u) << "message: " << message; \
      EXPECT_NE(message.find(fragment), std::string::npos) << "message: " << message;       \
      EXPECT_EQ(message.find('\n'), std::string::npos) << "message: " << message;           \
    }                                                                                       \
  } while (0)

/// The vertex a MeshPoint sits at (a barycentric coordinate of exactly 1), or -1.
inline int VertexOf(const Mesh& mesh, const MeshPoint& point) {
  int k = 0;
  for (const auto vh : mesh.om().fv_range(TriMesh::FaceHandle(point.face))) {
    if (point.barycentric[k++] == 1.0) return vh.idx();
  }
  return -1;
}

/// True if every point of `path` is at a vertex and consecutive ones (with the closing pair
/// when closed) are joined by a mesh edge.
inline ::testing::AssertionResult RunsAlongEdges(const Mesh& mesh, const SurfacePath& path) {
  const int n = static_cast<int>(path.points.size());
  for (int i = 0; i < path.num_segments(); ++i) {
    const int a = VertexOf(mesh, path.points[i]), b = VertexOf(mesh, path.points[(i + 1) % n]);
    if (a < 0 || b < 0) return ::testing::AssertionFailure() << "point " << i << " not at a vertex";
    if (!mesh.om().find_halfedge(TriMesh::VertexHandle(a), TriMesh::VertexHandle(b)).is_valid()) {
      return ::testing::AssertionFailure() << "vertices " << a << " and " << b << " share no edge";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace formwork::testing
