// Planar and spatial rigid transforms on Eigen, angle helpers and Manhattan-axis helpers.
// REP-103: metres, radians, x forward, y left, z up. ROS-free.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace edgeloc {

constexpr double kPi = 3.14159265358979323846;

inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

/// Wraps an angle [rad] into (-pi, pi].
double wrapAngle(double a);
/// Signed smallest difference a - b [rad], in (-pi, pi].
double angleDiff(double a, double b);
/// Wraps an angle [rad] to the nearest Manhattan axis: result in (-pi/4, pi/4].
double wrapToManhattan(double a);
/// Index 0..3 of the Manhattan axis (0, pi/2, pi, -pi/2) nearest to angle a [rad].
int nearestManhattanAxis(double a);
/// Of the four headings h + k*pi/2, the one nearest to `predicted` [rad] (resolves the 90 deg
/// ambiguity of a vanishing-point heading with a prediction).
double resolveManhattanAmbiguity(double h, double predicted);

/// A rigid transform of the plane: rotation theta [rad] then translation (x, y) [m].
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Pose2() = default;
  Pose2(double x_, double y_, double theta_) : x(x_), y(y_), theta(theta_) {}

  static Pose2 identity() { return Pose2(); }
  Eigen::Vector2d translation() const { return Eigen::Vector2d(x, y); }
  Eigen::Matrix2d rotation() const;
  /// this * other (apply other first, then this).
  Pose2 operator*(const Pose2& other) const;
  /// Applies the transform to a point.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  Pose2 inverse() const;
  /// Pose a * (a^-1 b)^t: t = 0 gives a, t = 1 gives b, heading along the shortest arc.
  static Pose2 interpolate(const Pose2& a, const Pose2& b, double t);
  /// Planar projection of a 3D transform (x, y and yaw; z, roll and pitch are dropped).
  static Pose2 fromIsometry(const Eigen::Isometry3d& T);
  Eigen::Isometry3d toIsometry(double z = 0.0) const;
};

/// Distance [m] from p to the segment a-b.
double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b);
/// True when the segment a-b properly crosses the segment c-d (parallel segments never cross:
/// sliding along a wall is not crossing it; touching c-d at b counts, at a does not).
bool segmentCrossesSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Eigen::Vector2d& c, const Eigen::Vector2d& d);
/// Yaw of a rotation (z-y-x Euler convention, as tf2's getYaw).
double yawOf(const Eigen::Matrix3d& R);
/// Rotation from roll, pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Matrix3d rotationRPY(double roll, double pitch, double yaw);
/// Interpolates two spatial transforms: slerp on the rotation, linear on the translation.
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t);
/// Builds a transform from a translation and roll, pitch, yaw.
Eigen::Isometry3d makeIsometry(double x, double y, double z, double roll, double pitch, double yaw);

}  // namespace edgeloc
