// SPDX-License-Identifier: MIT
// Double-precision OFF, OBJ and PLY writers (see mesh_file_writer.h for why not OpenMesh's).
#include "mesh_file_writer.h"

#include <cstdint>
#include <cstring>
#include <iterator>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace formwork::internal {

namespace {

// fmt's "{}" prints a double as the shortest decimal that parses back to the same value, so
// text files keep every bit without 17-digit noise.
void AppendPoint(fmt::memory_buffer& buffer, const char* prefix, const Eigen::Vector3d& p) {
  fmt::format_to(std::back_inserter(buffer), "{}{} {} {}", prefix, p.x(), p.y(), p.z());
}

void Flush(std::ostream& out, fmt::memory_buffer& buffer) {
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  buffer.clear();
}

bool HostIsLittleEndian() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

// Appends the bytes of `value` in little-endian order, as the header declares.
template <typename T>
void AppendLittleEndian(std::string& bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (!HostIsLittleEndian()) {
    for (size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(raw[k], raw[sizeof(T) - 1 - k]);
  }
  bytes.append(raw, sizeof(T));
}

}  // namespace

void WriteOffFile(std::ostream& out, const Mesh& mesh) {
  const Positions x = mesh.positions();
  const FaceIndices f = mesh.faces();
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "OFF\n{} {} 0\n", x.rows(), f.rows());
  for (Eigen::Index v = 0; v < x.rows(); ++v) {
    AppendPoint(buffer, "", x.row(v).transpose());
    buffer.push_back('\n');
  }
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    fmt::format_to(std::back_inserter(buffer), "3 {} {} {}\n", f(t, 0), f(t, 1), f(t, 2));
  }
  Flush(out, buffer);
}

void WriteObjFile(std::ostream& out, const Mesh& mesh) {
  const Positions x = mesh.positions();
  const FaceIndices f = mesh.faces();
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "# {} vertices, {} faces\n", x.rows(), f.rows());
  for (Eigen::Index v = 0; v < x.rows(); ++v) {
    AppendPoint(buffer, "v ", x.row(v).transpose());
    buffer.push_back('\n');
  }
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    fmt::format_to(std::back_inserter(buffer), "f {} {} {}\n", f(t, 0) + 1, f(t, 1) + 1, f(t, 2) + 1);
  }
  Flush(out, buffer);
}

void WritePlyFile(std::ostream& out, const Mesh& mesh, bool binary, bool attributes) {
  const Positions x = mesh.positions();
  const FaceIndices f = mesh.faces();
  std::vector<const Eigen::VectorXd*> vertex_values, face_values;
  std::string header = fmt::format("ply\nformat {} 1.0\nelement vertex {}\n",
                                   binary ? "binary_little_endian" : "ascii", x.rows());
  header += "property double x\nproperty double y\nproperty double z\n";
  if (attributes) {
    for (const std::string& name : mesh.VertexAttributeNames()) {
      header += fmt::format("property double {}\n", name);
      vertex_values.push_back(&mesh.VertexAttribute(name));
    }
  }
  header += fmt::format("element face {}\nproperty list uchar int vertex_indices\n", f.rows());
  if (attributes) {
    for (const std::string& name : mesh.FaceAttributeNames()) {
      header += fmt::format("property double {}\n", name);
      face_values.push_back(&mesh.FaceAttribute(name));
    }
  }
  header += "end_header\n";
  out.write(header.data(), static_cast<std::streamsize>(header.size()));

  if (binary) {
    std::string bytes;
    bytes.reserve(static_cast<size_t>(x.rows()) * 8 * (3 + vertex_values.size()) +
                  static_cast<size_t>(f.rows()) * (13 + 8 * face_values.size()));
    for (Eigen::Index v = 0; v < x.rows(); ++v) {
      for (int c = 0; c < 3; ++c) AppendLittleEndian(bytes, x(v, c));
      for (const Eigen::VectorXd* values : vertex_values) AppendLittleEndian(bytes, (*values)[v]);
    }
    for (Eigen::Index t = 0; t < f.rows(); ++t) {
      AppendLittleEndian(bytes, static_cast<std::uint8_t>(3));
      for (int c = 0; c < 3; ++c) AppendLittleEndian(bytes, static_cast<std::int32_t>(f(t, c)));
      for (const Eigen::VectorXd* values : face_values) AppendLittleEndian(bytes, (*values)[t]);
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return;
  }
  fmt::memory_buffer buffer;
  for (Eigen::Index v = 0; v < x.rows(); ++v) {
    AppendPoint(buffer, "", x.row(v).transpose());
    for (const Eigen::VectorXd* values : vertex_values) fmt::format_to(std::back_inserter(buffer), " {}", (*values)[v]);
    buffer.push_back('\n');
  }
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    fmt::format_to(std::back_inserter(buffer), "3 {} {} {}", f(t, 0), f(t, 1), f(t, 2));
    for (const Eigen::VectorXd* values : face_values) fmt::format_to(std::back_inserter(buffer), " {}", (*values)[t]);
    buffer.push_back('\n');
  }
  Flush(out, buffer);
}

}  // namespace formwork::internal
