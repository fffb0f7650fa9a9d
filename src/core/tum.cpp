#include "edgeloc/core/tum.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace edgeloc {

std::string tumText(const Trajectory2& traj, const std::string& comment) {
  std::string out;
  if (!comment.empty()) out += "# " + comment + "\n";
  out += "# timestamp tx ty tz qx qy qz qw\n";
  char line[256];
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const StampedPose2& s = traj[i];
    if (!std::isfinite(s.t) || !std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) ||
        !std::isfinite(s.pose.theta))
      throw std::invalid_argument("tum: pose " + std::to_string(i) + " is not finite");
    const double h = 0.5 * s.pose.theta;
    std::snprintf(line, sizeof line, "%.9f %.9f %.9f 0 0 0 %.12f %.12f\n", s.t, s.pose.x, s.pose.y,
                  std::sin(h), std::cos(h));
    out += line;
  }
  return out;
}

void writeTum(const std::string& path, const Trajectory2& traj, const std::string& comment) {
  const std::string text = tumText(traj, comment);
  std::ofstream f(path);
  if (!f || !(f << text) || !f.flush()) throw std::runtime_error(path + ": cannot write");
}

Trajectory2 parseTum(const std::string& text, const std::string& what) {
  Trajectory2 out;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    double v[8];
    int n = 0;
    while (n < 8 && ls >> v[n]) ++n;
    std::string rest;
    if (n != 8 || (ls >> rest))
      throw std::invalid_argument(what + ":" + std::to_string(lineno) +
                                  ": expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got '" +
                                  line + "'");
    for (double d : v)
      if (!std::isfinite(d))
        throw std::invalid_argument(what + ":" + std::to_string(lineno) + ": non-finite value");
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (std::abs(norm - 1.0) > 1e-3)
      throw std::invalid_argument(what + ":" + std::to_string(lineno) + ": quaternion of norm " +
                                  std::to_string(norm) + " (want 1)");
    // Yaw of the rotation (z-y-x Euler), as tf2's getYaw.
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    out.push_back({v[0], Pose2(v[1], v[2], yaw)});
  }
  return out;
}

Trajectory2 readTum(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open (expected a TUM trajectory file)");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseTum(ss.str(), path);
}

}  // namespace edgeloc
