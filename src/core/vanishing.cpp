#include "edgeloc/core/vanishing.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

namespace {

constexpr double kRefLength = 30.0;  // [px] length at which line_noise_px applies

constexpr double kRefContrast = 30.0;  // [grey levels] contrast at which line_noise_px applies

struct Seg {
  double mx, my, x1, y1, half, len;
  Eigen::Vector3d n;
  double wc = 1.0;  // residual weight multiplier (contrast weighting), 1 without
};

std::vector<Seg> prepare(const std::vector<Segment>& segments, const Intrinsics& K,
                         bool weight_by_contrast = false) {
  std::vector<Seg> out;
  out.reserve(segments.size());
  for (const auto& s : segments) {
    if (s.length <= 1.0) continue;
    const Eigen::Vector2d m = s.midpoint();
    const double wc =
        weight_by_contrast ? std::sqrt(std::max(1.0, s.contrast) / kRefContrast) : 1.0;
    out.push_back(
        {m.x(), m.y(), s.p1.x(), s.p1.y(), 0.5 * s.length, s.length, s.greatCircleNormal(K), wc});
  }
  return out;
}

// Sine of the angle between a segment and the line from its midpoint to vp (homogeneous).
inline double sinAngle(const Seg& s, const Eigen::Vector3d& vp) {
  const double lx = s.my * vp.z() - vp.y();
  const double ly = vp.x() - s.mx * vp.z();
  const double lz = s.mx * vp.y() - s.my * vp.x();
  const double ln = std::sqrt(lx * lx + ly * ly);
  if (ln < 1e-12) return 0.0;
  return std::min(1.0, std::abs(lx * s.x1 + ly * s.y1 + lz) / (ln * s.half));
}

// Signed distance [px] of the segment's first end point from the line midpoint -> vp.
inline double endpointResidual(const Seg& s, const Eigen::Vector3d& vp, bool* ok) {
  const double lx = s.my * vp.z() - vp.y();
  const double ly = vp.x() - s.mx * vp.z();
  const double lz = s.mx * vp.y() - s.my * vp.x();
  const double ln = std::sqrt(lx * lx + ly * ly);
  *ok = ln > 1e-9;
  return *ok ? (lx * s.x1 + ly * s.y1 + lz) / ln : 0.0;
}

Eigen::Matrix3d expRot(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) R.col(2) *= -1;
  return R;
}

// Nearest direction (0..2) within tolerance (sine) or -1.
inline int assign(const Seg& s, const Eigen::Vector3d vp[3], double sin_tol) {
  int best = -1;
  double b = sin_tol;
  for (int k = 0; k < 3; ++k) {
    const double a = sinAngle(s, vp[k]);
    if (a <= b) b = a, best = k;
  }
  return best;
}

ManhattanFrame refineImpl(const std::vector<Seg>& segs, const Intrinsics& K,
                          const Eigen::Matrix3d& R0, double tolerance, int iterations, double noise,
                          const Eigen::Vector3d* up_prior, double prior_sigma) {
  ManhattanFrame f;
  Eigen::Matrix3d R = orthonormalize(R0);
  const double sin_tol = std::sin(tolerance);
  const double huber = 1.5;
  std::vector<int> label(segs.size(), -1);
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity() * 1e-9;
  double s2 = 1.0;
  for (int it = 0; it <= iterations; ++it) {
    Eigen::Vector3d vp[3];
    for (int k = 0; k < 3; ++k) vp[k] = K.project(R.col(k));
    for (size_t i = 0; i < segs.size(); ++i) label[i] = assign(segs[i], vp, sin_tol);
    // Linearise around R (also after the last update, for the covariance).
    H = Eigen::Matrix3d::Identity() * 1e-9;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double sum_e2 = 0;
    int n = 0;
    const double eps = 1e-6;
    Eigen::Matrix3d Rp[3];
    for (int j = 0; j < 3; ++j) Rp[j] = expRot(Eigen::Vector3d::Unit(j) * eps) * R;
    for (size_t i = 0; i < segs.size(); ++i) {
      const int k = label[i];
      if (k < 0) continue;
      bool ok = false;
      const double scale = std::sqrt(segs[i].len / kRefLength) / noise * segs[i].wc;
      const double e = endpointResidual(segs[i], vp[k], &ok) * scale;
      if (!ok) continue;
      Eigen::Vector3d J;
      for (int j = 0; j < 3; ++j) {
        bool okj = false;
        J(j) = (endpointResidual(segs[i], K.project(Rp[j].col(k)), &okj) * scale - e) / eps;
      }
      const double w = std::abs(e) <= huber ? 1.0 : huber / std::abs(e);
      H += w * J * J.transpose();
      g += w * J * e;
      sum_e2 += w * e * e;
      ++n;
    }
    if (up_prior) {
      Eigen::Vector3d u = R.col(0);
      const double sgn = u.dot(*up_prior) >= 0 ? 1.0 : -1.0;
      const Eigen::Vector3d e = (sgn * u - *up_prior) / prior_sigma;
      Eigen::Matrix3d J;  // d e / d w, rows = residual components
      for (int j = 0; j < 3; ++j) J.col(j) = (sgn * Rp[j].col(0) - sgn * u) / eps / prior_sigma;
      H += J.transpose() * J;
      g += J.transpose() * e;
    }
    s2 = n > 3 ? sum_e2 / (n - 3) : 1.0;
    if (it == iterations) break;
    const Eigen::Vector3d w = -H.ldlt().solve(g);
    if (!w.allFinite()) break;
    R = orthonormalize(expRot(w) * R);
    if (w.norm() < 1e-10) {
      iterations = it + 1;  // converged: one more pass for labels and covariance
    }
  }
  f.R = R;
  f.covariance = H.inverse() * std::max(1.0, s2);
  for (int k = 0; k < 3; ++k) f.support[k] = int(std::count(label.begin(), label.end(), k));
  f.valid = true;
  return f;
}

