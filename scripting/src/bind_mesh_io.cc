// SPDX-License-Identifier: MIT
// Mesh files (read_mesh, write_mesh, read_raw_mesh), defect detection on raw arrays
// (find_mesh_defects) and the `formwork info` report (inspect).
#include <filesystem>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "formwork/error.h"
#include "formwork/mesh_defects.h"
#include "formwork/mesh_info.h"
#include "formwork/mesh_io.h"

namespace formwork::python {
namespace {

// Paths arrive as std::filesystem::path so str and os.PathLike (pathlib) both work.
std::string PathString(const std::filesystem::path& path) { return path.string(); }

py::dict DefectsDict(const MeshDefects& defects) {
  py::dict result;
  result["zero_area_faces"] = defects.zero_area_faces;
  result["duplicate_faces"] = defects.duplicate_faces;
  result["non_manifold_faces"] = defects.non_manifold_faces;
  result["non_manifold_edges"] = defects.non_manifold_edges;
  result["isolated_vertices"] = defects.isolated_vertices;
  result["any"] = defects.any();
  return result;
}

constexpr const char* kDefectsDoc = R"doc(
Returns a dict of the defects that keep a triangle list from being a clean manifold mesh:
    zero_area_faces: list of face indices with area <= 1e-14 * (bbox diagonal)^2
    duplicate_faces: list of faces with the same vertex set as an earlier face
    non_manifold_faces: list of faces that add a third face to an edge, or a second face
        with the same edge orientation
    non_manifold_edges: int, edges with more than two faces or inconsistent orientation
    isolated_vertices: list of vertices no face uses
    any: bool, True if any of the above is non-empty
)doc";

}  // namespace

void BindMeshIo(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::filesystem::path& path, bool refuse_defects) {
        MeshReadOptions options;
        options.refuse_defects = refuse_defects;
        return ReadMesh(PathString(path), options);
      },
      py::arg("path"), py::arg("refuse_defects") = true, R"doc(
Reads a mesh from an OFF, OBJ, PLY (ASCII or binary) or STL (ASCII or binary) file; the format
follows the extension. Polygons are fan-triangulated; STL triangle soups are merged by exact
position. Vertex and face order follow the file.

Args:
    path: str or os.PathLike.
    refuse_defects: if True (default), refuse meshes with zero-area faces, duplicate faces,
        non-manifold edges or isolated vertices. If False, zero-area faces and isolated
        vertices are kept, and duplicate faces and faces that would make an edge non-manifold
        are dropped.

Raises:
    formwork.Error: "file:line: problem" if the file is missing, empty, truncated, not of its
        extension's format, has non-finite coordinates, out-of-range face indices, or (with
        refuse_defects) one of the defects above.
)doc");

  m.def(
      "write_mesh",
      [](const Mesh& mesh, const std::filesystem::path& path, bool binary, bool overwrite,
         bool write_attributes) {
        MeshWriteOptions options;
        options.binary = binary;
        options.allow_overwrite = overwrite;
        options.write_attributes = write_attributes;
        WriteMesh(mesh, PathString(path), options);
      },
      py::arg("mesh"), py::arg("path"), py::arg("binary") = false, py::arg("overwrite") = false,
      py::arg("write_attributes") = true, R"doc(
Writes a mesh; the format (.off .obj .ply .stl) follows the extension. The file is written
next to `path` under a temporary name and then renamed, so a failed write never leaves a
partial file. OFF, OBJ and PLY keep every coordinate exactly (read_mesh returns the same
doubles); STL stores float32.

Args:
    mesh: the formwork.Mesh to write.
    path: str or os.PathLike.
    binary: binary PLY/STL (ignored for OFF and OBJ).
    overwrite: replace an existing file; if False (default) an existing file is an error.
    write_attributes: PLY only: write the per-vertex and per-face scalar attributes.

Raises:
    formwork.Error: if `path` exists and overwrite is False, the extension is unknown, or the
        write fails.
)doc");

  m.def(
      "read_raw_mesh",
      [](const std::filesystem::path& path) {
        RawMesh raw = ReadRawMesh(PathString(path));
        py::dict result;
        result["path"] = Utf8(raw.path);
        result["vertices"] = py::cast(std::move(raw.positions));
        result["faces"] = py::cast(std::move(raw.faces));
        result["vertex_lines"] = raw.vertex_lines;
        result["face_lines"] = raw.face_lines;
        return result;
      },
      py::arg("path"), R"doc(
Reads the elements of a mesh file as they are, before any manifold check (see read_mesh for
the formats). Returns a dict:
    path: the file
    vertices: #V x 3 float64 positions
    faces: #F x 3 int32 triangles (polygons fan-triangulated)
    vertex_lines, face_lines: lists (#V, #F) of the source line of each element, 0 where the
        format is binary

Raises:
    formwork.Error: if the file is missing, empty, truncated, not of its extension's format,
        has non-finite coordinates or out-of-range face indices.
)doc");

  m.def(
      "find_mesh_defects",
      [](const Mesh& mesh) { return DefectsDict(FindMeshDefects(mesh.positions(), mesh.faces())); },
      py::arg("mesh"), kDefectsDoc);
  m.def(
      "find_mesh_defects",
      [](const py::handle& vertices, const py::handle& faces) {
        Positions positions = PositionsFromArray(vertices, "vertices");
        FaceIndices indices = FaceIndicesFromArray(faces, "faces");
        // FindMeshDefects requires indices in range; check here so raw arrays cannot read out
        // of bounds.
        for (Eigen::Index f = 0; f < indices.rows(); ++f) {
          for (int k = 0; k < 3; ++k) {
            if (indices(f, k) < 0 || indices(f, k) >= positions.rows()) {
              throw Error("faces", "face " + std::to_string(f) + " references vertex " +
                                       std::to_string(indices(f, k)) + ", but there are " +
                                       std::to_string(positions.rows()) + " vertices");
            }
          }
        }
        return DefectsDict(FindMeshDefects(positions, indices));
      },
      py::arg("vertices"), py::arg("faces"),
      "Same for raw arrays: vertices #V x 3, faces #F x 3 with indices in range (such as\n"
      "read_raw_mesh returns); raises formwork.Error for an index out of range.");

  m.def(
      "inspect",
      [](const std::filesystem::path& path) {
        // Through JSON so the dict is exactly what `formwork info --json` prints.
        return JsonToPython(InspectMeshFile(PathString(path)).ToJson());
      },
      py::arg("path"), R"doc(
Reads a mesh file and reports on it, as `formwork info --json` does: a dict with the keys of
MeshInfo::ToJson() (path, vertices, faces, edges, genus (None if undefined), boundary_loops,
connected_components, surface_area, bounding_box {min, max}, the defect counts
zero_area_faces, duplicate_faces, non_manifold_edges, isolated_vertices, and defects: one
"file:line: problem" line per kind of defect found).
Defects are counted, not refused.

Raises:
    formwork.Error: only if the file cannot be read at all (see read_raw_mesh).
)doc");
}

}  // namespace formwork::python
