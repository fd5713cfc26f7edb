// SPDX-License-Identifier: MIT
// Plugin "panel_plane": planar panels, the cheapest panel type of thesis chapter 4 (no mold,
// flat glass or sheet). Canonical surface z = 0; fitting is the least-squares plane by PCA.
#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "formwork/error.h"
#include "formwork/panel_metric.h"
#include "formwork/panel_type.h"
#include "formwork/plugin_api.h"

namespace formwork {
namespace {

constexpr const char* kId = "panel.plane";

class PlanePanel final : public PanelType {
 public:
  int num_shape_parameters() const override { return 0; }

  SurfacePoint ClosestPoint(const Eigen::VectorXd& shape, const Eigen::Vector3d& p) const override {
    if (shape.size() != 0) {
      throw Error(kId, "expects 0 shape parameters, got " + std::to_string(shape.size()));
    }
    SurfacePoint result;
    result.point = Eigen::Vector3d(p.x(), p.y(), 0.0);
    result.normal = Eigen::Vector3d::UnitZ();
    return result;
  }

  PanelFit Fit(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points) const override {
    const Eigen::Index n = points.rows();
    if (n < 3) {
      throw Error(kId, "needs at least 3 points to fit a plane, got " + std::to_string(n));
    }
    if (!points.allFinite()) throw Error(kId, "points contain a non-finite coordinate");

    const Eigen::RowVector3d centroid = points.colwise().mean();
    const Eigen::Matrix<double, Eigen::Dynamic, 3> centered = points.rowwise() - centroid;
    const Eigen::Matrix3d covariance = centered.transpose() * centered / static_cast<double>(n);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    if (solver.info() != Eigen::Success) throw Error(kId, "eigen decomposition failed");
    // Eigenvalues ascending: the plane normal is the direction of least spread.
    const Eigen::Vector3d spread = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();

    // Rounding alone leaves a spread of about eps * |p| even for coincident or collinear input,
    // so the thresholds are relative to the coordinates' magnitude, which keeps the test
    // independent of the model's units.
    const double magnitude = points.cwiseAbs().maxCoeff();
    const double noise = 64.0 * std::numeric_limits<double>::epsilon() * magnitude;
    if (spread[2] <= noise) {
      throw Error(kId, "all " + std::to_string(n) + " points coincide; a plane needs points spanning an area");
    }
    if (spread[1] <= noise + 1e-10 * spread[2]) {
      throw Error(kId, "all " + std::to_string(n) + " points are collinear; a plane needs points spanning an area");
    }

    Eigen::Vector3d x_axis = solver.eigenvectors().col(2);
    Eigen::Vector3d normal = solver.eigenvectors().col(0);
    // The eigenvector signs are arbitrary; fix the normal to point to +z (or +y, +x when it lies
    // in a coordinate plane) so refits of similar segments give similar frames.
    const Eigen::Vector3d n_abs = normal.cwiseAbs();
    int dominant = 2;
    if (n_abs[2] < 1e-12) dominant = n_abs[1] < 1e-12 ? 0 : 1;
    if (normal[dominant] < 0) normal = -normal;
    const Eigen::Vector3d y_axis = normal.cross(x_axis).normalized();
    x_axis = y_axis.cross(normal).normalized();

    PanelFit fit;
    fit.shape = Eigen::VectorXd(0);
    Eigen::Matrix3d rotation;
    rotation.col(0) = x_axis;
    rotation.col(1) = y_axis;
    rotation.col(2) = normal;
    fit.frame = Eigen::Isometry3d::Identity();
    fit.frame.linear() = rotation;
    fit.frame.translation() = centroid.transpose();
    const Eigen::VectorXd distances = centered * normal;
    fit.rms_distance = std::sqrt(distances.squaredNorm() / static_cast<double>(n));
    return fit;
  }

  double mold_cost() const override { return 1.0; }

  PanelCubic TaylorCubic(const Eigen::VectorXd& shape) const override {
    if (shape.size() != 0) throw Error(kId, "expects 0 shape parameters, got " + std::to_string(shape.size()));
    return PlaneCubic();
  }
  bool uses_centering() const override { return false; }
};

void Register(PluginRegistrar& registrar) {
  PanelTypeDescriptor descriptor;
  descriptor.id = kId;
  descriptor.label = "Plane";
  descriptor.description =
      "Planar panels (thesis chapter 4): canonical surface z = 0, no shape parameters, fitted "
      "as the least-squares plane through the segment's points (PCA). The cheapest mold.";
  descriptor.create = [](const ParameterValues&) -> std::unique_ptr<PanelType> {
    return std::make_unique<PlanePanel>();
  };
  registrar.AddPanelType(std::move(descriptor));
}

}  // namespace
}  // namespace formwork

FORMWORK_PLUGIN("panel_plane", formwork::Register)
