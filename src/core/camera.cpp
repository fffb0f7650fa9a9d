#include "edgeloc/core/camera.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {

bool CameraInfo::hasDistortion() const {
  for (double d : D)
    if (d != 0.0) return true;
  return false;
}

void CameraInfo::validate() const {
  if (width <= 0 || height <= 0) throw std::invalid_argument("camera_info: image size must be > 0");
  if (width > 100000 || height > 100000)
    throw std::invalid_argument("camera_info: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is impossible");
  if (!K.allFinite()) throw std::invalid_argument("camera_info: camera_matrix is not finite");
  if (!P.allFinite()) throw std::invalid_argument("camera_info: projection_matrix is not finite");
  if (!R.allFinite())
    throw std::invalid_argument("camera_info: rectification_matrix is not finite");
  for (double d : D)
    if (!std::isfinite(d))
      throw std::invalid_argument("camera_info: distortion_coefficients are not finite");
  if (!isCalibrated())
    throw std::invalid_argument("camera_info: camera_matrix is zero (uncalibrated)");
  if (P(0, 0) <= 0.0 || P(1, 1) <= 0.0)
    throw std::invalid_argument("camera_info: projection_matrix fx/fy must be > 0");
  if (distortion_model != "plumb_bob" && distortion_model != "rational_polynomial" &&
      distortion_model != "equidistant")
    throw std::invalid_argument("camera_info: unknown distortion_model '" + distortion_model + "'");
  const double det = R.determinant();
  if (std::abs(det - 1.0) > 1e-3)
    throw std::invalid_argument("camera_info: rectification_matrix is not a rotation");
}

namespace {

std::vector<double> readMatrix(const YAML::Node& root, const std::string& key, int rows, int cols,
                               const std::string& path) {
  const YAML::Node n = root[key];
  if (!n) throw std::runtime_error(path + ": missing key '" + key + "'");
  const YAML::Node data = n["data"];
  if (!data || !data.IsSequence())
    throw std::runtime_error(path + ": '" + key + "' has no 'data' sequence");
  if (n["rows"] && n["rows"].as<int>() != rows && rows > 0)
    throw std::runtime_error(path + ": '" + key + "' must have " + std::to_string(rows) + " rows");
  std::vector<double> v;
  try {
    for (const auto& x : data) v.push_back(x.as<double>());
  } catch (const YAML::Exception&) {
    throw std::runtime_error(path + ": '" + key + "' data must be numbers");
  }
  if (cols > 0 && static_cast<int>(v.size()) != rows * cols)
    throw std::runtime_error(path + ": '" + key + "' must have " + std::to_string(rows * cols) +
                             " values, has " + std::to_string(v.size()));
  return v;
}

void writeMatrix(std::ostream& o, const std::string& key, int rows, int cols,
                 const double* rowmajor, int n) {
  o << key << ":\n  rows: " << rows << "\n  cols: " << cols << "\n  data: [";
  for (int i = 0; i < n; ++i) o << (i ? ", " : "") << rowmajor[i];
  o << "]\n";
}

}  // namespace

CameraInfo loadCameraInfoYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open camera_info file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML: " + e.what());
  }
  rejectDuplicateKeys(root, path);
  if (!root.IsMap()) throw std::runtime_error(path + ": expected a mapping (a camera_info file)");
  try {
    CameraInfo c;
    try {
      if (!root["image_width"] || !root["image_height"])
        throw std::runtime_error(path + ": missing image_width / image_height");
      c.width = root["image_width"].as<int>();
      c.height = root["image_height"].as<int>();
      if (root["camera_name"]) c.camera_name = root["camera_name"].as<std::string>();
      if (root["distortion_model"]) c.distortion_model = root["distortion_model"].as<std::string>();
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path + ": bad image size or names: " + e.what());
    }
    const auto k = readMatrix(root, "camera_matrix", 3, 3, path);
    c.K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data());
    c.D = readMatrix(root, "distortion_coefficients", 1, -1, path);
    if (root["rectification_matrix"]) {
      const auto r = readMatrix(root, "rectification_matrix", 3, 3, path);
      c.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.data());
    }
    if (root["projection_matrix"]) {
      const auto p = readMatrix(root, "projection_matrix", 3, 4, path);
      c.P = Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(p.data());
    } else {
      c.P.leftCols<3>() = c.K;
    }
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
    return c;
  } catch (const YAML::Exception& e) {
    // A value of the wrong shape (found by calibration_fuzzer).
    throw std::runtime_error(path + ": " + e.what());
  }
}

void saveCameraInfoYaml(const std::string& path, const CameraInfo& c) {
  std::ostringstream o;
  o << std::setprecision(12);
  o << "image_width: " << c.width << "\nimage_height: " << c.height
    << "\ncamera_name: " << (c.camera_name.empty() ? "camera" : c.camera_name) << "\n";
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> K = c.K, R = c.R;
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> P = c.P;
  writeMatrix(o, "camera_matrix", 3, 3, K.data(), 9);
  o << "distortion_model: " << c.distortion_model << "\n";
  writeMatrix(o, "distortion_coefficients", 1, static_cast<int>(c.D.size()), c.D.data(),
              static_cast<int>(c.D.size()));
  writeMatrix(o, "rectification_matrix", 3, 3, R.data(), 9);
  writeMatrix(o, "projection_matrix", 3, 4, P.data(), 12);
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write camera_info file");
  f << o.str();
  if (!f) throw std::runtime_error(path + ": write failed");
}

StereoModel StereoModel::fromCameraInfos(const CameraInfo& l, const CameraInfo& r) {
  if (l.width != r.width || l.height != r.height)
    throw std::invalid_argument("stereo: left and right image sizes differ");
  const double tol = 1e-6 * std::max(1.0, l.P(0, 0));
  if (std::abs(l.P(0, 0) - r.P(0, 0)) > tol || std::abs(l.P(1, 1) - r.P(1, 1)) > tol ||
      std::abs(l.P(0, 2) - r.P(0, 2)) > tol || std::abs(l.P(1, 2) - r.P(1, 2)) > tol)
    throw std::invalid_argument(
        "stereo: left and right projection matrices differ in fx, fy, cx or cy: not a rectified "
        "pair (check the stereo calibration's P matrices)");
  StereoModel s;
  s.fx = l.P(0, 0);
  s.fy = l.P(1, 1);
  s.cx = l.P(0, 2);
  s.cy = l.P(1, 2);
  s.width = l.width;
  s.height = l.height;
  s.baseline = -(r.P(0, 3) - l.P(0, 3)) / s.fx;
  if (!(s.baseline > 0.0))
    throw std::invalid_argument(
        "stereo: right projection_matrix P[0][3] must be -fx * baseline < 0 (right camera on the "
        "left's +x side)");
  return s;
}

Eigen::Vector3d StereoModel::triangulate(double u, double v, double d) const {
  const double z = fx * baseline / d;
  return Eigen::Vector3d((u - cx) * z / fx, (v - cy) * z / fy, z);
}

}  // namespace edgeloc
