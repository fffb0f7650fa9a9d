#include "edgeloc/core/calibration/wheel_eye.h"

#include <fcntl.h>
#include <unistd.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpHandEyeCalibration.h>
#include <visp3/vision/vpPose.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/calibration/intrinsics.h"
#include "edgeloc/core/calibration/stereo.h"
#include "edgeloc/core/geometry.h"
#include "internal.h"

#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {
namespace calib {

void WheelEyeOptions::validate() const {
  if (min_stations < 3) throw std::invalid_argument("wheel_eye.min_stations: must be >= 3");
  if (!(min_motion_deg > 0) || min_motion_deg > 90)
    throw std::invalid_argument("wheel_eye.min_motion_deg: must be in (0, 90] deg");
  if (!(min_axis_spread_deg > 0) || min_axis_spread_deg > 90)
    throw std::invalid_argument("wheel_eye.min_axis_spread_deg: must be in (0, 90] deg");
}

Eigen::Vector3d thetaU(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

MotionCheck checkMotion(const std::vector<WheelEyeStation>& st, const WheelEyeOptions& opts) {
  opts.validate();
  MotionCheck m;
  std::ostringstream msg;
  if (static_cast<int>(st.size()) < opts.min_stations) {
    msg << st.size() << " stations, need at least " << opts.min_stations
        << " with rotations about two different axes (e.g. pan and tilt)";
    m.message = msg.str();
    return m;
  }
  // Rotation axes of the relative motions B_ij (in the effector frame of station i).
  std::vector<Eigen::Vector3d> axes;
  for (size_t i = 0; i < st.size(); ++i)
    for (size_t j = i + 1; j < st.size(); ++j) {
      const Eigen::Matrix3d B =
          st[i].base_T_effector.linear().transpose() * st[j].base_T_effector.linear();
      const Eigen::AngleAxisd aa(B);
      if (rad2deg(aa.angle()) >= opts.min_motion_deg) axes.push_back(aa.axis());
    }
  m.motions_with_axis = static_cast<int>(axes.size());
  double spread = 0;
  Eigen::Vector3d a0 = axes.empty() ? Eigen::Vector3d::UnitZ() : axes[0];
  for (size_t i = 0; i < axes.size(); ++i)
    for (size_t j = i + 1; j < axes.size(); ++j)
      spread = std::max(spread, std::acos(std::min(1.0, std::abs(axes[i].dot(axes[j])))));
  m.axis_spread_deg = rad2deg(spread);
  if (axes.size() < 2) {
    msg << "only " << axes.size() << " station pairs rotate by more than " << opts.min_motion_deg
        << " deg; move the pan-tilt unit further between stations (pan and tilt)";
    m.message = msg.str();
    return m;
  }
  if (m.axis_spread_deg < opts.min_axis_spread_deg) {
    msg << std::setprecision(3) << "degenerate motion: all " << axes.size()
        << " relative rotations turn about one axis (effector frame [" << a0.x() << " " << a0.y()
        << " " << a0.z() << "], spread " << m.axis_spread_deg << " deg < "
        << opts.min_axis_spread_deg
        << " deg): a rotation about it and the camera offset along it are unobservable. "
           "Turning in place or panning alone is not enough: add stations at different tilt "
           "angles (e.g. tilt -0.3, 0, +0.3 rad at several pan angles)";
    m.message = msg.str();
    return m;
  }
  m.ok = true;
  return m;
}

int resolveBoardFlips(std::vector<WheelEyeStation>& st) {
  int flips = 0;
  for (size_t j = 1; j < st.size(); ++j) {
    const Eigen::Vector3d c = st[j].board_center;
    Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
    F.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).matrix();
    F.translation() = Eigen::Vector3d(2 * c.x(), 2 * c.y(), 0.0);
    const Eigen::Isometry3d flipped = st[j].cam_T_board * F;
    // Compare with the station most likely to be right: the first one.
    const double b = Eigen::AngleAxisd(st[0].base_T_effector.linear().transpose() *
                                       st[j].base_T_effector.linear())
                         .angle();
    const double a0 =
        Eigen::AngleAxisd(st[0].cam_T_board.linear() * st[j].cam_T_board.linear().transpose())
            .angle();
    const double a1 =
        Eigen::AngleAxisd(st[0].cam_T_board.linear() * flipped.linear().transpose()).angle();
    if (std::abs(a1 - b) < std::abs(a0 - b)) {
      st[j].cam_T_board = flipped;
      for (auto& P : st[j].object_points) P = F * P;
      ++flips;
    }
  }
  return flips;
}

namespace {

Eigen::Isometry3d expPose(const Eigen::Matrix<double, 6, 1>& d) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = d.head<3>();
  if (w.norm() > 0) T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).matrix();
  T.translation() = d.tail<3>();
  return T;
}

