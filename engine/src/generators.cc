// SPDX-License-Identifier: MIT
// Analytic fixture meshes: spheres, cylinder, torus, plane grid, surfaces of revolution.
#include "formwork/generators.h"

#include <cmath>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "formwork/error.h"

namespace formwork {

namespace {

void Require(bool condition, const char* generator, const std::string& problem) {
  if (!condition) throw Error(generator, problem);
}

// Vertex index of a (row, column) grid whose columns wrap around when `wrap` is set.
struct Grid {
  int rows, columns;
  bool wrap_columns;
  int operator()(int row, int column) const {
    if (wrap_columns) column %= columns;
    return row * (wrap_columns ? columns : columns + 1) + column;
  }
};

// Two triangles per cell (r, c)-(r+1, c+1), oriented by the right-hand rule on (d/dr, d/dc).
void AddGridCells(const Grid& grid, int row_begin, int row_end, std::vector<Eigen::Vector3i>& faces,
                  bool alternate_diagonals = false) {
  for (int r = row_begin; r < row_end; ++r) {
    for (int c = 0; c < grid.columns; ++c) {
      const int a = grid(r, c), b = grid(r + 1, c), d = grid(r + 1, c + 1), e = grid(r, c + 1);
      if (alternate_diagonals && (r + c) % 2 == 1) {
        faces.emplace_back(a, b, e);
        faces.emplace_back(b, d, e);
      } else {
        faces.emplace_back(a, b, d);
        faces.emplace_back(a, d, e);
      }
    }
  }
}

Mesh Assemble(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3i>& faces,
              const char* name) {
  Positions positions(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i) positions.row(i) = points[i].transpose();
  FaceIndices indices(faces.size(), 3);
  for (size_t i = 0; i < faces.size(); ++i) indices.row(i) = faces[i].transpose();
  return Mesh::FromArrays(positions, indices, name);
}

}  // namespace

Mesh MakeIcosphere(double radius, int subdivisions) {
  Require(radius > 0, "MakeIcosphere", fmt::format("radius must be positive, got {}", radius));
  Require(subdivisions >= 0 && subdivisions <= 8, "MakeIcosphere",
          fmt::format("subdivisions must be in [0, 8], got {}", subdivisions));
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {
      {-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : points) p.normalize();
  std::vector<Eigen::Vector3i> faces = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint_of;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint_of.find(key);
      if (it != midpoint_of.end()) return it->second;
      points.push_back((points[a] + points[b]).normalized());
      return midpoint_of[key] = static_cast<int>(points.size()) - 1;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(4 * faces.size());
    for (const auto& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.emplace_back(f[0], ab, ca);
      finer.emplace_back(f[1], bc, ab);
      finer.emplace_back(f[2], ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    faces = std::move(finer);
  }
  for (auto& p : points) p *= radius;
  // Orient every face outwards (the table above is not relied on for orientation).
  for (auto& f : faces) {
    const Eigen::Vector3d n = (points[f[1]] - points[f[0]]).cross(points[f[2]] - points[f[0]]);
    if (n.dot(points[f[0]] + points[f[1]] + points[f[2]]) < 0) std::swap(f[1], f[2]);
  }
  return Assemble(points, faces, "MakeIcosphere");
}

Mesh MakeUvSphere(double radius, int rings, int segments) {
  Require(radius > 0, "MakeUvSphere", fmt::format("radius must be positive, got {}", radius));
  Require(rings >= 2 && segments >= 3, "MakeUvSphere",
          fmt::format("need rings >= 2 and segments >= 3, got {} and {}", rings, segments));
  // Rows 0 .. rings-2 are the latitude circles; the poles come last.
  std::vector<Eigen::Vector3d> points;
  for (int i = 1; i < rings; ++i) {
    const double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      points.emplace_back(radius * std::sin(theta) * std::cos(phi),
                          radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta));
    }
  }
  const int north = static_cast<int>(points.size());
  points.emplace_back(0, 0, radius);
  const int south = north + 1;
  points.emplace_back(0, 0, -radius);
  const Grid grid{rings - 2, segments, true};
  std::vector<Eigen::Vector3i> faces;
  AddGridCells(grid, 0, rings - 2, faces);
  for (int j = 0; j < segments; ++j) {
    faces.emplace_back(north, grid(0, j), grid(0, j + 1));
    faces.emplace_back(south, grid(rings - 2, j + 1), grid(rings - 2, j));
  }
  return Assemble(points, faces, "MakeUvSphere");
}

Mesh MakeSurfaceOfRevolution(const std::function<double(double)>& radius_of_z, double z0,
                             double z1, int rings, int segments) {
  Require(z1 > z0, "MakeSurfaceOfRevolution", fmt::format("need z1 > z0, got [{}, {}]", z0, z1));
  Require(rings >= 1 && segments >= 3, "MakeSurfaceOfRevolution",
          fmt::format("need rings >= 1 and segments >= 3, got {} and {}", rings, segments));
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= rings; ++i) {
    const double z = z0 + (z1 - z0) * i / rings;
    const double r = radius_of_z(z);
    Require(std::isfinite(r) && r > 0, "MakeSurfaceOfRevolution",
            fmt::format("profile radius must be positive and finite, got r({}) = {}", z, r));
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      points.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
  }
  // Outward normals are d/dphi x d/dz, so the grid's first axis is phi: transpose the cells.
  const Grid grid{rings, segments, true};
  std::vector<Eigen::Vector3i> faces;
  AddGridCells(grid, 0, rings, faces);
  for (auto& f : faces) std::swap(f[1], f[2]);
  return Assemble(points, faces, "MakeSurfaceOfRevolution");
}

