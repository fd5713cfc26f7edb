// SPDX-License-Identifier: MIT
// The triangle mesh every part of Formwork works on: an OpenMesh half-edge mesh with double
// precision points, plus named per-vertex and per-face scalar attributes.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
// OpenMesh requires its IO header before the mesh kernel.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace formwork {

struct OpenMeshTraits : public OpenMesh::DefaultTraitsDouble {
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

/// `#V x 3` vertex positions, row-major so that each vertex is one contiguous block of three
/// doubles (the parameter block layout of the solver).
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// `#F x 3` vertex indices of triangles, counter-clockwise seen from outside.
using FaceIndices = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A manifold triangle mesh (possibly with boundary, possibly with isolated vertices) and its
/// named scalar attributes. Vertex and face indices are dense, 0-based, and stable as long as the
/// connectivity is not edited. Copyable (deep copy).
class Mesh {
 public:
  Mesh() = default;

  /// Builds a mesh from arrays. Throws formwork::Error if an index is out of range, a face
  /// repeats a vertex, a coordinate is not finite, or a face would make an edge non-manifold.
  /// `where` names the source in error messages. If `rejected_faces` is given, faces that
  /// OpenMesh cannot add (non-manifold edge or vertex) are skipped and listed there instead.
  static Mesh FromArrays(const Positions& positions, const FaceIndices& faces,
                         const std::string& where = "mesh",
                         std::vector<int>* rejected_faces = nullptr);

  int num_vertices() const { return static_cast<int>(mesh_.n_vertices()); }
  int num_faces() const { return static_cast<int>(mesh_.n_faces()); }
  int num_edges() const { return static_cast<int>(mesh_.n_edges()); }
  bool empty() const { return mesh_.n_vertices() == 0; }

  /// `#V x 3` copy of the vertex positions.
  Positions positions() const;
  /// Replaces all vertex positions; `positions` must be `#V x 3` with finite values.
  void SetPositions(const Positions& positions);
  /// `#F x 3` copy of the triangles' vertex indices.
  FaceIndices faces() const;

  Eigen::Vector3d point(int vertex) const;

  /// Named per-vertex scalar attributes (e.g. "kappa1", "weight"); `values` has `#V` entries.
  void SetVertexAttribute(const std::string& name, const Eigen::VectorXd& values);
  /// Named per-face scalar attributes; `values` has `#F` entries.
  void SetFaceAttribute(const std::string& name, const Eigen::VectorXd& values);
  bool HasVertexAttribute(const std::string& name) const;
  bool HasFaceAttribute(const std::string& name) const;
  /// Throws formwork::Error if there is no attribute of that name.
  const Eigen::VectorXd& VertexAttribute(const std::string& name) const;
  const Eigen::VectorXd& FaceAttribute(const std::string& name) const;
  std::vector<std::string> VertexAttributeNames() const;
  std::vector<std::string> FaceAttributeNames() const;
  void RemoveVertexAttribute(const std::string& name) { vertex_attributes_.erase(name); }
  void RemoveFaceAttribute(const std::string& name) { face_attributes_.erase(name); }

  /// The underlying OpenMesh mesh, for algorithms that walk the half-edge structure.
  /// Editing its connectivity invalidates the attributes (their sizes are checked on use).
  const TriMesh& om() const { return mesh_; }
  TriMesh& om() { return mesh_; }

 private:
  TriMesh mesh_;
  std::map<std::string, Eigen::VectorXd> vertex_attributes_;
  std::map<std::string, Eigen::VectorXd> face_attributes_;
};

}  // namespace formwork
