// SPDX-License-Identifier: MIT
// The report behind `formwork info`: size, topology, bounding box and defects of a mesh file.
#include "formwork/mesh_info.h"

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "formwork/topology.h"

namespace formwork {

MeshInfo InspectMeshFile(const std::string& path) {
  const RawMesh raw = ReadRawMesh(path);
  const MeshDefects defects = FindMeshDefects(raw.positions, raw.faces);
  MeshReadOptions lenient;
  lenient.refuse_defects = false;
  const Mesh mesh = ReadMesh(path, lenient);

  MeshInfo info;
  info.path = path;
  info.vertices = mesh.num_vertices();
  info.faces = static_cast<int>(raw.faces.rows());
  info.edges = mesh.num_edges();
  info.boundary_loops = static_cast<int>(BoundaryLoops(mesh).size());
  info.connected_components = ConnectedComponents(mesh);
  // With faces dropped the Euler characteristic no longer describes the file's surface.
  info.genus = (defects.non_manifold_faces.empty() && defects.duplicate_faces.empty())
                   ? Genus(mesh) : -1;
  info.surface_area = SurfaceArea(mesh);
  info.bounding_box = ComputeBoundingBox(mesh);
  info.zero_area_faces = static_cast<int>(defects.zero_area_faces.size());
  info.duplicate_faces = static_cast<int>(defects.duplicate_faces.size());
  info.non_manifold_edges = defects.non_manifold_edges;
  info.isolated_vertices = static_cast<int>(defects.isolated_vertices.size());

  auto face_where = [&](int f) {
    return SourceLocation(path, f < static_cast<int>(raw.face_lines.size()) ? raw.face_lines[f] : 0);
  };
  if (!defects.non_manifold_faces.empty()) {
    info.defect_messages.push_back(fmt::format(
        "{}: face {} makes an edge non-manifold ({} non-manifold edges)",
        face_where(defects.non_manifold_faces.front()), defects.non_manifold_faces.front(),
        defects.non_manifold_edges));
  }
  if (!defects.duplicate_faces.empty()) {
    info.defect_messages.push_back(fmt::format("{}: face {} duplicates an earlier face ({} duplicates)",
                                               face_where(defects.duplicate_faces.front()),
                                               defects.duplicate_faces.front(), info.duplicate_faces));
  }
  if (!defects.zero_area_faces.empty()) {
    info.defect_messages.push_back(fmt::format("{}: face {} has zero area ({} zero-area faces)",
                                               face_where(defects.zero_area_faces.front()),
                                               defects.zero_area_faces.front(), info.zero_area_faces));
  }
  if (!defects.isolated_vertices.empty()) {
    const int v = defects.isolated_vertices.front();
    info.defect_messages.push_back(fmt::format(
        "{}: vertex {} is isolated ({} isolated vertices)",
        SourceLocation(path, v < static_cast<int>(raw.vertex_lines.size()) ? raw.vertex_lines[v] : 0),
        v, info.isolated_vertices));
  }
  return info;
}

nlohmann::json MeshInfo::ToJson() const {
  nlohmann::json json;
  json["path"] = path;
  json["vertices"] = vertices;
  json["faces"] = faces;
  json["edges"] = edges;
  json["genus"] = genus >= 0 ? nlohmann::json(genus) : nlohmann::json(nullptr);
  json["boundary_loops"] = boundary_loops;
  json["connected_components"] = connected_components;
  json["surface_area"] = surface_area;
  json["bounding_box"] = {{"min", {bounding_box.min.x(), bounding_box.min.y(), bounding_box.min.z()}},
                          {"max", {bounding_box.max.x(), bounding_box.max.y(), bounding_box.max.z()}}};
  json["zero_area_faces"] = zero_area_faces;
  json["duplicate_faces"] = duplicate_faces;
  json["non_manifold_edges"] = non_manifold_edges;
  json["isolated_vertices"] = isolated_vertices;
  json["defects"] = defect_messages;
  return json;
}

std::string MeshInfo::ToText() const {
  const Eigen::Vector3d size = bounding_box.diagonal();
  std::string text;
  text += fmt::format("{:<22}{}\n", "file", path);
  text += fmt::format("{:<22}{}\n", "vertices", vertices);
  text += fmt::format("{:<22}{}\n", "faces", faces);
  text += fmt::format("{:<22}{}\n", "edges", edges);
  text += fmt::format("{:<22}{}\n", "genus", genus >= 0 ? std::to_string(genus) : "undefined");
  text += fmt::format("{:<22}{}\n", "boundary loops", boundary_loops);
  text += fmt::format("{:<22}{}\n", "components", connected_components);
  text += fmt::format("{:<22}{:.6g}\n", "surface area", surface_area);
  text += fmt::format("{:<22}[{:.6g}, {:.6g}, {:.6g}] to [{:.6g}, {:.6g}, {:.6g}] (size {:.6g} x {:.6g} x {:.6g})\n",
                      "bounding box", bounding_box.min.x(), bounding_box.min.y(), bounding_box.min.z(),
                      bounding_box.max.x(), bounding_box.max.y(), bounding_box.max.z(), size.x(),
                      size.y(), size.z());
  text += fmt::format("{:<22}{}\n", "zero-area faces", zero_area_faces);
  text += fmt::format("{:<22}{}\n", "duplicate faces", duplicate_faces);
  text += fmt::format("{:<22}{}\n", "non-manifold edges", non_manifold_edges);
  text += fmt::format("{:<22}{}\n", "isolated vertices", isolated_vertices);
  return text;
}

}  // namespace formwork