/// Joint LM on X and W = base_T_board: residuals project((B_i X)^-1 W P) - uv.
double refineReprojection(const std::vector<WheelEyeStation>& st, const CameraInfo& cam,
                          Eigen::Isometry3d& X, Eigen::Isometry3d& W) {
  size_t n = 0;
  for (const auto& s : st) n += 2 * s.image_points.size();
  auto residuals = [&](const Eigen::Isometry3d& Xc, const Eigen::Isometry3d& Wc) {
    Eigen::VectorXd r(n);
    size_t k = 0;
    for (const auto& s : st) {
      const Eigen::Isometry3d cMo = (s.base_T_effector * Xc).inverse() * Wc;
      for (size_t i = 0; i < s.image_points.size(); ++i) {
        const Eigen::Vector3d pc = cMo * s.object_points[i];
        const Eigen::Vector2d e =
            (pc.z() > 1e-6 ? projectPlumbBob(cam, pc) : Eigen::Vector2d(1e6, 1e6)) -
            s.image_points[i];
        r(k++) = e.x();
        r(k++) = e.y();
      }
    }
    return r;
  };
  auto apply = [&](const Eigen::Matrix<double, 12, 1>& d, Eigen::Isometry3d& Xo,
                   Eigen::Isometry3d& Wo) {
    Xo = X * expPose(d.head<6>());
    Wo = W * expPose(d.tail<6>());
  };
  Eigen::VectorXd r = residuals(X, W);
  double cost = r.squaredNorm(), lambda = 1e-3;
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd J(n, 12);
    for (int j = 0; j < 12; ++j) {
      Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
      const double h = 1e-7;
      d(j) = h;
      Eigen::Isometry3d Xp, Wp, Xm, Wm;
      apply(d, Xp, Wp);
      apply(-d, Xm, Wm);
      J.col(j) = (residuals(Xp, Wp) - residuals(Xm, Wm)) / (2 * h);
    }
    const Eigen::Matrix<double, 12, 12> H = J.transpose() * J;
    const Eigen::Matrix<double, 12, 1> g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, 12, 12> A = H;
      A.diagonal() *= 1 + lambda;
      const Eigen::Matrix<double, 12, 1> d = -A.ldlt().solve(g);
      Eigen::Isometry3d Xn, Wn;
      apply(d, Xn, Wn);
      const Eigen::VectorXd rn = residuals(Xn, Wn);
      if (rn.squaredNorm() < cost) {
        improved = true;
        const double rel = (cost - rn.squaredNorm()) / cost;
        X = Xn;
        W = Wn;
        r = rn;
        cost = rn.squaredNorm();
        lambda = std::max(1e-9, lambda / 10);
        if (rel < 1e-12) return std::sqrt(cost / (n / 2));
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return std::sqrt(cost / (n / 2));
}

}  // namespace

WheelEyeResult calibrateWheelEye(const std::vector<WheelEyeStation>& st_in,
                                 const WheelEyeOptions& opts, const CameraInfo* camera) {
  WheelEyeResult r;
  std::vector<WheelEyeStation> st = st_in;
  r.board_flips = resolveBoardFlips(st);
  r.motion = checkMotion(st, opts);
  if (!r.motion.ok) throw std::runtime_error("wheel-eye: " + r.motion.message);
  std::vector<vpHomogeneousMatrix> cMo, rMe;
  for (const auto& s : st) {
    cMo.push_back(vpFromIso(s.cam_T_board));
    rMe.push_back(vpFromIso(s.base_T_effector));
  }
  vpHomogeneousMatrix eMc;
  const int ret = silenced([&] { return vpHandEyeCalibration::calibrate(cMo, rMe, eMc); });
  if (ret == -1)
    throw std::runtime_error(
        "wheel-eye: ViSP's solver found the system rank deficient; add stations with larger "
        "pan and tilt motions");
  if (ret != 0) throw std::runtime_error("wheel-eye: ViSP's hand-eye solver did not converge");
  r.effector_T_cam = isoFromVp(eMc);
  r.effector_T_cam_visp = r.effector_T_cam;
  bool have_points = camera != nullptr && camera->isCalibrated();
  for (const auto& s : st)
    have_points = have_points && s.image_points.size() >= 4 &&
                  s.image_points.size() == s.object_points.size();
  if (opts.refine_reprojection && have_points) {
    std::vector<Eigen::Matrix3d> Rs0;
    Eigen::Vector3d t0 = Eigen::Vector3d::Zero();
    for (const auto& s : st) {
      const Eigen::Isometry3d W = s.base_T_effector * r.effector_T_cam * s.cam_T_board;
      Rs0.push_back(W.linear());
      t0 += W.translation() / st.size();
    }
    Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
    W.linear() = meanRotation(Rs0);
    W.translation() = t0;
    Eigen::Isometry3d X = r.effector_T_cam;
    r.reprojection_rms_px = refineReprojection(st, *camera, X, W);
    r.effector_T_cam = X;
    r.refined = true;
  }
  // Residuals: the fixed board seen from the base at each station, against their mean.
  std::vector<Eigen::Isometry3d> rMo;
  std::vector<Eigen::Matrix3d> Rs;
  Eigen::Vector3d tsum = Eigen::Vector3d::Zero();
  for (const auto& s : st) {
    rMo.push_back(s.base_T_effector * r.effector_T_cam * s.cam_T_board);
    Rs.push_back(rMo.back().linear());
    tsum += rMo.back().translation();
  }
  r.base_T_board.linear() = meanRotation(Rs);
  r.base_T_board.translation() = tsum / st.size();
  for (size_t i = 0; i < st.size(); ++i) {
    StationResidual sr;
    sr.name = st[i].name;
    sr.rot_deg = rad2deg(rotationAngle(r.base_T_board.linear(), rMo[i].linear()));
    sr.trans_mm = 1e3 * (rMo[i].translation() - r.base_T_board.translation()).norm();
    r.residual_rotation_deg += sr.rot_deg / st.size();
    r.residual_translation_mm += sr.trans_mm / st.size();
    r.residuals.push_back(sr);
  }
  r.stations_used = static_cast<int>(st.size());
  return r;
}

