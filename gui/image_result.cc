// SPDX-License-Identifier: MIT
#include "image_result.h"

#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <Eigen/Core>

#include "formwork/error.h"

namespace formwork_gui {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

}  // namespace

formwork::Positions MapThroughDeformation(const formwork::Positions& points, const formwork::Positions& solve_rest,
                                          const formwork::Positions& solve_deformed,
                                          const formwork::FaceIndices& faces) {
  if (solve_rest.rows() != solve_deformed.rows() || faces.rows() == 0) {
    throw formwork::Error("image result", "the rest and deformed positions differ in count, or there are no triangles");
  }
  Triangles triangles;
  triangles.reserve(static_cast<size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (faces(f, k) < 0 || faces(f, k) >= solve_rest.rows()) {
        throw formwork::Error("image result", "a face refers to a vertex that does not exist");
      }
    }
    auto corner = [&](int k) { return Kernel::Point_3(solve_rest(faces(f, k), 0), solve_rest(faces(f, k), 1), 0.0); };
    triangles.emplace_back(corner(0), corner(1), corner(2));
  }
  // The query points lie in the plane of the triangles, so the closest triangle is the one
  // containing the point (distance 0); CGAL's closest-point query finds it in log time.
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  formwork::Positions mapped(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const auto [closest, primitive] = tree.closest_point_and_primitive(Kernel::Point_3(points(i, 0), points(i, 1), 0.0));
    const Eigen::Index f = primitive - triangles.cbegin();
    const Eigen::Vector2d q(closest.x(), closest.y());
    const Eigen::Vector2d a = solve_rest.row(faces(f, 0)).head<2>(), b = solve_rest.row(faces(f, 1)).head<2>(),
                          c = solve_rest.row(faces(f, 2)).head<2>();
    auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
    const double area = cross(b - a, c - a);
    const double wa = cross(b - q, c - q) / area, wb = cross(c - q, a - q) / area, wc = 1.0 - wa - wb;
    mapped.row(i) = wa * solve_deformed.row(faces(f, 0)) + wb * solve_deformed.row(faces(f, 1)) +
                    wc * solve_deformed.row(faces(f, 2));
    mapped(i, 2) = 0.0;
  }
  return mapped;
}

}  // namespace formwork_gui
