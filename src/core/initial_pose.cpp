#include "edgeloc/core/initial_pose.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace edgeloc {

void InitialPoseAnchorOptions::validate() const {
  auto need = [](double v, const char* name, bool zero_ok) {
    if (!std::isfinite(v) || v < 0.0 || (!zero_ok && v == 0.0))
      throw std::invalid_argument(std::string("initial pose anchoring: ") + name + " must be " +
                                  (zero_ok ? ">= 0" : "> 0") + " and finite");
  };
  need(max_speed, "max_speed [m/s]", true);
  need(max_yaw_rate, "max_yaw_rate [rad/s]", true);
  need(tolerance, "tolerance [s]", true);
  need(max_std_xy, "max_std_xy [m]", false);
}

InitialPoseAnchor anchorInitialPose(const Pose2& pose, const Eigen::Matrix3d& cov, double pose_time,
                                    const Pose2& odom, double odom_time,
                                    const InitialPoseAnchorOptions& o, const std::string& what) {
  o.validate();
  InitialPoseAnchor a;
  a.pose = pose;
  a.covariance = cov;
  a.odom = odom;
  std::ostringstream m;
  m.precision(3);
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    m << what << " refused: the pose is not finite (" << pose.x << ", " << pose.y << ", "
      << pose.theta << ")";
    a.message = m.str();
    return a;
  }
  if (!cov.allFinite() || (cov - cov.transpose()).norm() > 1e-9 * (1.0 + cov.norm()) ||
      Eigen::LLT<Eigen::Matrix3d>(cov).info() != Eigen::Success) {
    m << what << " refused: its covariance is not finite, symmetric and positive definite";
    a.message = m.str();
    return a;
  }
  if (!std::isfinite(odom.x) || !std::isfinite(odom.y) || !std::isfinite(odom.theta)) {
    m << what
      << " refused: the odometry it would be tied to is not finite (check the odometry "
         "driver)";
    a.message = m.str();
    return a;
  }
  if (!std::isfinite(pose_time) || !std::isfinite(odom_time)) {
    m << what << " refused: its time or the odometry's time is not finite";
    a.message = m.str();
    return a;
  }
  const double gap = odom_time - pose_time;
  a.gap = gap;
  if (gap < -o.tolerance) {
    m << what << " refused: the only odometry known is " << -gap
      << " s older than the pose, so where the robot went since is unknown (check the "
         "odometry tf)";
    a.message = m.str();
    return a;
  }
  if (gap <= o.tolerance) {
    a.accepted = true;
    return a;
  }
  // Odometry starts only after the pose's time: the robot may have moved in the gap.
  const double dxy = o.max_speed * gap, dth = std::min(o.max_yaw_rate * gap, kPi);
  a.covariance(0, 0) += dxy * dxy;
  a.covariance(1, 1) += dxy * dxy;
  a.covariance(2, 2) += dth * dth;
  const double sxy = std::sqrt(std::max(a.covariance(0, 0), a.covariance(1, 1)));
  if (!(sxy <= o.max_std_xy)) {
    m << what << " refused: no odometry at its time; the first came " << gap
      << " s later, and the robot may have moved up to " << dxy << " m since (sigma " << sxy
      << " m > " << o.max_std_xy << " m): searching globally instead (check that the odometry "
      << "tf runs before the stack starts)";
    a.message = m.str();
    return a;
  }
  a.accepted = true;
  m << what << ": no odometry at its time; the first came " << gap
    << " s later, so it is tied to that odometry with its sigma widened to " << sxy
    << " m (the robot may have moved up to " << dxy << " m; check the odometry tf)";
  a.message = m.str();
  return a;
}

}  // namespace edgeloc