// One vanishing direction refined on the segments labelled `k` (2 degrees of freedom in the
// tangent plane of d), with the same whitened end-point residuals and Huber weights as
// refineImpl, plus the prior (d - d0) / prior_sigma.
Eigen::Vector3d refineDirection(const std::vector<Seg>& segs, const std::vector<int>& label, int k,
                                const Intrinsics& K, const Eigen::Vector3d& d0, int iterations,
                                double noise, double prior_sigma, double length_exponent) {
  const double huber = 1.5, eps = 1e-6;
  Eigen::Vector3d d = d0.normalized();
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3d t1 = d.unitOrthogonal(), t2 = d.cross(t1);
    const Eigen::Vector3d vp = K.project(d), vpa = K.project((d + eps * t1).normalized()),
                          vpb = K.project((d + eps * t2).normalized());
    Eigen::Matrix2d H = Eigen::Matrix2d::Identity() * 1e-9;
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < segs.size(); ++i) {
      if (label[i] != k) continue;
      bool ok = false, oka = false, okb = false;
      // End-point distance ~ length * angle; (L / L0)^((p - 3) / 2) turns the L^3 weight of
      // the end-point model into L^p.
      const double scale = std::sqrt(segs[i].len / kRefLength) / noise * segs[i].wc *
                           std::pow(segs[i].len / kRefLength, 0.5 * (length_exponent - 3.0));
      const double e = endpointResidual(segs[i], vp, &ok) * scale;
      if (!ok) continue;
      const Eigen::Vector2d J((endpointResidual(segs[i], vpa, &oka) * scale - e) / eps,
                              (endpointResidual(segs[i], vpb, &okb) * scale - e) / eps);
      const double w = std::abs(e) <= huber ? 1.0 : huber / std::abs(e);
      H += w * J * J.transpose();
      g += w * J * e;
    }
    // Prior: the tangent components of the sign-aligned d0 - d.
    const Eigen::Vector3d a = d0.dot(d) >= 0 ? d0 : Eigen::Vector3d(-d0);
    const Eigen::Vector2d ep(-(a - d).dot(t1) / prior_sigma, -(a - d).dot(t2) / prior_sigma);
    H += Eigen::Matrix2d::Identity() / (prior_sigma * prior_sigma);
    g += ep / prior_sigma;
    const Eigen::Vector2d x = -H.ldlt().solve(g);
    if (!x.allFinite()) break;
    d = (d + x(0) * t1 + x(1) * t2).normalized();
    if (x.norm() < 1e-10) break;
  }
  return d;
}

}  // namespace

void ManhattanFrameOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("ManhattanFrameOptions." + f + ": " + why);
  };
  if (ransac_iterations <= 0) bad("ransac_iterations", "must be > 0");
  if (!(inlier_tolerance > 0 && inlier_tolerance < 0.5))
    bad("inlier_tolerance", "must be in (0, 0.5) [rad]");
  if (!(refine_tolerance > 0 && refine_tolerance < 0.5))
    bad("refine_tolerance", "must be in (0, 0.5) [rad]");
  if (refine_iterations < 0) bad("refine_iterations", "must be >= 0");
  if (!(line_noise_px > 0)) bad("line_noise_px", "must be > 0 [px]");
  if (!(direction_prior_sigma > 0)) bad("direction_prior_sigma", "must be > 0 [rad]");
  if (!(direction_length_exponent >= 0 && direction_length_exponent <= 3))
    bad("direction_length_exponent", "must be in [0, 3]");
  if (!(direction_tolerance > 0 && direction_tolerance < 0.5))
    bad("direction_tolerance", "must be in (0, 0.5) [rad]");
}

void HeadingOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("HeadingOptions." + f + ": " + why);
  };
  if (!(vertical_tolerance > 0 && vertical_tolerance < 0.5))
    bad("vertical_tolerance", "must be in (0, 0.5) [rad]");
  if (!(group_tolerance > 0 && group_tolerance < 0.5))
    bad("group_tolerance", "must be in (0, 0.5) [rad]");
  if (!(min_horizon_angle >= 0 && min_horizon_angle < 1.0))
    bad("min_horizon_angle", "must be in [0, 1) [rad]");
  if (min_supporting_lines < 2) bad("min_supporting_lines", "must be >= 2");
  if (min_horizontal_lines < 1) bad("min_horizontal_lines", "must be >= 1");
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1))
    bad("min_inlier_fraction", "must be in [0, 1]");
  if (!(max_heading_std > 0)) bad("max_heading_std", "must be > 0 [rad]");
  if (!(gravity_prior_sigma > 0)) bad("gravity_prior_sigma", "must be > 0 [rad]");
  if (!(max_gravity_correction > 0)) bad("max_gravity_correction", "must be > 0 [rad]");
  if (!(heading_std_floor >= 0)) bad("heading_std_floor", "must be >= 0 [rad]");
  if (!(line_noise_px > 0)) bad("line_noise_px", "must be > 0 [px]");
  if (refine_iterations < 0) bad("refine_iterations", "must be >= 0");
}

ManhattanFrame refineManhattanFrame(const std::vector<Segment>& segments, const Intrinsics& K,
                                    const Eigen::Matrix3d& R0, double tolerance, int iterations,
                                    double line_noise_px, const Eigen::Vector3d* up_prior,
                                    double up_prior_sigma) {
  if (up_prior && !(up_prior_sigma > 0))
    throw std::invalid_argument("refineManhattanFrame: up_prior_sigma must be > 0 [rad]");
  const Eigen::Vector3d up = up_prior ? up_prior->normalized() : Eigen::Vector3d::Zero();
  return refineImpl(prepare(segments, K), K, R0, tolerance, iterations, line_noise_px,
                    up_prior ? &up : nullptr, up_prior_sigma);
}

