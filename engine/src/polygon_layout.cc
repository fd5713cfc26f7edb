// SPDX-License-Identifier: MIT
// Reading the panel layout of paneling (thesis chapter 4): a polygon mesh whose faces are the
// segments, kept as polygons. OpenMesh parses; mesh_file_scanner checks lines, coordinates and
// index ranges first, and the face count the reader delivered is compared with the scan
// because OpenMesh's readers drop faces without saying so.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "formwork/paneling_design.h"
#include "mesh_file_scanner.h"

namespace formwork {

namespace fs = std::filesystem;

namespace {

using LayoutPolyMesh = OpenMesh::PolyMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;

// Records every vertex and polygon as the reader delivers them (as mesh_io.cc's importer does
// for triangle meshes): the scratch PolyMesh refuses faces that would make an edge complex or
// repeat a vertex, while a layout must be reported as it is in the file.
class PolygonRecorder : public OpenMesh::IO::ImporterT<LayoutPolyMesh> {
 public:
  explicit PolygonRecorder(LayoutPolyMesh& scratch) : ImporterT<LayoutPolyMesh>(scratch) {}

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    return Record(ImporterT<LayoutPolyMesh>::add_vertex(p), Eigen::Vector3d(p[0], p[1], p[2]));
  }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
    return Record(ImporterT<LayoutPolyMesh>::add_vertex(p), Eigen::Vector3d(p[0], p[1], p[2]));
  }
  // The PLY reader adds a vertex first and sets its point afterwards.
  OpenMesh::VertexHandle add_vertex() override {
    return Record(ImporterT<LayoutPolyMesh>::add_vertex(), Eigen::Vector3d::Zero());
  }
  void set_point(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f& p) override {
    const int index = RawIndex(vh);
    if (index >= 0) points_[index] = Eigen::Vector3d(p[0], p[1], p[2]);
    ImporterT<LayoutPolyMesh>::set_point(vh, p);
  }
  OpenMesh::FaceHandle add_face(const OpenMesh::IO::BaseImporter::VHandles& indices) override {
    std::vector<int> polygon;
    for (const auto& vh : indices) {
      const int raw = RawIndex(vh);
      polygon.push_back(raw >= 0 ? raw : std::max<int>(vh.idx(), static_cast<int>(points_.size())));
    }
    polygons_.push_back(std::move(polygon));
    return ImporterT<LayoutPolyMesh>::add_face(indices);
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
  int RawIndex(OpenMesh::VertexHandle vh) const {
    return vh.idx() >= 0 && vh.idx() < static_cast<int>(raw_of_scratch_.size())
               ? raw_of_scratch_[vh.idx()] : -1;
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<std::vector<int>> polygons_;
  std::vector<int> raw_of_scratch_;
};

std::string ReadLayoutFile(const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) throw Error(path, "no such file");
  if (fs::is_directory(path, error)) throw Error(path, "is a directory, not a layout mesh file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path, "cannot open the file for reading");
  std::ostringstream contents;
  contents << stream.rdbuf();
  return contents.str();
}

// The raw text of each 1-based line of `contents`, '#' comments removed (line 0 is empty).
std::vector<std::string> NumberedLines(const std::string& contents) {
  std::vector<std::string> lines(1);
  size_t begin = 0;
  while (begin <= contents.size()) {
    size_t end = contents.find('\n', begin);
    if (end == std::string::npos) end = contents.size();
    std::string line = contents.substr(begin, end - begin);
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    lines.push_back(std::move(line));
    begin = end + 1;
  }
  return lines;
}

// The vertex loops exactly as a text OBJ or OFF file lists them, from the face lines the
// scanner found (indices already range-checked there). OpenMesh's OBJ reader removes repeated
// vertices from a loop and then drops loops left with fewer than 3, so "f 1 2 1" would vanish
// and "f 1 2 2 3" become a triangle; the file's own loops let such faces be reported. Empty
// for formats whose loops are not scanned here (PLY, binary OFF): the reader's loops are used.
std::vector<std::vector<int>> FileLoops(const std::string& contents, MeshFormat format,
                                        const internal::ScannedElements& scanned) {
  std::vector<std::vector<int>> loops;
  if (scanned.binary || (format != MeshFormat::kObj && format != MeshFormat::kOff)) return loops;
  const std::vector<std::string> lines = NumberedLines(contents);
  for (const int line : scanned.polygon_lines) {
    if (line <= 0 || line >= static_cast<int>(lines.size())) return {};
    std::istringstream stream(lines[line]);
    std::vector<std::string> tokens;
    for (std::string token; stream >> token;) tokens.push_back(token);
    std::vector<int> loop;
    try {
      if (format == MeshFormat::kObj) {
        if (tokens.empty() || tokens[0] != "f") return {};
        // Negative indices count back from the last vertex defined before this line.
        const long before = std::upper_bound(scanned.vertex_lines.begin(), scanned.vertex_lines.end(), line) -
                            scanned.vertex_lines.begin();
        for (size_t k = 1; k < tokens.size(); ++k) {
          const long index = std::stol(tokens[k].substr(0, tokens[k].find('/')));
          loop.push_back(static_cast<int>(index > 0 ? index - 1 : before + index));
        }
      } else {
        if (tokens.empty()) return {};
        const int count = std::stoi(tokens[0]);
        if (count < 0 || static_cast<size_t>(count) + 1 > tokens.size()) return {};
        for (int k = 1; k <= count; ++k) loop.push_back(std::stoi(tokens[k]));
      }
    } catch (const std::exception&) {
      return {};  // not what the scanner accepted: fall back to the reader's loops
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace

PolygonLayout ReadPolygonLayout(const std::string& path) {
  const MeshFormat format = MeshFormatFromPath(path);
  if (format == MeshFormat::kStl) {
    throw Error(path, "a panel layout must be a polygon mesh (.obj, .off or .ply), not STL triangles");
  }
  const std::string contents = ReadLayoutFile(path);
  // Throws "path:line: problem" for non-finite coordinates, out-of-range indices, faces with
  // fewer than 3 listed vertices and truncated files.
  const internal::ScannedElements scanned = internal::ScanMeshFile(path, contents, format);

  LayoutPolyMesh scratch;
  PolygonRecorder recorder(scratch);
  OpenMesh::IO::Options options;
  bool parsed = false;
  if (format == MeshFormat::kOff && !scanned.binary) {
    // OpenMesh's OFF reader stops at '#' comment lines, which the OFF format allows.
    std::istringstream stream(internal::StripHashComments(contents));
    parsed = OpenMesh::IO::IOManager().read(stream, "off", recorder, options);
  } else {
    parsed = OpenMesh::IO::IOManager().read(path, recorder, options);
  }
  if (!parsed) throw Error(path, "the mesh reader could not parse the file");

  const auto& points = recorder.points();
  if (points.empty()) throw Error(path, "not a mesh: the file has no vertices");
  if (scanned.num_vertices >= 0 && static_cast<int>(points.size()) != scanned.num_vertices) {
    throw Error(path, fmt::format("the reader found {} vertices where the file declares {}",
                                  points.size(), scanned.num_vertices));
  }
  const std::vector<std::vector<int>> file_loops = FileLoops(contents, format, scanned);
  const bool use_file_loops = !file_loops.empty() && file_loops.size() == scanned.polygon_lines.size();
  const std::vector<std::vector<int>>& polygons = use_file_loops ? file_loops : recorder.polygons();
  if (polygons.empty()) throw Error(path, "the layout has no faces (a layout needs at least one segment)");

  PolygonLayout layout;
  layout.path = path;
  // The scanner's double-precision coordinates where it has them (text formats): OpenMesh's
  // readers parse single precision, and layout vertices must lie on the reference to 1e-6 m.
  const bool have_doubles = scanned.vertex_positions.size() == points.size();
  layout.positions.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) {
    const Eigen::Vector3d& p = have_doubles ? scanned.vertex_positions[v] : points[v];
    if (!p.allFinite()) {
      const int line = v < scanned.vertex_lines.size() ? scanned.vertex_lines[v] : 0;
      throw Error(SourceLocation(path, line), fmt::format("vertex {} has a non-finite coordinate", v));
    }
    layout.positions.row(static_cast<Eigen::Index>(v)) = p.transpose();
  }

  const bool lines_known = scanned.polygon_lines.size() == polygons.size();
  layout.faces.reserve(polygons.size());
  for (size_t f = 0; f < polygons.size(); ++f) {
    const auto& polygon = polygons[f];
    const int line = lines_known ? scanned.polygon_lines[f] : 0;
    for (int index : polygon) {
      if (index < 0 || index >= static_cast<int>(points.size())) {
        throw Error(SourceLocation(path, line),
                    fmt::format("face {} references vertex {}, but the file has {} vertices", f,
                                index, points.size()));
      }
    }
    const std::set<int> distinct(polygon.begin(), polygon.end());
    if (distinct.size() < 3) {
      throw Error(SourceLocation(path, line),
                  fmt::format("face {} has {} distinct vertices, a segment needs at least 3", f,
                              distinct.size()));
    }
    if (distinct.size() != polygon.size()) {
      throw Error(SourceLocation(path, line),
                  fmt::format("face {} repeats a vertex ({} corners, {} distinct)", f,
                              polygon.size(), distinct.size()));
    }
    layout.faces.push_back(polygon);
    layout.face_lines.push_back(line);
  }
  // Every loop is valid, so a reader that delivered fewer faces than the file lists dropped
  // some for a reason of its own: refuse rather than work on part of the layout.
  const size_t delivered = recorder.polygons().size();
  if (scanned.num_polygons >= 0 && delivered != static_cast<size_t>(scanned.num_polygons)) {
    throw Error(path, fmt::format("the mesh reader delivered {} faces where the file lists {}",
                                  delivered, scanned.num_polygons));
  }
  return layout;
}

}  // namespace formwork
