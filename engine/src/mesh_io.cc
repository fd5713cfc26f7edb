// SPDX-License-Identifier: MIT
// Mesh reading (OpenMesh parses; Formwork checks and locates) and atomic mesh writing.
#include "formwork/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <fmt/format.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"
#include "mesh_file_scanner.h"
#include "mesh_file_writer.h"

namespace formwork {

namespace fs = std::filesystem;

namespace {

using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<OpenMeshTraits>;

// Records every vertex and polygon exactly as the reader delivers them. The scratch PolyMesh
// the base class fills is discarded: for a non-manifold face it adds duplicate vertices, while
// Formwork wants to see (and report) such faces. So reader handles (scratch indices) are mapped
// to file order.
class RecordingImporter : public OpenMesh::IO::ImporterT<PolyMesh> {
 public:
  explicit RecordingImporter(PolyMesh& scratch) : ImporterT<PolyMesh>(scratch) {}

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    return Record(ImporterT<PolyMesh>::add_vertex(p), Eigen::Vector3d(p[0], p[1], p[2]));
  }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
    return Record(ImporterT<PolyMesh>::add_vertex(p), Eigen::Vector3d(p[0], p[1], p[2]));
  }
  // The PLY reader adds a vertex first and sets its point afterwards.
  OpenMesh::VertexHandle add_vertex() override {
    return Record(ImporterT<PolyMesh>::add_vertex(), Eigen::Vector3d::Zero());
  }
  void set_point(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f& p) override {
    const int index = RawIndex(vh);
    if (index >= 0) points_[index] = Eigen::Vector3d(p[0], p[1], p[2]);
    ImporterT<PolyMesh>::set_point(vh, p);
  }
  OpenMesh::FaceHandle add_face(const OpenMesh::IO::BaseImporter::VHandles& indices) override {
    std::vector<int> polygon;
    for (const auto& vh : indices) {
      // A handle the reader made up itself is an index beyond the file's vertices: keep it
      // out of range so the range check below reports it.
      const int raw = RawIndex(vh);
      polygon.push_back(raw >= 0 ? raw : std::max<int>(vh.idx(), static_cast<int>(points_.size())));
    }
    polygons_.push_back(std::move(polygon));
    return ImporterT<PolyMesh>::add_face(indices);
  }

  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<std::vector<int>>& polygons() const { return polygons_; }

 private:
  OpenMesh::VertexHandle Record(OpenMesh::VertexHandle vh, const Eigen::Vector3d& p) {
    if (vh.idx() >= static_cast<int>(raw_of_scratch_.size())) raw_of_scratch_.resize(vh.idx() + 1, -1);
    raw_of_scratch_[vh.idx()] = static_cast<int>(points_.size());
    points_.push_back(p);
    return vh;
  }
  // -1 for handles the reader never got from add_vertex (out of range in the file).
  int RawIndex(OpenMesh::VertexHandle vh) const {
    return vh.idx() >= 0 && vh.idx() < static_cast<int>(raw_of_scratch_.size())
               ? raw_of_scratch_[vh.idx()] : -1;
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<std::vector<int>> polygons_;
  std::vector<int> raw_of_scratch_;
};

std::string ReadWholeFile(const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) throw Error(path, "no such file");
  if (fs::is_directory(path, error)) throw Error(path, "is a directory, not a mesh file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path, "cannot open the file for reading");
  std::ostringstream contents;
  contents << stream.rdbuf();
  return contents.str();
}

std::string Lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

int LineOf(const std::vector<int>& lines, int index) {
  return index >= 0 && index < static_cast<int>(lines.size()) ? lines[index] : 0;
}

std::string DescribeFace(const RawMesh& raw, int f) {
  return fmt::format("face {} ({} {} {})", f, raw.faces(f, 0), raw.faces(f, 1), raw.faces(f, 2));
}

}  // namespace

MeshFormat MeshFormatFromPath(const std::string& path) {
  const std::string extension = Lowercase(fs::path(path).extension().string());
  if (extension == ".off") return MeshFormat::kOff;
  if (extension == ".obj") return MeshFormat::kObj;
  if (extension == ".ply") return MeshFormat::kPly;
  if (extension == ".stl") return MeshFormat::kStl;
  throw Error(path, fmt::format("unsupported file extension '{}' (expected .off, .obj, .ply or .stl)",
                                extension.empty() ? "(none)" : extension));
}

