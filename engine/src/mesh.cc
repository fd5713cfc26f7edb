// SPDX-License-Identifier: MIT
// formwork::Mesh: construction from arrays with validation, positions and attributes.
#include "formwork/mesh.h"

#include <cmath>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

namespace {
// OpenMesh prints rejected faces to its own error stream, and its writers chatter on its log
// stream ("[OBJWriter] : write file"); Formwork reports problems itself and keeps its output
// clean.
const bool kOpenMeshErrorsSilenced = [] {
  omerr().disable();
  omlog().disable();
  return true;
}();
}  // namespace

Mesh Mesh::FromArrays(const Positions& positions, const FaceIndices& faces,
                      const std::string& where, std::vector<int>* rejected_faces) {
  Mesh result;
  TriMesh& om = result.mesh_;
  const int num_vertices = static_cast<int>(positions.rows());
  om.reserve(num_vertices, 3 * faces.rows() / 2 + 3, faces.rows());
  for (int v = 0; v < num_vertices; ++v) {
    const Eigen::Vector3d p = positions.row(v);
    if (!p.allFinite()) {
      throw Error(where, fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", v,
                                     p.x(), p.y(), p.z()));
    }
    om.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
  }
  for (int f = 0; f < faces.rows(); ++f) {
    std::vector<TriMesh::VertexHandle> handles(3);
    for (int k = 0; k < 3; ++k) {
      const int v = faces(f, k);
      if (v < 0 || v >= num_vertices) {
        throw Error(where, fmt::format("face {} references vertex {}, but there are {} vertices",
                                       f, v, num_vertices));
      }
      handles[k] = TriMesh::VertexHandle(v);
    }
    if (handles[0] == handles[1] || handles[1] == handles[2] || handles[0] == handles[2]) {
      throw Error(where, fmt::format("face {} repeats a vertex ({} {} {})", f, faces(f, 0),
                                     faces(f, 1), faces(f, 2)));
    }
    // OpenMesh only reports a rejected face on its error stream; check the handle instead.
    if (!om.add_face(handles).is_valid()) {
      if (rejected_faces != nullptr) {
        rejected_faces->push_back(f);
        continue;
      }
      throw Error(where, fmt::format("face {} ({} {} {}) makes an edge non-manifold", f,
                                     faces(f, 0), faces(f, 1), faces(f, 2)));
    }
  }
  return result;
}

Positions Mesh::positions() const {
  Positions result(num_vertices(), 3);
  for (const auto vh : mesh_.vertices()) {
    const auto& p = mesh_.point(vh);
    result.row(vh.idx()) << p[0], p[1], p[2];
  }
  return result;
}

void Mesh::SetPositions(const Positions& positions) {
  if (positions.rows() != num_vertices()) {
    throw Error("Mesh::SetPositions", fmt::format("got {} rows for a mesh with {} vertices",
                                                  positions.rows(), num_vertices()));
  }
  if (!positions.allFinite()) {
    throw Error("Mesh::SetPositions", "positions contain a non-finite value");
  }
  for (const auto vh : mesh_.vertices()) {
    const int v = vh.idx();
    mesh_.set_point(vh, TriMesh::Point(positions(v, 0), positions(v, 1), positions(v, 2)));
  }
}

FaceIndices Mesh::faces() const {
  FaceIndices result(num_faces(), 3);
  for (const auto fh : mesh_.faces()) {
    int k = 0;
    for (const auto vh : mesh_.fv_range(fh)) result(fh.idx(), k++) = vh.idx();
  }
  return result;
}

Eigen::Vector3d Mesh::point(int vertex) const {
  const auto& p = mesh_.point(TriMesh::VertexHandle(vertex));
  return {p[0], p[1], p[2]};
}

namespace {
void CheckAttributeSize(const char* kind, const std::string& name, Eigen::Index size,
                        int expected) {
  if (size != expected) {
    throw Error(fmt::format("{} attribute '{}'", kind, name),
                fmt::format("has {} values, the mesh has {}", size, expected));
  }
}

const Eigen::VectorXd& FindAttribute(const std::map<std::string, Eigen::VectorXd>& attributes,
                                     const char* kind, const std::string& name, int expected) {
  const auto it = attributes.find(name);
  if (it == attributes.end()) {
    throw Error(fmt::format("{} attribute '{}'", kind, name), "no such attribute");
  }
  CheckAttributeSize(kind, name, it->second.size(), expected);
  return it->second;
}

std::vector<std::string> Names(const std::map<std::string, Eigen::VectorXd>& attributes) {
  std::vector<std::string> names;
  for (const auto& [name, values] : attributes) names.push_back(name);
  return names;
}
}  // namespace

void Mesh::SetVertexAttribute(const std::string& name, const Eigen::VectorXd& values) {
  CheckAttributeSize("vertex", name, values.size(), num_vertices());
  vertex_attributes_[name] = values;
}

void Mesh::SetFaceAttribute(const std::string& name, const Eigen::VectorXd& values) {
  CheckAttributeSize("face", name, values.size(), num_faces());
  face_attributes_[name] = values;
}

bool Mesh::HasVertexAttribute(const std::string& name) const {
  return vertex_attributes_.count(name) > 0;
}

bool Mesh::HasFaceAttribute(const std::string& name) const {
  return face_attributes_.count(name) > 0;
}

const Eigen::VectorXd& Mesh::VertexAttribute(const std::string& name) const {
  return FindAttribute(vertex_attributes_, "vertex", name, num_vertices());
}

const Eigen::VectorXd& Mesh::FaceAttribute(const std::string& name) const {
  return FindAttribute(face_attributes_, "face", name, num_faces());
}

std::vector<std::string> Mesh::VertexAttributeNames() const { return Names(vertex_attributes_); }
std::vector<std::string> Mesh::FaceAttributeNames() const { return Names(face_attributes_); }

}  // namespace formwork
