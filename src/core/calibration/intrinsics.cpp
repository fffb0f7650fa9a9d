#include "edgeloc/core/calibration/intrinsics.h"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpXmlParserCamera.h>
#include <visp3/vision/vpCalibration.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/geometry.h"
#include "internal.h"

namespace edgeloc {
namespace calib {

CameraInfo cameraInfoFromVisp(const VispCamera& cam, int width, int height,
                              const std::string& name) {
  CameraInfo c;
  c.camera_name = name;
  c.width = width;
  c.height = height;
  c.distortion_model = "plumb_bob";
  c.D = {cam.with_distortion ? cam.kud : 0.0, 0.0, 0.0, 0.0, 0.0};
  c.K << cam.px, 0, cam.u0, 0, cam.py, cam.v0, 0, 0, 1;
  c.R.setIdentity();
  c.P.setZero();
  c.P.leftCols<3>() = c.K;
  return c;
}

Eigen::Vector2d projectVisp(const VispCamera& cam, const Eigen::Vector3d& p) {
  vpCameraParameters c;
  if (cam.with_distortion)
    c.initPersProjWithDistortion(cam.px, cam.py, cam.u0, cam.v0, cam.kud, cam.kdu);
  else
    c.initPersProjWithoutDistortion(cam.px, cam.py, cam.u0, cam.v0);
  double u = 0, v = 0;
  vpMeterPixelConversion::convertPoint(c, p.x() / p.z(), p.y() / p.z(), u, v);
  return Eigen::Vector2d(u, v);
}

Eigen::Vector2d projectPlumbBob(const CameraInfo& info, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  const auto& D = info.D;
  if (D.size() > 0) k1 = D[0];
  if (D.size() > 1) k2 = D[1];
  if (D.size() > 2) p1 = D[2];
  if (D.size() > 3) p2 = D[3];
  if (D.size() > 4) k3 = D[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  const auto& K = info.K;
  return Eigen::Vector2d(K(0, 0) * xd + K(0, 1) * yd + K(0, 2), K(1, 1) * yd + K(1, 2));
}

FinalModel parseFinalModel(const std::string& s) {
  if (s == "none") return FinalModel::None;
  if (s == "visp") return FinalModel::VispRadial;
  if (s == "plumb_bob") return FinalModel::PlumbBob;
  throw std::invalid_argument("model: '" + s + "' is not 'none', 'visp' or 'plumb_bob'");
}

void IntrinsicsOptions::validate() const {
  if (init_focal_px < 0) throw std::invalid_argument("intrinsics.init_focal_px: must be >= 0");
  if (!(outlier_factor > 1.0))
    throw std::invalid_argument("intrinsics.outlier_factor: must be > 1");
  if (outlier_min_px < 0) throw std::invalid_argument("intrinsics.outlier_min_px: must be >= 0");
  if (min_images < 2) throw std::invalid_argument("intrinsics.min_images: must be >= 2");
  if (min_coverage < 0 || min_coverage > 1)
    throw std::invalid_argument("intrinsics.min_coverage: must be in [0, 1]");
  if (min_tilt_deg < 0 || min_tilt_deg > 90)
    throw std::invalid_argument("intrinsics.min_tilt_deg: must be in [0, 90] deg");
}

double viewRms(const View& v, const CameraInfo& cam, const Eigen::Isometry3d& T) {
  double s = 0;
  for (size_t i = 0; i < v.image_points.size(); ++i)
    s += (projectPlumbBob(cam, T * v.object_points[i]) - v.image_points[i]).squaredNorm();
  return v.image_points.empty() ? 0.0 : std::sqrt(s / v.image_points.size());
}

namespace {

VispCamera fromVp(const vpCameraParameters& c) {
  VispCamera v;
  v.px = c.get_px();
  v.py = c.get_py();
  v.u0 = c.get_u0();
  v.v0 = c.get_v0();
  v.with_distortion = c.get_projModel() == vpCameraParameters::perspectiveProjWithDistortion;
  v.kud = v.with_distortion ? c.get_kud() : 0.0;
  v.kdu = v.with_distortion ? c.get_kdu() : 0.0;
  return v;
}

double rmsOf(const std::vector<double>& per_view_rms, const std::vector<View>& views) {
  double s = 0;
  size_t n = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    s += per_view_rms[i] * per_view_rms[i] * views[i].image_points.size();
    n += views[i].image_points.size();
  }
  return n ? std::sqrt(s / n) : 0.0;
}

struct StageOutput {
  VispCamera visp_nodist, visp;
  double rms_visp_nodist = 0, rms_visp = 0, rms = 0;
  CameraInfo camera;
  std::vector<double> view_rms, view_rms_visp;
  std::vector<Eigen::Isometry3d> poses;
};

StageOutput runStages(const std::vector<View>& views, const IntrinsicsOptions& opts) {
  StageOutput out;
  const int w = views[0].width, h = views[0].height;
  // --- ViSP: per-image init (pose + VVS), then multi-image VVS without / with distortion.
  vpCameraParameters cam;
  const double f0 = opts.init_focal_px > 0 ? opts.init_focal_px : static_cast<double>(w);
  cam.initPersProjWithoutDistortion(f0, f0, 0.5 * (w - 1), 0.5 * (h - 1));
  vpCalibration::setLambda(0.5);
  std::vector<vpCalibration> table;
  for (const View& v : views) {
    vpCalibration c;
    c.clearPoint();
    for (size_t i = 0; i < v.image_points.size(); ++i) {
      vpImagePoint ip(v.image_points[i].y(), v.image_points[i].x());
      c.addPoint(v.object_points[i].x(), v.object_points[i].y(), v.object_points[i].z(), ip);
    }
    vpHomogeneousMatrix cMo;
    vpCameraParameters cam_i = cam;
    int ret = -1;
    try {
      ret = c.computeCalibration(vpCalibration::CALIB_VIRTUAL_VS, cMo, cam_i, false);
    } catch (const std::exception& e) {
      throw std::runtime_error(v.name + ": ViSP could not initialise the board pose (" + e.what() +
                               "); check the pattern size and --square");
    }
    if (ret != 0) throw std::runtime_error(v.name + ": ViSP could not initialise the board pose");
    if (std::isfinite(cam_i.get_px()) && cam_i.get_px() > 0) cam = cam_i;
    table.push_back(c);
  }
  double err = 0;
  try {
    if (vpCalibration::computeCalibrationMulti(vpCalibration::CALIB_VIRTUAL_VS, table, cam, err,
                                               false) != 0)
      throw std::runtime_error("ViSP multi-image calibration (no distortion) failed");
    out.visp_nodist = fromVp(cam);
    out.rms_visp_nodist = err;
    if (vpCalibration::computeCalibrationMulti(vpCalibration::CALIB_VIRTUAL_VS_DIST, table, cam,
                                               err, false) != 0)
      throw std::runtime_error("ViSP multi-image calibration (with distortion) failed");
  } catch (const vpException& e) {
    throw std::runtime_error(std::string("ViSP calibration failed: ") + e.what());
  }
  out.visp = fromVp(cam);
  out.rms_visp = err;
  const CameraInfo visp_info = cameraInfoFromVisp(out.visp, w, h);
  std::vector<Eigen::Isometry3d> visp_poses;
  for (size_t k = 0; k < views.size(); ++k) {
    visp_poses.push_back(isoFromVp(table[k].cMo_dist));
    out.view_rms_visp.push_back(viewRms(views[k], visp_info, visp_poses.back()));
  }

  if (opts.model == FinalModel::None) {
    out.camera = cameraInfoFromVisp(out.visp_nodist, w, h);
    for (size_t k = 0; k < views.size(); ++k) {
      out.poses.push_back(isoFromVp(table[k].cMo));
      out.view_rms.push_back(viewRms(views[k], out.camera, out.poses.back()));
    }
  } else if (opts.model == FinalModel::VispRadial) {
    out.camera = visp_info;
    out.poses = visp_poses;
    out.view_rms = out.view_rms_visp;
  } else {
    // --- Full plumb_bob refinement (OpenCV's LM) starting from ViSP's intrinsics.
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    toCv(views, obj, img);
    cv::Mat K, D = cv::Mat::zeros(5, 1, CV_64F);
    cv::eigen2cv(visp_info.K, K);
    D.at<double>(0) = out.visp.kud;
    std::vector<cv::Mat> rvecs, tvecs;
    cv::calibrateCamera(
        obj, img, cv::Size(w, h), K, D, rvecs, tvecs, cv::CALIB_USE_INTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, DBL_EPSILON));
    out.camera = visp_info;
    cv::cv2eigen(K, out.camera.K);
    out.camera.D.assign(5, 0.0);
    for (int i = 0; i < 5; ++i) out.camera.D[i] = D.at<double>(i);
    out.camera.P.setZero();
    out.camera.P.leftCols<3>() = out.camera.K;
    for (size_t k = 0; k < views.size(); ++k) {
      out.poses.push_back(isoFromRt(rvecs[k], tvecs[k]));
      out.view_rms.push_back(viewRms(views[k], out.camera, out.poses.back()));
    }
  }
  out.rms = rmsOf(out.view_rms, views);
  return out;
}

}  // namespace

IntrinsicsResult calibrateIntrinsics(const std::vector<View>& views,
                                     const IntrinsicsOptions& opts) {
  opts.validate();
  if (static_cast<int>(views.size()) < opts.min_images)
    throw std::runtime_error("intrinsics: " + std::to_string(views.size()) +
                             " usable views, need at least " + std::to_string(opts.min_images) +
                             "; add images where the whole board is visible");
  for (const View& v : views) {
    if (v.width != views[0].width || v.height != views[0].height)
      throw std::runtime_error(
          v.name + ": image is " + std::to_string(v.width) + "x" + std::to_string(v.height) +
          " but " + views[0].name + " is " + std::to_string(views[0].width) + "x" +
          std::to_string(views[0].height) + "; all images of one camera must have the same size");
    if (v.image_points.size() != v.object_points.size() || v.image_points.size() < 4)
      throw std::runtime_error(v.name + ": needs >= 4 matched image/board points");
  }
  IntrinsicsResult r;
  StageOutput s = runStages(views, opts);
  r.rms_all_px = s.rms;
  for (size_t k = 0; k < views.size(); ++k) {
    ImageResidual ir;
    ir.name = views[k].name;
    r.per_image.push_back(ir);
  }
  std::vector<size_t> used;
  for (size_t k = 0; k < views.size(); ++k) used.push_back(k);
  if (opts.reject_outliers) {
    std::vector<double> sorted = s.view_rms;
    std::sort(sorted.begin(), sorted.end());
    const double med = sorted[sorted.size() / 2];
    const double thr = std::max(opts.outlier_factor * med, opts.outlier_min_px);
    std::vector<size_t> keep;
    for (size_t k = 0; k < views.size(); ++k)
      if (s.view_rms[k] <= thr) keep.push_back(k);
    if (keep.size() < views.size() && static_cast<int>(keep.size()) >= opts.min_images) {
      std::vector<View> sub;
      for (size_t k : keep) sub.push_back(views[k]);
      for (size_t k = 0; k < views.size(); ++k)
        if (s.view_rms[k] > thr) {
          r.per_image[k].rejected = true;
          r.per_image[k].rms_px = s.view_rms[k];
          r.per_image[k].rms_visp_px = s.view_rms_visp[k];
          r.per_image[k].cam_T_board = s.poses[k];
          char buf[64];
          std::snprintf(buf, sizeof buf, " (%.3f px > %.3f px)", s.view_rms[k], thr);
          r.rejected.push_back(views[k].name + buf);
        }
      s = runStages(sub, opts);
      used = keep;
    }
  }
  for (size_t j = 0; j < used.size(); ++j) {
    ImageResidual& ir = r.per_image[used[j]];
    ir.rms_px = s.view_rms[j];
    ir.rms_visp_px = s.view_rms_visp[j];
    ir.cam_T_board = s.poses[j];
  }
  r.camera = s.camera;
  r.visp_nodist = s.visp_nodist;
  r.visp = s.visp;
  r.rms_visp_nodist_px = s.rms_visp_nodist;
  r.rms_visp_px = s.rms_visp;
  r.rms_px = s.rms;
  r.images_used = static_cast<int>(used.size());

  // Coverage of the image by the boards (convex hulls on a coarse mask) and board tilt.
  const int w = views[0].width, h = views[0].height, cell = 8;
  cv::Mat mask = cv::Mat::zeros((h + cell - 1) / cell, (w + cell - 1) / cell, CV_8U);
  for (size_t k : used) {
    std::vector<cv::Point> pts, hull;
    for (const auto& p : views[k].image_points)
      pts.emplace_back(static_cast<int>(p.x() / cell), static_cast<int>(p.y() / cell));
    cv::convexHull(pts, hull);
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  }
  r.coverage = static_cast<double>(cv::countNonZero(mask)) / mask.total();
  for (auto& ir : r.per_image) {
    const Eigen::Vector3d n = ir.cam_T_board.linear().col(2);
    ir.tilt_deg = rad2deg(std::acos(std::min(1.0, std::abs(n.z()))));
    if (!ir.rejected) r.max_tilt_deg = std::max(r.max_tilt_deg, ir.tilt_deg);
  }
  char buf[256];
  if (r.coverage < opts.min_coverage) {
    std::snprintf(buf, sizeof buf,
                  "the boards cover only %.0f%% of the image; add views with the board near the "
                  "image corners and edges (distortion is weakly constrained there)",
                  100 * r.coverage);
    r.warnings.push_back(buf);
  }
  if (r.max_tilt_deg < opts.min_tilt_deg) {
    std::snprintf(
        buf, sizeof buf,
        "the views lack tilt (largest board tilt %.1f deg < %.1f deg); add views with the "
        "board turned 20-45 deg about its horizontal and vertical axes (focal length and "
        "principal point are poorly separated otherwise)",
        r.max_tilt_deg, opts.min_tilt_deg);
    r.warnings.push_back(buf);
  }
  return r;
}

void saveVispCameraXml(const std::string& path, const IntrinsicsResult& r,
                       const std::string& camera_name) {
  std::remove(path.c_str());
  vpXmlParserCamera xml;
  vpCameraParameters c0, c1;
  c0.initPersProjWithoutDistortion(r.visp_nodist.px, r.visp_nodist.py, r.visp_nodist.u0,
                                   r.visp_nodist.v0);
  c1.initPersProjWithDistortion(r.visp.px, r.visp.py, r.visp.u0, r.visp.v0, r.visp.kud, r.visp.kdu);
  const unsigned w = static_cast<unsigned>(r.camera.width),
                 h = static_cast<unsigned>(r.camera.height);
  const bool ok = silenced([&] {
    return xml.save(c0, path, camera_name, w, h) == vpXmlParserCamera::SEQUENCE_OK &&
           xml.save(c1, path, camera_name, w, h) == vpXmlParserCamera::SEQUENCE_OK;
  });
  if (!ok) throw std::runtime_error(path + ": cannot write ViSP camera XML");
}

CameraInfo loadIntrinsics(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "yaml" || ext == "yml") {
    CameraInfo c = loadCameraInfoYaml(path);
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
    // The calibration tools undistort with OpenCV's pinhole model (plumb_bob, and
    // rational_polynomial with 8 coefficients); a fisheye model would be silently misread.
    if (c.distortion_model != "plumb_bob" && c.distortion_model != "rational_polynomial")
      throw std::runtime_error(path + ": distortion_model '" + c.distortion_model +
                               "' is not supported by the calibration tools (plumb_bob or "
                               "rational_polynomial; calibrate the camera with "
                               "calibrate_intrinsics, which writes plumb_bob)");
    return c;
  }
  if (ext != "xml")
    throw std::runtime_error(path + ": intrinsics must be a ViSP .xml or camera_info .yaml file");
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open intrinsics file");
  std::stringstream ss;
  ss << f.rdbuf();
  // vpXmlParserCamera needs the camera's name: take the first <camera><name>.
  const std::string text = ss.str();
  const auto cam_tag = text.find("<camera>");
  const auto n0 = text.find("<name>", cam_tag == std::string::npos ? 0 : cam_tag);
  const auto n1 = text.find("</name>", n0);
  if (cam_tag == std::string::npos || n0 == std::string::npos || n1 == std::string::npos)
    throw std::runtime_error(path + ": no <camera><name> element (not a ViSP camera XML file?)");
  std::string name = text.substr(n0 + 6, n1 - n0 - 6);
  name.erase(0, name.find_first_not_of(" \t\n"));
  name.erase(name.find_last_not_of(" \t\n") + 1);
  vpXmlParserCamera xml;
  vpCameraParameters cam;
  const bool ok = silenced([&] {
    return xml.parse(cam, path, name, vpCameraParameters::perspectiveProjWithDistortion) ==
               vpXmlParserCamera::SEQUENCE_OK ||
           xml.parse(cam, path, name, vpCameraParameters::perspectiveProjWithoutDistortion) ==
               vpXmlParserCamera::SEQUENCE_OK;
  });
  if (!ok)
    throw std::runtime_error(path +
                             ": no camera model found (expected ViSP's <camera><model> with "
                             "px, py, u0, v0)");
  const VispCamera v = fromVp(cam);
  return cameraInfoFromVisp(v, static_cast<int>(xml.getWidth()), static_cast<int>(xml.getHeight()),
                            xml.getCameraName().empty() ? "camera" : xml.getCameraName());
}

}  // namespace calib
}  // namespace edgeloc