ManhattanFrame estimateManhattanFrame(const std::vector<Segment>& segments, const Intrinsics& K,
                                      const ManhattanFrameOptions& o) {
  o.validate();
  ManhattanFrame best;
  const std::vector<Seg> segs = prepare(segments, K, o.weight_by_contrast);
  if (segs.size() < 4) return best;
  std::mt19937 rng(o.seed);
  std::vector<double> weights;
  for (const auto& s : segs) weights.push_back(s.len);
  std::discrete_distribution<int> pick(weights.begin(), weights.end());
  const double sin_tol = std::sin(o.inlier_tolerance);
  const double inv_tol2 = 1.0 / (sin_tol * sin_tol);
  double best_score = -1;
  Eigen::Matrix3d bestR = Eigen::Matrix3d::Identity();
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const int i = pick(rng), j = pick(rng), k = pick(rng);
    if (i == j || i == k || j == k) continue;
    Eigen::Vector3d v1 = segs[i].n.cross(segs[j].n);
    if (v1.norm() < 1e-9) continue;
    v1.normalize();
    Eigen::Vector3d v2 = segs[k].n.cross(v1);
    if (v2.norm() < 1e-9) continue;
    v2.normalize();
    const Eigen::Vector3d v3 = v1.cross(v2);
    const Eigen::Vector3d vp[3] = {K.project(v1), K.project(v2), K.project(v3)};
    double score = 0;
    for (const auto& s : segs) {
      double a = std::min(sinAngle(s, vp[0]), std::min(sinAngle(s, vp[1]), sinAngle(s, vp[2])));
      if (a < sin_tol) score += s.len * (1.0 - a * a * inv_tol2);
    }
    if (score > best_score) {
      best_score = score;
      bestR.col(0) = v1, bestR.col(1) = v2, bestR.col(2) = v3;
    }
  }
  if (best_score <= 0) return best;
  ManhattanFrame f = refineImpl(segs, K, bestR, o.refine_tolerance, o.refine_iterations,
                                o.line_noise_px, nullptr, 0.0);
  f.score = best_score;
  // Order: most vertical first, then the one nearest the optical axis.
  std::array<int, 3> idx{{0, 1, 2}};
  std::sort(idx.begin(), idx.end(),
            [&](int a, int b) { return std::abs(f.R(1, a)) > std::abs(f.R(1, b)); });
  if (std::abs(f.R(2, idx[2])) > std::abs(f.R(2, idx[1]))) std::swap(idx[1], idx[2]);
  Eigen::Matrix3d R;
  std::array<int, 3> sup;
  for (int c = 0; c < 3; ++c) R.col(c) = f.R.col(idx[c]), sup[c] = f.support[idx[c]];
  if (R.determinant() < 0) R.col(2) *= -1;
  f.R = R;
  f.support = sup;
  f.directions = R;
  if (o.refine_each_direction) {
    // Coarse to fine: labels from the orthogonal frame with the RANSAC gate (a direction the
    // orthogonal frame misses by more than the refinement gate keeps its lines), each direction
    // refined on its own lines, then labels from the refined directions with the fine gate,
    // twice.
    Eigen::Matrix3d D = R;
    std::vector<int> label(segs.size(), -1);
    for (int round = 0; round < 3; ++round) {
      const double sin_tol = std::sin(
          round == 0 ? std::max(o.inlier_tolerance, o.direction_tolerance) : o.direction_tolerance);
      Eigen::Vector3d vp[3];
      for (int c = 0; c < 3; ++c) vp[c] = K.project(D.col(c));
      for (size_t i = 0; i < segs.size(); ++i) label[i] = assign(segs[i], vp, sin_tol);
      for (int c = 0; c < 3; ++c)
        D.col(c) =
            refineDirection(segs, label, c, K, R.col(c), o.refine_iterations, o.line_noise_px,
                            o.direction_prior_sigma, o.direction_length_exponent);
    }
    f.directions = D;
  }
  int good = 0;
  for (int c = 0; c < 3; ++c) good += f.support[c] >= 2;
  f.valid = good >= 2;
  return f;
}

Eigen::Vector2d cameraRollPitchFromUp(const Eigen::Vector3d& up_cam) {
  // Body axes: x forward = optical z, y left = -optical x, z up = -optical y.
  const Eigen::Vector3d g(up_cam.z(), -up_cam.x(), -up_cam.y());
  const double roll = std::atan2(g.y(), g.z());
  const double pitch = std::atan2(-g.x(), std::hypot(g.y(), g.z()));
  return Eigen::Vector2d(roll, pitch);
}

