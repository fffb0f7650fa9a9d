#include "edgeloc/core/local_map.h"

#include "edgeloc/core/geometry.h"

namespace edgeloc {

bool ViewCone::valid() const {
  return origin.allFinite() && std::isfinite(yaw) && half_fov > 0.0 && half_fov < kPi / 2 &&
         min_depth >= 0.0 && max_depth > min_depth && std::isfinite(max_depth);
}

bool WallSegment::valid() const {
  return a.allFinite() && b.allFinite() && (b - a).norm() > 1e-6 && normal.allFinite() &&
         std::abs(normal.norm() - 1.0) < 1e-3 && sigma_normal > 0.0 &&
         std::isfinite(sigma_normal) && sigma_along > 0.0 && std::isfinite(sigma_along) &&
         cov.allFinite();
}

bool ViewCone::contains(const Eigen::Vector2d& p, double angle_margin, double depth_margin) const {
  const Eigen::Vector2d d = p - origin;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double depth = c * d.x() + s * d.y(), lateral = -s * d.x() + c * d.y();
  if (depth < min_depth + depth_margin || depth > max_depth - depth_margin) return false;
  return std::abs(std::atan2(lateral, depth)) <= half_fov - angle_margin;
}

}  // namespace edgeloc
