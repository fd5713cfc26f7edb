// SPDX-License-Identifier: MIT
// Line-level checks of OFF, OBJ, PLY and STL files (see mesh_file_scanner.h for why).
#include "mesh_file_scanner.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork::internal {

namespace {

// A text file split into lines with their 1-based numbers, comments and blank lines skipped.
struct TextLines {
  std::vector<std::string> text;
  std::vector<int> number;
};

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream stream(line);
  std::vector<std::string> tokens;
  std::string token;
  while (stream >> token) tokens.push_back(token);
  return tokens;
}

// Refuses bytes that cannot appear in a text mesh file (NUL and most control characters).
void RequireText(const std::string& path, const std::string& contents, const char* format) {
  int line = 1;
  for (unsigned char c : contents) {
    if (c == '\n') ++line;
    if (c == 0 || (c < 32 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v')) {
      throw Error(SourceLocation(path, line),
                  fmt::format("not a text {} file (binary byte 0x{:02x})", format, c));
    }
  }
}

TextLines SplitLines(const std::string& contents, bool strip_hash_comments) {
  TextLines lines;
  int number = 0;
  size_t begin = 0;
  while (begin <= contents.size()) {
    size_t end = contents.find('\n', begin);
    if (end == std::string::npos) end = contents.size();
    ++number;
    std::string line = contents.substr(begin, end - begin);
    if (strip_hash_comments) {
      const size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
    }
    if (line.find_first_not_of(" \t\r\f\v") != std::string::npos) {
      lines.text.push_back(line);
      lines.number.push_back(number);
    }
    if (end == contents.size()) break;
    begin = end + 1;
  }
  return lines;
}

// Parses a whole token as a number; `what` names it in the error.
double ParseNumber(const std::string& token, const std::string& where, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0') {
    throw Error(where, fmt::format("{} is not a number: '{}'", what, token));
  }
  if (!std::isfinite(value)) {
    throw Error(where, fmt::format("{} is not finite: '{}'", what, token));
  }
  return value;
}

long ParseInteger(const std::string& token, const std::string& where, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(token.c_str(), &end, 10);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE) {
    throw Error(where, fmt::format("{} is not an integer: '{}'", what, token));
  }
  return value;
}

Eigen::Vector3d CheckCoordinates(const std::vector<std::string>& tokens, size_t first,
                                 const std::string& where, int vertex) {
  if (tokens.size() < first + 3) {
    throw Error(where, fmt::format("vertex {} has {} coordinates, expected 3", vertex,
                                   tokens.size() > first ? tokens.size() - first : 0));
  }
  static const char* kAxes[] = {"x", "y", "z"};
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    p[k] = ParseNumber(tokens[first + k], where,
                       fmt::format("vertex {} {} coordinate", vertex, kAxes[k]));
  }
  return p;
}

// `first_index` is how the format counts: 0 for OFF and PLY, 1 for OBJ.
void CheckIndex(long index, long num_vertices, const std::string& where, int polygon,
                int first_index = 0) {
  if (index < 0 || index >= num_vertices) {
    throw Error(where, fmt::format("face {} references vertex {}, but the file has {} vertices "
                                   "(indices {} to {})",
                                   polygon, index + first_index, num_vertices, first_index,
                                   num_vertices - 1 + first_index));
  }
}

// The start of a line for an error message, or "(binary data)" if it is not printable text.
std::string Excerpt(const std::string& line) {
  const std::string out = line.substr(0, 40);
  for (char c : out) {
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) {
      return "(binary data)";
    }
  }
  return "'" + out + "'";
}