Eigen::Isometry3d estimateBoardPose(const View& view, const CameraInfo& cam) {
  if (view.image_points.size() != view.object_points.size() || view.image_points.size() < 4)
    throw std::runtime_error(view.name + ": needs >= 4 matched board points for a pose");
  std::vector<cv::Point2d> px, xn;
  for (const auto& p : view.image_points) px.emplace_back(p.x(), p.y());
  cv::Mat K, D(cam.D, true);
  cv::eigen2cv(cam.K, K);
  cv::undistortPoints(px, xn, K, D.reshape(1, 1));
  vpPose pose;
  for (size_t i = 0; i < xn.size(); ++i) {
    vpPoint P(view.object_points[i].x(), view.object_points[i].y(), view.object_points[i].z());
    P.set_x(xn[i].x);
    P.set_y(xn[i].y);
    pose.addPoint(P);
  }
  vpHomogeneousMatrix best;
  double best_res = std::numeric_limits<double>::infinity();
  for (auto method : {vpPose::DEMENTHON, vpPose::LAGRANGE}) {
    try {
      vpHomogeneousMatrix M;
      if (pose.computePose(method, M)) {
        const double res = pose.computeResidual(M);
        if (res < best_res) {
          best_res = res;
          best = M;
        }
      }
    } catch (const vpException&) {
    }
  }
  if (!std::isfinite(best_res))
    throw std::runtime_error(view.name + ": board pose failed (Dementhon and Lagrange)");
  try {
    pose.computePose(vpPose::VIRTUAL_VS, best);
  } catch (const vpException& e) {
    throw std::runtime_error(view.name + ": board pose refinement failed: " + e.what());
  }
  return isoFromVp(best);
}

std::vector<PanTiltRecord> loadPanTiltFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open pan-tilt pose file");
  std::string dir;
  const auto slash = path.find_last_of('/');
  if (slash != std::string::npos) dir = path.substr(0, slash + 1);
  std::vector<PanTiltRecord> out;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    std::istringstream is(line);
    std::string image, extra;
    if (!(is >> image)) continue;
    PanTiltRecord rec;
    rec.line = n;
    const std::string where = path + ":" + std::to_string(n) + ": ";
    if (!(is >> rec.pan >> rec.tilt) || (is >> extra))
      throw std::runtime_error(where + "expected '<image> <pan> <tilt>' with angles in rad, got '" +
                               line + "'");
    if (!std::isfinite(rec.pan) || !std::isfinite(rec.tilt) || std::abs(rec.pan) > 2 * kPi ||
        std::abs(rec.tilt) > kPi / 2)
      throw std::runtime_error(where + "pan must be in [-2pi, 2pi] and tilt in [-pi/2, pi/2] rad " +
                               "(degrees given?), got '" + line + "'");
    rec.image = (image[0] == '/' ? "" : dir) + image;
    out.push_back(rec);
  }
  if (out.empty()) throw std::runtime_error(path + ": no '<image> <pan> <tilt>' line found");
  return out;
}