HeadingEstimate estimateHeading(const std::vector<Segment>& segments, const Intrinsics& K,
                                const Eigen::Matrix3d& R_base_cam, const HeadingOptions& o) {
  o.validate();
  HeadingEstimate h;
  const Eigen::Vector3d up = (R_base_cam.transpose() * Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d vp_up = K.project(up);
  const double sin_vtol = std::sin(o.vertical_tolerance);
  std::vector<Seg> all = prepare(segments, K), horiz;
  for (const auto& s : all)
    if (sinAngle(s, vp_up) > sin_vtol) horiz.push_back(s);
  if (int(horiz.size()) < o.min_horizontal_lines) {
    h.reason = "too few non-vertical edges (" + std::to_string(horiz.size()) + ")";
    return h;
  }
  // One-parameter search: each non-vertical segment, taken as horizontal, fixes the frame.
  std::vector<size_t> order(horiz.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return horiz[a].len > horiz[b].len; });
  if (order.size() > 300) order.resize(300);
  const double sin_tol = std::sin(o.group_tolerance);
  const double inv_tol2 = 1.0 / (sin_tol * sin_tol);
  const double min_h = std::sin(o.min_horizon_angle);
  double best_score = -1;
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
  for (size_t oi : order) {
    Eigen::Vector3d d1 = horiz[oi].n.cross(up);
    if (d1.norm() < min_h) continue;
    d1.normalize();
    const Eigen::Vector3d d2 = up.cross(d1);
    const Eigen::Vector3d v1 = K.project(d1), v2 = K.project(d2);
    double score = 0;
    for (const auto& s : horiz) {
      const double a = std::min(sinAngle(s, v1), sinAngle(s, v2));
      if (a < sin_tol) score += s.len * (1.0 - a * a * inv_tol2);
    }
    if (score > best_score) {
      best_score = score;
      R0.col(0) = up, R0.col(1) = d1, R0.col(2) = d2;
    }
  }
  if (best_score <= 0) {
    h.reason = "no consistent horizontal vanishing direction";
    return h;
  }
  ManhattanFrame f = refineImpl(all, K, R0, o.group_tolerance, o.refine_iterations, o.line_noise_px,
                                &up, o.gravity_prior_sigma);
  Eigen::Matrix3d R = f.R;
  if (R.col(0).dot(up) < 0) R.col(0) *= -1;
  if (std::abs(R(2, 2)) > std::abs(R(2, 1))) R.col(1) = R.col(2);
  if (R(2, 1) < 0) R.col(1) *= -1;
  R.col(2) = R.col(0).cross(R.col(1));
  h.R_cam_manhattan = R;

  // Support, with the refined frame.
  const Eigen::Vector3d vp[3] = {K.project(R.col(0)), K.project(R.col(1)), K.project(R.col(2))};
  double len_h = 0, len_in = 0;
  for (const auto& s : all) {
    const int k = assign(s, vp, sin_tol);
    if (k == 0) ++h.vertical_lines;
    if (k == 1) ++h.along_lines;
    if (k == 2) ++h.across_lines;
    if (sinAngle(s, vp_up) > sin_vtol) {
      len_h += s.len;
      if (k == 1 || k == 2) len_in += s.len;
    }
  }
  h.supporting_lines = h.vertical_lines + h.along_lines + h.across_lines;
  h.inlier_fraction = len_h > 0 ? len_in / len_h : 0.0;

  Eigen::Vector3d along = R.col(1);
  if (o.refine_along_alone) {
    // The same settings as ManhattanFrameOptions' per-direction step.
    // Coarse to fine as there: labels with the group gate, then twice with the fine one.
    const ManhattanFrameOptions mo;
    std::vector<int> label(all.size(), -1);
    Eigen::Vector3d v[3] = {vp[0], vp[1], vp[2]};
    for (int round = 0; round < 3; ++round) {
      const double t =
          round == 0 ? std::max(o.group_tolerance, mo.direction_tolerance) : mo.direction_tolerance;
      const double sin_t = std::sin(t);
      for (size_t i = 0; i < all.size(); ++i) label[i] = assign(all[i], v, sin_t);
      along = refineDirection(all, label, 1, K, R.col(1), mo.refine_iterations, o.line_noise_px,
                              mo.direction_prior_sigma, mo.direction_length_exponent);
      v[1] = K.project(along);
    }
  }
  const Eigen::Vector3d a_base = R_base_cam * along;
  const double phi = std::atan2(a_base.y(), a_base.x());
  h.heading = wrapToManhattan(-phi);
  const Eigen::Vector3d u = R.col(0);
  const double stat_var = u.dot(f.covariance * u);
  h.variance = stat_var + o.heading_std_floor * o.heading_std_floor;
  const Eigen::Vector2d rp = cameraRollPitchFromUp(u);
  h.camera_roll = rp.x();
  h.camera_pitch = rp.y();

  const double gravity_corr = std::acos(std::min(1.0, std::abs(u.dot(up))));
  if (h.along_lines + h.across_lines < o.min_horizontal_lines)
    h.reason = "too few horizontal edges in the Manhattan groups (" +
               std::to_string(h.along_lines + h.across_lines) + ")";
  else if (h.supporting_lines < o.min_supporting_lines)
    h.reason = "too few supporting edges (" + std::to_string(h.supporting_lines) + ")";
  else if (h.inlier_fraction < o.min_inlier_fraction)
    h.reason = "clutter: only " + std::to_string(int(100 * h.inlier_fraction)) +
               " % of the non-vertical edges fit a Manhattan frame";
  else if (std::sqrt(h.variance) > o.max_heading_std)
    h.reason = "heading too uncertain";
  else if (gravity_corr > o.max_gravity_correction)
    h.reason = "image vertical disagrees with the camera pose from tf";
  h.valid = h.reason.empty();
  return h;
}

double axisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(1.0, c));
}

std::array<double, 3> manhattanFrameErrors(const Eigen::Matrix3d& est,
                                           const Eigen::Matrix3d& truth) {
  std::array<int, 3> p{{0, 1, 2}}, bestp = p;
  double best = 1e9;
  do {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += axisAngle(est.col(p[k]), truth.col(k));
    if (s < best) best = s, bestp = p;
  } while (std::next_permutation(p.begin(), p.end()));
  std::array<double, 3> e;
  for (int k = 0; k < 3; ++k) e[k] = axisAngle(est.col(bestp[k]), truth.col(k));
  return e;
}

}  // namespace edgeloc