// ---------------------------------------------------------------------------------------- OFF
ScannedElements ScanOff(const std::string& path, const std::string& contents) {
  ScannedElements scanned;
  // The header may be binary-free even for "OFF BINARY"; the body then is not text.
  const TextLines head = SplitLines(contents.substr(0, std::min<size_t>(contents.size(), 4096)), true);
  if (head.text.empty()) throw Error(path, "not an OFF file: no header");
  std::vector<std::string> header = Tokens(head.text[0]);
  const std::string keyword = header[0];
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0) {
    throw Error(SourceLocation(path, head.number[0]),
                fmt::format("not an OFF file: header is {}, expected 'OFF'", Excerpt(head.text[0])));
  }
  if (keyword.find('4') != std::string::npos || keyword.find('n') != std::string::npos) {
    throw Error(SourceLocation(path, head.number[0]),
                fmt::format("unsupported OFF variant '{}' (only 3D meshes)", keyword));
  }
  if (header.size() > 1 && header[1] == "BINARY") {
    scanned.binary = true;
    return scanned;
  }
  RequireText(path, contents, "OFF");
  const TextLines lines = SplitLines(contents, true);
  size_t at = 0;
  std::vector<std::string> counts(header.begin() + 1, header.end());
  int counts_line = lines.number[0];
  if (counts.empty()) {
    if (lines.text.size() < 2) throw Error(SourceLocation(path, lines.number[0]),
                                           "truncated: no vertex and face counts after 'OFF'");
    at = 1;
    counts = Tokens(lines.text[1]);
    counts_line = lines.number[1];
  }
  const std::string counts_where = SourceLocation(path, counts_line);
  if (counts.size() < 2) {
    throw Error(counts_where, "expected the vertex, face and edge counts");
  }
  const long nv = ParseInteger(counts[0], counts_where, "vertex count");
  const long nf = ParseInteger(counts[1], counts_where, "face count");
  if (nv < 0 || nf < 0) throw Error(counts_where, "negative vertex or face count");
  ++at;
  const int last_line = lines.number.empty() ? 1 : lines.number.back();
  auto truncated = [&](const char* kind, long expected, long found) {
    return Error(SourceLocation(path, last_line),
                 fmt::format("truncated: the header declares {} {}, the file ends after {}",
                             expected, kind, found));
  };
  if (lines.text.size() < at + nv) throw truncated("vertices", nv, static_cast<long>(lines.text.size() - at));
  for (long v = 0; v < nv; ++v, ++at) {
    const std::string where = SourceLocation(path, lines.number[at]);
    scanned.vertex_positions.push_back(
        CheckCoordinates(Tokens(lines.text[at]), 0, where, static_cast<int>(v)));
    scanned.vertex_lines.push_back(lines.number[at]);
  }
  if (lines.text.size() < at + nf) throw truncated("faces", nf, static_cast<long>(lines.text.size() - at));
  for (long f = 0; f < nf; ++f, ++at) {
    const std::string where = SourceLocation(path, lines.number[at]);
    const std::vector<std::string> tokens = Tokens(lines.text[at]);
    const long n = ParseInteger(tokens[0], where, fmt::format("face {} vertex count", f));
    if (n < 3) throw Error(where, fmt::format("face {} has {} vertices, expected at least 3", f, n));
    if (static_cast<long>(tokens.size()) < n + 1) {
      throw Error(where, fmt::format("face {} declares {} vertices but lists {}", f, n,
                                     tokens.size() - 1));
    }
    for (long k = 1; k <= n; ++k) {
      CheckIndex(ParseInteger(tokens[k], where, fmt::format("face {} vertex index", f)), nv, where,
                 static_cast<int>(f));
    }
    scanned.polygon_lines.push_back(lines.number[at]);
  }
  scanned.num_vertices = static_cast<int>(nv);
  scanned.num_polygons = static_cast<int>(nf);
  return scanned;
}

// ---------------------------------------------------------------------------------------- OBJ
ScannedElements ScanObj(const std::string& path, const std::string& contents) {
  RequireText(path, contents, "OBJ");
  ScannedElements scanned;
  const TextLines lines = SplitLines(contents, true);
  struct PendingIndex { long index; int line; int polygon; };
  std::vector<PendingIndex> indices;
  for (size_t i = 0; i < lines.text.size(); ++i) {
    const std::vector<std::string> tokens = Tokens(lines.text[i]);
    const std::string where = SourceLocation(path, lines.number[i]);
    const std::string& kind = tokens[0];
    if (kind == "v") {
      scanned.vertex_positions.push_back(
          CheckCoordinates(tokens, 1, where, static_cast<int>(scanned.vertex_lines.size())));
      scanned.vertex_lines.push_back(lines.number[i]);
    } else if (kind == "f") {
      const int polygon = static_cast<int>(scanned.polygon_lines.size());
      if (tokens.size() < 4) {
        throw Error(where, fmt::format("face {} has {} vertices, expected at least 3", polygon,
                                       tokens.size() - 1));
      }
      for (size_t k = 1; k < tokens.size(); ++k) {
        const std::string index_text = tokens[k].substr(0, tokens[k].find('/'));
        long index = ParseInteger(index_text, where, fmt::format("face {} vertex index", polygon));
        if (index == 0) throw Error(where, fmt::format("face {} uses index 0 (OBJ counts from 1)", polygon));
        // Negative indices count back from the last vertex defined so far.
        index = index > 0 ? index - 1 : static_cast<long>(scanned.vertex_lines.size()) + index;
        indices.push_back({index, lines.number[i], polygon});
      }
      scanned.polygon_lines.push_back(lines.number[i]);
    } else if (kind.size() > 12 || kind.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != std::string::npos) {
      throw Error(where, fmt::format("not an OBJ statement: {}", Excerpt(lines.text[i])));
    }
  }
  if (scanned.vertex_lines.empty()) throw Error(path, "not a mesh: the OBJ file has no vertices ('v' lines)");
  const long nv = static_cast<long>(scanned.vertex_lines.size());
  for (const auto& pending : indices) {
    CheckIndex(pending.index, nv, SourceLocation(path, pending.line), pending.polygon, 1);
  }
  scanned.num_vertices = static_cast<int>(nv);
  scanned.num_polygons = static_cast<int>(scanned.polygon_lines.size());
  return scanned;
}

