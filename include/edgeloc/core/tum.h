// TUM trajectory files (the format of the TUM RGB-D benchmark, read by evo and most SLAM
// evaluators): one pose a line, "timestamp tx ty tz qx qy qz qw" [s, m, unit quaternion], '#'
// comments. Planar poses are written with z = 0 and a rotation about z. ROS-free.
#pragma once

#include <string>

#include "edgeloc/core/evaluation.h"

namespace edgeloc {

/// The TUM text of a trajectory (a comment line first when `comment` is not empty). Stamps with
/// nanosecond resolution, positions to 1e-9 m. Throws std::invalid_argument on a non-finite pose.
std::string tumText(const Trajectory2& traj, const std::string& comment = "");
/// Writes tumText to `path`; throws std::runtime_error naming the file when it cannot be written.
void writeTum(const std::string& path, const Trajectory2& traj, const std::string& comment = "");
/// Parses TUM text (planar projection: x, y and the yaw of the quaternion). Throws
/// std::invalid_argument naming `what` and the line for a malformed line, a non-finite value or a
/// quaternion that is not of unit norm (1e-3).
Trajectory2 parseTum(const std::string& text, const std::string& what = "TUM text");
/// Reads a TUM file; throws std::runtime_error naming the file when it cannot be read.
Trajectory2 readTum(const std::string& path);

}  // namespace edgeloc