Mesh MakeCylinder(double radius, double height, int rings, int segments) {
  Require(radius > 0 && height > 0, "MakeCylinder",
          fmt::format("radius and height must be positive, got {} and {}", radius, height));
  return MakeSurfaceOfRevolution([radius](double) { return radius; }, 0.0, height, rings, segments);
}

Mesh MakeTorus(double major_radius, double minor_radius, int major_segments, int minor_segments) {
  Require(minor_radius > 0 && major_radius > minor_radius, "MakeTorus",
          fmt::format("need 0 < minor radius < major radius, got {} and {}", minor_radius,
                      major_radius));
  Require(major_segments >= 3 && minor_segments >= 3, "MakeTorus",
          fmt::format("need at least 3 segments each way, got {} and {}", major_segments,
                      minor_segments));
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < major_segments; ++i) {
    const double u = 2 * M_PI * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double v = 2 * M_PI * j / minor_segments;
      const double ring = major_radius + minor_radius * std::cos(v);
      points.emplace_back(ring * std::cos(u), ring * std::sin(u), minor_radius * std::sin(v));
    }
  }
  std::vector<Eigen::Vector3i> faces;
  auto index = [&](int i, int j) {
    return (i % major_segments) * minor_segments + (j % minor_segments);
  };
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      faces.emplace_back(index(i, j), index(i + 1, j), index(i + 1, j + 1));
      faces.emplace_back(index(i, j), index(i + 1, j + 1), index(i, j + 1));
    }
  }
  return Assemble(points, faces, "MakeTorus");
}

Mesh MakePlaneGrid(double size_x, double size_y, int nx, int ny) {
  Require(size_x > 0 && size_y > 0, "MakePlaneGrid",
          fmt::format("sizes must be positive, got {} and {}", size_x, size_y));
  Require(nx >= 1 && ny >= 1, "MakePlaneGrid",
          fmt::format("need at least one cell each way, got {} x {}", nx, ny));
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) points.emplace_back(size_x * i / nx, size_y * j / ny, 0.0);
  }
  const Grid grid{nx, ny, false};
  std::vector<Eigen::Vector3i> faces;
  AddGridCells(grid, 0, nx, faces, /*alternate_diagonals=*/true);
  return Assemble(points, faces, "MakePlaneGrid");
}

}  // namespace formwork
