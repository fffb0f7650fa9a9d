#include "edgeloc/core/calibration/stereo.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <stdexcept>

#include "edgeloc/core/geometry.h"
#include "internal.h"

namespace edgeloc {
namespace calib {

void StereoOptions::validate() const {
  intrinsics.validate();
  if (!(outlier_factor > 1.0)) throw std::invalid_argument("stereo.outlier_factor: must be > 1");
  if (outlier_min_rot_deg < 0)
    throw std::invalid_argument("stereo.outlier_min_rot_deg: must be >= 0");
  if (outlier_min_trans_m < 0)
    throw std::invalid_argument("stereo.outlier_min_trans_m: must be >= 0");
  if (rectify_alpha < -1 || rectify_alpha > 1)
    throw std::invalid_argument("stereo.rectify_alpha: must be -1 (default) or in [0, 1]");
}

Eigen::Matrix3d meanRotation(const std::vector<Eigen::Matrix3d>& Rs) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& R : Rs) S += R;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

double rotationAngle(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle();
}

namespace {

Eigen::Isometry3d solvePose(const View& v, const CameraInfo& cam) {
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  toCv({v}, obj, img);
  cv::Mat K, D(cam.D), rvec, tvec;
  cv::eigen2cv(cam.K, K);
  if (!cv::solvePnP(obj[0], img[0], K, D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE))
    throw std::runtime_error(v.name + ": board pose failed");
  return isoFromRt(rvec, tvec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

StereoResult calibrateStereo(const std::vector<View>& left_in, const std::vector<View>& right_in,
                             const StereoOptions& opts) {
  opts.validate();
  if (left_in.size() != right_in.size())
    throw std::runtime_error("stereo: " + std::to_string(left_in.size()) + " left views but " +
                             std::to_string(right_in.size()) + " right views; pairs must match");
  std::vector<View> left = left_in, right = right_in;
  for (size_t i = 0; i < left.size(); ++i)
    if (left[i].image_points.size() != right[i].image_points.size())
      throw std::runtime_error("stereo: " + left[i].name + " and " + right[i].name +
                               " have different numbers of board points");
  StereoResult r;
  r.left_intrinsics = calibrateIntrinsics(left, opts.intrinsics);
  r.right_intrinsics = calibrateIntrinsics(right, opts.intrinsics);
  const CameraInfo& cl = r.left_intrinsics.camera;
  const CameraInfo& cr = r.right_intrinsics.camera;

  // Per pair: A = A2 A1^-1 (thesis A.2), left optical -> right optical.
  std::vector<Eigen::Isometry3d> A(left.size());
  for (size_t i = 0; i < left.size(); ++i) {
    PairResidual p;
    p.left = left[i].name;
    p.right = right[i].name;
    const Eigen::Isometry3d Tl = solvePose(left[i], cl);
    Eigen::Isometry3d Tr = solvePose(right[i], cr);
    A[i] = Tr * Tl.inverse();
    if (Eigen::AngleAxisd(A[i].linear()).angle() > kPi / 2) {
      // The two detections ordered the board differently (180 deg turn): reverse the right one.
      std::reverse(right[i].image_points.begin(), right[i].image_points.end());
      Tr = solvePose(right[i], cr);
      A[i] = Tr * Tl.inverse();
    }
    p.rejected =
        r.left_intrinsics.per_image[i].rejected || r.right_intrinsics.per_image[i].rejected;
    r.pairs.push_back(p);
  }
  // Robust mean: chordal rotation mean and component-wise median translation of the pairs not
  // rejected by the intrinsics, then reject pairs far from it and average again.
  auto meanOf = [&](const std::vector<size_t>& idx) {
    std::vector<Eigen::Matrix3d> Rs;
    std::vector<double> tx, ty, tz;
    for (size_t i : idx) {
      Rs.push_back(A[i].linear());
      tx.push_back(A[i].translation().x());
      ty.push_back(A[i].translation().y());
      tz.push_back(A[i].translation().z());
    }
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    M.linear() = meanRotation(Rs);
    M.translation() = Eigen::Vector3d(median(tx), median(ty), median(tz));
    return M;
  };
  std::vector<size_t> idx;
  for (size_t i = 0; i < A.size(); ++i)
    if (!r.pairs[i].rejected) idx.push_back(i);
  if (idx.size() < 2) throw std::runtime_error("stereo: fewer than 2 usable pairs");
  Eigen::Isometry3d M = meanOf(idx);
  std::vector<double> drot, dtr;
  for (size_t i : idx) {
    drot.push_back(rotationAngle(M.linear(), A[i].linear()));
    dtr.push_back((A[i].translation() - M.translation()).norm());
  }
  const double thr_rot =
      std::max(opts.outlier_factor * median(drot), deg2rad(opts.outlier_min_rot_deg));
  const double thr_tr = std::max(opts.outlier_factor * median(dtr), opts.outlier_min_trans_m);
  std::vector<size_t> inl;
  for (size_t k = 0; k < idx.size(); ++k) {
    if (drot[k] > thr_rot || dtr[k] > thr_tr) {
      r.pairs[idx[k]].rejected = true;
      char buf[160];
      std::snprintf(buf, sizeof buf, "pair %s / %s rejected: %.2f deg, %.1f mm from the mean",
                    baseName(r.pairs[idx[k]].left).c_str(), baseName(r.pairs[idx[k]].right).c_str(),
                    rad2deg(drot[k]), 1e3 * dtr[k]);
      r.warnings.push_back(buf);
    } else {
      inl.push_back(idx[k]);
    }
  }
  if (inl.size() < 2) throw std::runtime_error("stereo: fewer than 2 consistent pairs");
  M = meanOf(inl);
  r.right_T_left_mean = M;
  double s_rot = 0, s_tr = 0;
  for (size_t i = 0; i < A.size(); ++i) {
    r.pairs[i].rot_dev_deg = rad2deg(rotationAngle(M.linear(), A[i].linear()));
    r.pairs[i].trans_dev_mm = 1e3 * (A[i].translation() - M.translation()).norm();
  }
  for (size_t i : inl) {
    s_rot += std::pow(r.pairs[i].rot_dev_deg, 2);
    s_tr += std::pow(r.pairs[i].trans_dev_mm, 2);
  }
  r.spread_rot_deg = std::sqrt(s_rot / inl.size());
  r.spread_trans_mm = std::sqrt(s_tr / inl.size());
  r.pairs_used = static_cast<int>(inl.size());

  // Joint refinement of both cameras and the extrinsics (OpenCV's LM) from the robust mean.
  std::vector<View> lu, ru;
  for (size_t i : inl) {
    lu.push_back(left[i]);
    ru.push_back(right[i]);
  }
  std::vector<std::vector<cv::Point3f>> obj, obj2;
  std::vector<std::vector<cv::Point2f>> il, ir;
  toCv(lu, obj, il);
  toCv(ru, obj2, ir);
  cv::Mat K1, D1(cl.D, true), K2, D2(cr.D, true), Rm, T, E, F, per_view;
  cv::eigen2cv(cl.K, K1);
  cv::eigen2cv(cr.K, K2);
  D1 = D1.reshape(1, 1).clone();
  D2 = D2.reshape(1, 1).clone();
  Eigen::Matrix3d R0 = M.linear();
  cv::eigen2cv(R0, Rm);
  T = (cv::Mat_<double>(3, 1) << M.translation().x(), M.translation().y(), M.translation().z());
  const cv::Size size(cl.width, cl.height);
  int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_USE_EXTRINSIC_GUESS;
  if (!opts.joint_refine) flags = cv::CALIB_FIX_INTRINSIC | cv::CALIB_USE_EXTRINSIC_GUESS;
  if (opts.intrinsics.model != FinalModel::PlumbBob)
    flags |= cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
  if (opts.intrinsics.model == FinalModel::None) flags |= cv::CALIB_FIX_K1;
  r.rms_px = cv::stereoCalibrate(
      obj, il, ir, K1, D1, K2, D2, size, Rm, T, E, F, per_view, flags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10));
  Eigen::Matrix3d Rf;
  Eigen::Vector3d Tf;
  cv::cv2eigen(Rm, Rf);
  cv::cv2eigen(T, Tf);
  r.right_T_left.linear() = Rf;
  r.right_T_left.translation() = Tf;
  r.baseline_m = Tf.norm();
  r.rotation_deg = rad2deg(Eigen::AngleAxisd(Rf).angle());

  // Mean epipolar error as OpenCV's stereo_calib sample: per correspondence the distance of the
  // left point to the right point's epipolar line plus the converse, on undistorted points.
  CameraInfo fl = cl, fr = cr;
  cv::cv2eigen(K1, fl.K);
  cv::cv2eigen(K2, fr.K);
  fl.D.assign(D1.begin<double>(), D1.end<double>());
  fr.D.assign(D2.begin<double>(), D2.end<double>());
  double err_sum = 0;
  size_t n_sum = 0;
  for (size_t i = 0; i < left.size(); ++i) {
    std::vector<std::vector<cv::Point3f>> o;
    std::vector<std::vector<cv::Point2f>> pl, pr;
    toCv({left[i]}, o, pl);
    toCv({right[i]}, o, pr);
    std::vector<cv::Point2f> ul, ur;
    std::vector<cv::Vec3f> ll, lr;
    cv::undistortPoints(pl[0], ul, K1, D1, cv::noArray(), K1);
    cv::undistortPoints(pr[0], ur, K2, D2, cv::noArray(), K2);
    cv::computeCorrespondEpilines(ul, 1, F, ll);
    cv::computeCorrespondEpilines(ur, 2, F, lr);
    double e = 0;
    for (size_t j = 0; j < ul.size(); ++j)
      e += std::abs(ul[j].x * lr[j][0] + ul[j].y * lr[j][1] + lr[j][2]) +
           std::abs(ur[j].x * ll[j][0] + ur[j].y * ll[j][1] + ll[j][2]);
    r.pairs[i].epipolar_px = e / ul.size();
    if (!r.pairs[i].rejected) {
      err_sum += e;
      n_sum += ul.size();
    }
  }
  r.epipolar_px = err_sum / n_sum;

  // Rectification, as ROS's camera_calibration writes it for image_proc.
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(K1, D1, K2, D2, size, Rm, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                    opts.rectify_alpha);
  r.left = fl;
  r.right = fr;
  r.left.camera_name = "left";
  r.right.camera_name = "right";
  cv::cv2eigen(R1, r.left.R);
  cv::cv2eigen(R2, r.right.R);
  cv::cv2eigen(P1, r.left.P);
  cv::cv2eigen(P2, r.right.P);
  return r;
}

std::vector<std::string> stereoSanityProblems(const StereoResult& r, const std::vector<View>& left,
                                              const std::vector<View>& right,
                                              double min_baseline_m) {
  std::vector<std::string> out;
  // The same detections on both sides: the same images (or files) given for both cameras.
  std::size_t same = 0;
  for (std::size_t i = 0; i < left.size() && i < right.size(); ++i) {
    const View &l = left[i], &rv = right[i];
    bool identical = l.name == rv.name && !l.name.empty();
    if (!identical && l.image_points.size() == rv.image_points.size() && !l.image_points.empty()) {
      double d = 0;
      for (std::size_t k = 0; k < l.image_points.size(); ++k)
        d = std::max(d, (l.image_points[k] - rv.image_points[k]).norm());
      identical = d < 0.05;
    }
    if (identical) ++same;
  }
  if (same > 0 && same * 2 >= std::min(left.size(), right.size()))
    out.push_back(std::to_string(same) + " of " + std::to_string(left.size()) +
                  " pairs have the same pattern detections in the left and right image: the "
                  "same images were given for both cameras (check --left and --right)");
  if (!r.left.P.allFinite() || !r.right.P.allFinite() || !r.right_T_left.matrix().allFinite())
    out.push_back("the calibration is not finite (degenerate views?): nothing written");
  char buf[320];
  if (!(r.baseline_m >= min_baseline_m)) {
    std::snprintf(buf, sizeof buf,
                  "baseline %.3g m is below %.3g m: a stereo pair needs two cameras apart (the "
                  "same images for both cameras give 0; check --left and --right)",
                  r.baseline_m, min_baseline_m);
    out.push_back(buf);
  }
  const double tx = r.right.P(0, 3);
  if (std::isfinite(tx) && tx >= 0 && r.baseline_m >= min_baseline_m) {
    std::snprintf(buf, sizeof buf,
                  "the right camera is left of the left camera (right P[0][3] = %.4g >= 0, "
                  "right_T_left x = %.4g m): left and right are swapped (swap --left and --right)",
                  tx, r.right_T_left.translation().x());
    out.push_back(buf);
  }
  return out;
}

}  // namespace calib
}  // namespace edgeloc