// ---------------------------------------------------------------------------------------- PLY
int PlyTypeSize(const std::string& type) {
  static const std::map<std::string, int> kSizes = {
      {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kSizes.find(type);
  return it == kSizes.end() ? -1 : it->second;
}

// One binary PLY scalar of `type` (a name PlyTypeSize knows) at `data`, as a double.
double BinaryPlyValue(const char* data, const std::string& type, bool big_endian) {
  const int size = PlyTypeSize(type);
  char raw[8] = {};
  std::memcpy(raw, data, static_cast<size_t>(size));
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  if (big_endian == (first == 1)) std::reverse(raw, raw + size);  // file order != host order
  auto as = [&raw](auto value) {
    std::memcpy(&value, raw, sizeof(value));
    return static_cast<double>(value);
  };
  if (type == "double" || type == "float64") return as(double{});
  if (type == "float" || type == "float32") return as(float{});
  if (type == "char" || type == "int8") return as(std::int8_t{});
  if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
  if (type == "short" || type == "int16") return as(std::int16_t{});
  if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
  if (type == "int" || type == "int32") return as(std::int32_t{});
  return as(std::uint32_t{});
}

ScannedElements ScanPly(const std::string& path, const std::string& contents) {
  ScannedElements scanned;
  const size_t header_end = contents.find("end_header");
  if (contents.compare(0, 3, "ply") != 0) {
    throw Error(SourceLocation(path, 1), "not a PLY file: it does not start with 'ply'");
  }
  if (header_end == std::string::npos) throw Error(path, "truncated: the PLY header has no 'end_header'");
  RequireText(path, contents.substr(0, header_end), "PLY header");
  const size_t body_begin = contents.find('\n', header_end);
  const int header_lines = static_cast<int>(std::count(contents.begin(), contents.begin() + header_end, '\n')) + 1;

  struct Element {
    std::string name;
    long count;
    int stride;
    bool fixed;
    std::vector<std::string> properties;
    std::vector<std::string> types;  ///< per property; the count type for lists
  };
  std::vector<Element> elements;
  std::string format;
  const TextLines header = SplitLines(contents.substr(0, header_end), false);
  for (size_t i = 0; i < header.text.size(); ++i) {
    const std::vector<std::string> tokens = Tokens(header.text[i]);
    const std::string where = SourceLocation(path, header.number[i]);
    if (tokens[0] == "format" && tokens.size() >= 2) {
      format = tokens[1];
    } else if (tokens[0] == "element" && tokens.size() >= 3) {
      const long count = ParseInteger(tokens[2], where, "element count");
      if (count < 0) throw Error(where, "negative element count");
      elements.push_back({tokens[1], count, 0, true, {}, {}});
    } else if (tokens[0] == "property" && !elements.empty()) {
      Element& e = elements.back();
      if (tokens.size() >= 5 && tokens[1] == "list") {
        e.fixed = false;
        e.stride += PlyTypeSize(tokens[2]) + 3 * PlyTypeSize(tokens[3]);  // a triangle at least
        e.properties.push_back(tokens[4]);
        e.types.push_back(tokens[2]);
      } else if (tokens.size() >= 3) {
        const int size = PlyTypeSize(tokens[1]);
        if (size < 0) throw Error(where, fmt::format("unknown PLY property type '{}'", tokens[1]));
        e.stride += size;
        e.properties.push_back(tokens[2]);
        e.types.push_back(tokens[1]);
      }
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    throw Error(path, fmt::format("unknown PLY format '{}'", format));
  }
  long nv = 0, nf = 0;
  for (const auto& e : elements) {
    if (e.name == "vertex") nv = e.count;
    if (e.name == "face") nf = e.count;
  }
  scanned.num_vertices = static_cast<int>(nv);
  scanned.num_polygons = static_cast<int>(nf);
  const size_t body = body_begin == std::string::npos ? contents.size() : body_begin + 1;
  if (format != "ascii") {
    scanned.binary = true;
    size_t minimum = 0;
    for (const auto& e : elements) minimum += static_cast<size_t>(e.count) * e.stride;
    if (contents.size() - body < minimum) {
      throw Error(path, fmt::format("truncated: the header declares {} vertices and {} faces "
                                    "(at least {} bytes), the body has {} bytes",
                                    nv, nf, minimum, contents.size() - body));
    }
    // OpenMesh's binary PLY reader converts coordinates to float32; read them here in the
    // file's own precision. Possible when every element up to the vertices has a fixed size.
    size_t offset = body;
    for (const auto& e : elements) {
      if (!e.fixed) break;
      if (e.name != "vertex") {
        offset += static_cast<size_t>(e.count) * e.stride;
        continue;
      }
      int coordinate_offset[3] = {-1, -1, -1};
      std::string coordinate_type[3];
      for (size_t p = 0, at = 0; p < e.properties.size(); at += PlyTypeSize(e.types[p]), ++p) {
        const std::string& name = e.properties[p];
        if (name == "x" || name == "y" || name == "z") {
          coordinate_offset[name[0] - 'x'] = static_cast<int>(at);
          coordinate_type[name[0] - 'x'] = e.types[p];
        }
      }
      const bool big_endian = format == "binary_big_endian";
      scanned.vertex_positions.reserve(static_cast<size_t>(e.count));
      for (long v = 0; v < e.count; ++v) {
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        for (int c = 0; c < 3; ++c) {
          if (coordinate_offset[c] < 0) continue;
          position[c] = BinaryPlyValue(contents.data() + offset + static_cast<size_t>(v) * e.stride +
                                           coordinate_offset[c], coordinate_type[c], big_endian);
        }
        scanned.vertex_positions.push_back(position);
      }
      break;
    }
    return scanned;
  }
  RequireText(path, contents, "PLY");
  const TextLines lines = SplitLines(contents.substr(body), false);
  size_t at = 0;
  const int last_line = header_lines + (lines.number.empty() ? 1 : lines.number.back());
  for (const auto& e : elements) {
    if (lines.text.size() < at + e.count) {
      throw Error(SourceLocation(path, last_line),
                  fmt::format("truncated: the header declares {} {} elements, the file ends after {}",
                              e.count, e.name, lines.text.size() - at));
    }
    for (long i = 0; i < e.count; ++i, ++at) {
      const int line = header_lines + lines.number[at];
      const std::string where = SourceLocation(path, line);
      const std::vector<std::string> tokens = Tokens(lines.text[at]);
      if (e.name == "vertex") {
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        for (size_t p = 0; p < e.properties.size() && p < tokens.size(); ++p) {
          const std::string& name = e.properties[p];
          if (name == "x" || name == "y" || name == "z") {
            position[name[0] - 'x'] =
                ParseNumber(tokens[p], where, fmt::format("vertex {} {} coordinate", i, name));
          }
        }
        scanned.vertex_positions.push_back(position);
        if (tokens.size() < e.properties.size()) {
          throw Error(where, fmt::format("vertex {} has {} values, expected {}", i, tokens.size(),
                                         e.properties.size()));
        }
        scanned.vertex_lines.push_back(line);
      } else if (e.name == "face") {
        const long n = ParseInteger(tokens[0], where, fmt::format("face {} vertex count", i));
        if (n < 3) throw Error(where, fmt::format("face {} has {} vertices, expected at least 3", i, n));
        if (static_cast<long>(tokens.size()) < n + 1) {
          throw Error(where, fmt::format("face {} declares {} vertices but lists {}", i, n, tokens.size() - 1));
        }
        for (long k = 1; k <= n; ++k) {
          CheckIndex(ParseInteger(tokens[k], where, fmt::format("face {} vertex index", i)), nv, where,
                     static_cast<int>(i));
        }
        scanned.polygon_lines.push_back(line);
      }
    }
  }
  return scanned;
}

// ---------------------------------------------------------------------------------------- STL
ScannedElements ScanStl(const std::string& path, const std::string& contents) {
  ScannedElements scanned;
  if (contents.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, contents.data() + 80, 4);
    const size_t expected = 84 + 50 * static_cast<size_t>(count);
    const bool looks_ascii = contents.compare(0, 5, "solid") == 0 &&
                             contents.find("facet") != std::string::npos;
    if (!looks_ascii || expected == contents.size()) {
      if (contents.size() != expected) {
        // A size far off is not a truncated STL but another kind of file.
        const bool truncated = contents.size() < expected && expected < 2 * contents.size();
        throw Error(path, fmt::format("{}: a binary STL file with the {} triangles its header "
                                      "declares has {} bytes, this one has {}",
                                      truncated ? "truncated" : "not an STL file", count,
                                      expected, contents.size()));
      }
      if (count == 0) throw Error(path, "not a mesh: the binary STL file has no triangles");
      scanned.binary = true;
      scanned.num_polygons = static_cast<int>(count);
      for (std::uint32_t t = 0; t < count; ++t) {
        float values[12];
        std::memcpy(values, contents.data() + 84 + 50 * static_cast<size_t>(t), sizeof(values));
        for (int k = 3; k < 12; ++k) {
          if (!std::isfinite(values[k])) {
            throw Error(path, fmt::format("triangle {} (byte {}) has a non-finite coordinate", t,
                                          84 + 50 * static_cast<size_t>(t) + 4 * k));
          }
        }
      }
      return scanned;
    }
  }
  if (contents.compare(0, 5, "solid") != 0) {
    throw Error(SourceLocation(path, 1), "not an STL file: neither binary nor starting with 'solid'");
  }
  RequireText(path, contents, "STL");
  const TextLines lines = SplitLines(contents, false);
  int vertices_in_facet = 0;
  int triangle = 0;
  bool in_facet = false;
  bool ended = false;
  for (size_t i = 0; i < lines.text.size(); ++i) {
    const std::vector<std::string> tokens = Tokens(lines.text[i]);
    const std::string where = SourceLocation(path, lines.number[i]);
    if (tokens[0] == "vertex") {
      CheckCoordinates(tokens, 1, where, 3 * triangle + vertices_in_facet);
      ++vertices_in_facet;
    } else if (tokens[0] == "facet") {
      vertices_in_facet = 0;
      in_facet = true;
      scanned.polygon_lines.push_back(lines.number[i]);
    } else if (tokens[0] == "endfacet") {
      if (vertices_in_facet != 3) {
        throw Error(where, fmt::format("triangle {} has {} vertices, expected 3", triangle, vertices_in_facet));
      }
      ++triangle;
      in_facet = false;
    } else if (tokens[0] == "endsolid") {
      ended = true;
    }
  }
  if (in_facet) {
    throw Error(SourceLocation(path, lines.number.back()),
                fmt::format("truncated: the file ends inside triangle {}", triangle));
  }
  if (triangle == 0) throw Error(path, "not a mesh: the STL file has no triangles");
  if (!ended) {
    throw Error(SourceLocation(path, lines.number.back()), "truncated: the STL file has no 'endsolid'");
  }
  scanned.num_polygons = triangle;
  return scanned;
}

}  // namespace

std::string StripHashComments(const std::string& contents) {
  const TextLines lines = SplitLines(contents, true);
  std::string stripped;
  stripped.reserve(contents.size());
  for (const std::string& line : lines.text) {
    stripped += line;
    stripped += '\n';
  }
  return stripped;
}

ScannedElements ScanMeshFile(const std::string& path, const std::string& contents, MeshFormat format) {
  if (contents.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(path, "the file is empty");
  }
  switch (format) {
    case MeshFormat::kOff: return ScanOff(path, contents);
    case MeshFormat::kObj: return ScanObj(path, contents);
    case MeshFormat::kPly: return ScanPly(path, contents);
    case MeshFormat::kStl: return ScanStl(path, contents);
  }
  throw Error(path, "unknown mesh format");
}

}  // namespace formwork::internal