RawMesh ReadRawMesh(const std::string& path) {
  const MeshFormat format = MeshFormatFromPath(path);
  const std::string contents = ReadWholeFile(path);
  const internal::ScannedElements scanned = internal::ScanMeshFile(path, contents, format);

  PolyMesh scratch;
  RecordingImporter importer(scratch);
  OpenMesh::IO::Options options;
  bool parsed = false;
  if (format == MeshFormat::kOff && !scanned.binary) {
    // OpenMesh's OFF reader stops at '#' comment lines, which the OFF format allows (CGAL's
    // data has them): hand it the text without comments.
    std::istringstream stream(internal::StripHashComments(contents));
    parsed = OpenMesh::IO::IOManager().read(stream, "off", importer, options);
  } else {
    parsed = OpenMesh::IO::IOManager().read(path, importer, options);
  }
  if (!parsed) throw Error(path, "the mesh reader could not parse the file");

  RawMesh raw;
  raw.path = path;
  const auto& points = importer.points();
  const auto& polygons = importer.polygons();
  if (points.empty()) throw Error(path, "not a mesh: the file has no vertices");
  if (scanned.num_vertices >= 0 && format != MeshFormat::kStl &&
      static_cast<int>(points.size()) != scanned.num_vertices) {
    throw Error(path, fmt::format("the reader found {} vertices where the file declares {}",
                                  points.size(), scanned.num_vertices));
  }
  // Prefer the scanner's double-precision coordinates; they are the same vertices in order.
  const bool have_doubles = scanned.vertex_positions.size() == points.size();
  raw.positions.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) {
    const Eigen::Vector3d& p = have_doubles ? scanned.vertex_positions[v] : points[v];
    if (!p.allFinite()) {
      throw Error(path, fmt::format("vertex {} has a non-finite coordinate", v));
    }
    raw.positions.row(static_cast<Eigen::Index>(v)) = p.transpose();
  }
  raw.vertex_lines = scanned.vertex_lines;
  raw.vertex_lines.resize(points.size(), 0);

  // Lines are known per polygon of the file; STL readers may skip triangles, so only trust
  // the mapping when the counts agree.
  const bool polygon_lines_valid = scanned.polygon_lines.size() == polygons.size();
  std::vector<Eigen::Vector3i> triangles;
  for (size_t p = 0; p < polygons.size(); ++p) {
    const auto& polygon = polygons[p];
    const int line = polygon_lines_valid ? scanned.polygon_lines[p] : 0;
    for (int index : polygon) {
      if (index < 0 || index >= static_cast<int>(points.size())) {
        throw Error(SourceLocation(path, line),
                    fmt::format("face {} references vertex {}, but the file has {} vertices", p,
                                index, points.size()));
      }
    }
    // Fan triangulation: exact for the planar convex polygons mesh files hold.
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
      raw.face_lines.push_back(line);
    }
  }
  raw.faces.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f) {
    raw.faces.row(static_cast<Eigen::Index>(f)) = triangles[f].transpose();
  }
  return raw;
}

Mesh ReadMesh(const std::string& path, const MeshReadOptions& options) {
  const RawMesh raw = ReadRawMesh(path);
  const MeshDefects defects = FindMeshDefects(raw.positions, raw.faces);
  if (options.refuse_defects && defects.any()) {
    auto at_face = [&](int f) { return SourceLocation(path, LineOf(raw.face_lines, f)); };
    if (!defects.non_manifold_faces.empty()) {
      const int f = defects.non_manifold_faces.front();
      throw Error(at_face(f), fmt::format("{} makes an edge non-manifold ({} such edges in all)",
                                          DescribeFace(raw, f), defects.non_manifold_edges));
    }
    if (!defects.duplicate_faces.empty()) {
      const int f = defects.duplicate_faces.front();
      throw Error(at_face(f), fmt::format("{} duplicates an earlier face ({} duplicates in all)",
                                          DescribeFace(raw, f), defects.duplicate_faces.size()));
    }
    if (!defects.zero_area_faces.empty()) {
      const int f = defects.zero_area_faces.front();
      throw Error(at_face(f), fmt::format("{} has zero area ({} such faces in all)",
                                          DescribeFace(raw, f), defects.zero_area_faces.size()));
    }
    const int v = defects.isolated_vertices.front();
    throw Error(SourceLocation(path, LineOf(raw.vertex_lines, v)),
                fmt::format("vertex {} is isolated: no face uses it ({} such vertices in all)", v,
                            defects.isolated_vertices.size()));
  }
  // Lenient: keep what a manifold mesh can hold.
  std::vector<bool> drop(raw.faces.rows(), false);
  for (int f : defects.duplicate_faces) drop[f] = true;
  for (int f : defects.non_manifold_faces) drop[f] = true;
  for (int f : defects.zero_area_faces) {
    const auto row = raw.faces.row(f);
    if (row[0] == row[1] || row[1] == row[2] || row[0] == row[2]) drop[f] = true;
  }
  FaceIndices kept(std::count(drop.begin(), drop.end(), false), 3);
  for (Eigen::Index f = 0, k = 0; f < raw.faces.rows(); ++f) {
    if (!drop[f]) kept.row(k++) = raw.faces.row(f);
  }
  std::vector<int> rejected;  // non-manifold vertices OpenMesh cannot represent
  return Mesh::FromArrays(raw.positions, kept, path, &rejected);
}

void WriteMesh(const Mesh& mesh, const std::string& path, const MeshWriteOptions& options) {
  const MeshFormat format = MeshFormatFromPath(path);
  std::error_code error;
  if (fs::exists(path, error) && !options.allow_overwrite) {
    throw Error(path, "the file exists; refusing to overwrite it (allow overwriting to replace it)");
  }
  if (format == MeshFormat::kStl) {
    // STL holds float32 by specification (binary) and OpenMesh reads ASCII STL as float32
    // too, so OpenMesh's writer loses nothing a reader could keep. The temporary keeps the
    // extension (WriteFileAtomically's naming): OpenMesh picks the writer by it.
    OpenMesh::IO::Options write_options;
    if (options.binary) write_options += OpenMesh::IO::Options::Binary;
    WriteFileAtomically(path, [&](const std::string& temporary) {
      if (!OpenMesh::IO::write_mesh(mesh.om(), temporary, write_options, 9)) {
        throw Error(path, "writing the mesh failed");
      }
    });
    return;
  }
  // OFF, OBJ and PLY in double precision (mesh_file_writer.h): OpenMesh's writers would round
  // every coordinate to float32.
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw Error(path, "cannot open a temporary file next to it for writing");
    switch (format) {
      case MeshFormat::kOff: internal::WriteOffFile(out, mesh); break;
      case MeshFormat::kObj: internal::WriteObjFile(out, mesh); break;
      case MeshFormat::kPly:
        internal::WritePlyFile(out, mesh, options.binary, options.write_attributes);
        break;
      case MeshFormat::kStl: break;  // handled above
    }
    out.close();
    if (!out) throw Error(path, "writing the mesh failed (disk full or the folder not writable?)");
  });
}

}  // namespace formwork
