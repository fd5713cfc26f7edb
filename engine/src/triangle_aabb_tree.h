// SPDX-License-Identifier: MIT
// The CGAL AABB tree over a list of triangles that the engine's surface queries share: closest
// points on the reference surface (reference_surface.cc) and occlusion of sight lines
// (visibility.cc). Internal to the engine.
#pragma once

#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <Eigen/Core>

namespace formwork {
namespace triangle_aabb {

using Kernel = CGAL::Simple_cartesian<double>;
/// The tree's primitives refer into this vector: it must outlive the tree and stay unchanged.
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using AabbTree = CGAL::AABB_tree<Traits>;

inline Kernel::Point_3 ToPoint(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace triangle_aabb
}  // namespace formwork