Eigen::Isometry3d loadVispPoseYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open pose file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML: " + e.what());
  }
  rejectDuplicateKeys(root, path);
  if (!root.IsMap())
    throw std::runtime_error(path + ": expected a mapping (a vpPoseVector: rows, cols, data)");
  try {
    const YAML::Node data = root["data"];
    if (!data || !data.IsSequence() || data.size() != 6)
      throw std::runtime_error(path +
                               ": expected a vpPoseVector (rows: 6, cols: 1, data: 6 values: t [m] "
                               "then theta-u [rad])");
    double v[6];
    try {
      for (int i = 0; i < 6; ++i)
        v[i] = data[i].IsSequence() ? data[i][0].as<double>() : data[i].as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": 'data' values must be numbers");
    }
    for (double x : v)
      if (!std::isfinite(x)) throw std::runtime_error(path + ": 'data' values must be finite");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d tu(v[3], v[4], v[5]);
    if (tu.norm() > 1e-15) T.linear() = Eigen::AngleAxisd(tu.norm(), tu.normalized()).matrix();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return T;
  } catch (const YAML::Exception& e) {
    // A value of the wrong shape (found by calibration_fuzzer).
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::string urdfJointSnippet(const Eigen::Isometry3d& X, const std::string& parent,
                             const std::string& child) {
  const Eigen::Vector3d t = X.translation(), rpy = rpyOf(X.linear());
  std::ostringstream o;
  o << std::setprecision(9);
  o << "<!-- wheel-eye calibration (calibrate_wheel_eye): " << parent << " -> " << child << " -->\n"
    << "<joint name=\"" << parent << "_to_" << child << "\" type=\"fixed\">\n"
    << "  <parent link=\"" << parent << "\"/>\n"
    << "  <child link=\"" << child << "\"/>\n"
    << "  <origin xyz=\"" << t.x() << " " << t.y() << " " << t.z() << "\" rpy=\"" << rpy.x() << " "
    << rpy.y() << " " << rpy.z() << "\"/>\n"
    << "</joint>\n";
  return o.str();
}

std::vector<WheelEyeStation> generateSyntheticWheelEye(const SyntheticWheelEyeOptions& o) {
  o.board.validate();
  o.head.validate();
  if (o.pixel_noise < 0) throw std::invalid_argument("synthetic.pixel_noise: must be >= 0");
  CameraInfo cam = o.camera;
  if (!cam.isCalibrated()) {
    cam.width = 640;
    cam.height = 480;
    cam.K << 525, 0, 319.5, 0, 525, 239.5, 0, 0, 1;
    cam.D.assign(5, 0.0);
    cam.P.leftCols<3>() = cam.K;
  }
  Eigen::Isometry3d base_T_board = o.base_T_board;
  if (base_T_board.matrix().isIdentity()) {
    // Board 1.2 m ahead of the camera at pan = tilt = 0, facing it, centred on its axis.
    const Eigen::Isometry3d cam0 = o.head.baseToLeftOptical(0, 0);
    const double w = (o.board.cols - 1) * o.board.square, h = (o.board.rows - 1) * o.board.square;
    base_T_board = cam0 * Eigen::Translation3d(-w / 2, -h / 2, o.board_distance);
  }
  std::vector<Eigen::Vector2d> stations = o.pan_tilt;
  if (stations.empty())
    for (double pan : {-0.4, 0.0, 0.4})
      for (double tilt : {-0.3, 0.0, 0.3}) stations.emplace_back(pan, tilt);
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.pixel_noise);
  const auto obj = o.board.objectPoints();
  std::vector<WheelEyeStation> out;
  for (const auto& pt : stations) {
    const Eigen::Isometry3d cMo = o.head.baseToLeftOptical(pt.x(), pt.y()).inverse() * base_T_board;
    View v;
    char name[64];
    std::snprintf(name, sizeof name, "pan %.3f tilt %.3f", pt.x(), pt.y());
    v.name = name;
    v.width = cam.width;
    v.height = cam.height;
    bool visible = true;
    for (const auto& P : obj) {
      const Eigen::Vector3d pc = cMo * P;
      if (pc.z() <= 0.05) {
        visible = false;
        break;
      }
      Eigen::Vector2d uv = projectPlumbBob(cam, pc);
      uv += Eigen::Vector2d(noise(rng), noise(rng));
      if (uv.x() < 0 || uv.y() < 0 || uv.x() > cam.width - 1 || uv.y() > cam.height - 1) {
        visible = false;
        break;
      }
      v.image_points.push_back(uv);
    }
    if (!visible) continue;
    v.object_points = obj;
    WheelEyeStation s;
    s.name = v.name;
    s.base_T_effector = o.head.baseToTilt(pt.x(), pt.y());
    s.cam_T_board = estimateBoardPose(v, cam);
    s.board_center = 0.5 * (obj.front() + obj.back());
    s.image_points = v.image_points;
    s.object_points = v.object_points;
    out.push_back(s);
  }
  return out;
}

}  // namespace calib
}  // namespace edgeloc
