#include "edgeloc/core/head.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {

Eigen::Isometry3d HeadGeometry::baseToTilt(double pan, double tilt) const {
  return base_to_ptu * Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) * pan_to_tilt *
         Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY());
}

Eigen::Isometry3d HeadGeometry::baseToLeftOptical(double pan, double tilt) const {
  return baseToTilt(pan, tilt) * tilt_to_left_optical;
}

Eigen::Isometry3d HeadGeometry::baseToRightOptical(double pan, double tilt) const {
  return baseToLeftOptical(pan, tilt) * Eigen::Translation3d(baseline, 0, 0);
}

void HeadGeometry::validate() const {
  if (!(baseline > 0.0) || baseline > 2.0)
    throw std::invalid_argument("head: baseline must be in (0, 2] m");
  for (const auto* T : {&base_to_ptu, &pan_to_tilt, &tilt_to_left_optical})
    if (!T->matrix().allFinite()) throw std::invalid_argument("head: a transform is not finite");
}

HeadGeometry nominalB21Head() {
  HeadGeometry h;
  h.base_to_ptu = makeIsometry(0.0, 0.0, 1.10, 0, 0, 0);
  h.pan_to_tilt = makeIsometry(0.0, 0.0, 0.05, 0, 0, 0);
  // Optical frame: z forward (= tilt link x), x right (= -y), y down (= -z).
  h.tilt_to_left_optical = makeIsometry(0.05, 0.10, 0.10, -kPi / 2, 0, -kPi / 2);
  h.baseline = 0.20;
  return h;
}

Eigen::Vector3d rpyOf(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw);
}

namespace {

Eigen::Isometry3d readXyzRpy(const YAML::Node& root, const std::string& key,
                             const std::string& path) {
  const YAML::Node n = root[key];
  if (!n) throw std::runtime_error(path + ": missing key '" + key + "'");
  try {
    const auto xyz = n["xyz"].as<std::vector<double>>();
    const auto rpy = n["rpy"].as<std::vector<double>>();
    if (xyz.size() != 3 || rpy.size() != 3)
      throw std::runtime_error(path + ": '" + key + "' xyz and rpy need 3 numbers each");
    return makeIsometry(xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]);
  } catch (const YAML::Exception&) {
    throw std::runtime_error(path + ": '" + key + "' must be {xyz: [x, y, z], rpy: [r, p, y]}");
  }
}

void writeXyzRpy(std::ostream& o, const std::string& key, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d t = T.translation(), r = rpyOf(T.rotation());
  o << key << ": {xyz: [" << t.x() << ", " << t.y() << ", " << t.z() << "], rpy: [" << r.x() << ", "
    << r.y() << ", " << r.z() << "]}\n";
}

}  // namespace

HeadGeometry loadHeadYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open head geometry file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML: " + e.what());
  }
  rejectDuplicateKeys(root, path);
  if (!root.IsMap())
    throw std::runtime_error(path +
                             ": expected a mapping (base_to_ptu, pan_to_tilt, "
                             "tilt_to_left_optical, baseline)");
  try {
    HeadGeometry h;
    h.base_to_ptu = readXyzRpy(root, "base_to_ptu", path);
    h.pan_to_tilt = readXyzRpy(root, "pan_to_tilt", path);
    h.tilt_to_left_optical = readXyzRpy(root, "tilt_to_left_optical", path);
    try {
      h.baseline = root["baseline"].as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": missing or bad 'baseline' [m]");
    }
    try {
      h.validate();
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
    return h;
  } catch (const YAML::Exception& e) {
    // A value of the wrong shape (found by calibration_fuzzer).
    throw std::runtime_error(path + ": " + e.what());
  }
}

void saveHeadYaml(const std::string& path, const HeadGeometry& h) {
  std::ostringstream o;
  o << std::setprecision(10);
  o << "# Stereo head on the pan-tilt unit (see include/edgeloc/core/head.h). Metres, radians.\n";
  writeXyzRpy(o, "base_to_ptu", h.base_to_ptu);
  writeXyzRpy(o, "pan_to_tilt", h.pan_to_tilt);
  writeXyzRpy(o, "tilt_to_left_optical", h.tilt_to_left_optical);
  o << "baseline: " << h.baseline << "\n";
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write head geometry file");
  f << o.str();
}

}  // namespace edgeloc
