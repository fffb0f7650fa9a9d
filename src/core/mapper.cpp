#include "edgeloc/core/mapper.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

namespace edgeloc {

namespace {

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string("MapperOptions.") + field + " " + what);
}

/// a - b on (x, y, theta), the angle wrapped.
Eigen::Vector3d poseMinus(const Pose2& a, const Pose2& b) {
  return Eigen::Vector3d(a.x - b.x, a.y - b.y, angleDiff(a.theta, b.theta));
}

Pose2 posePlus(const Pose2& a, const Eigen::Vector3d& d) {
  return Pose2(a.x + d[0], a.y + d[1], wrapAngle(a.theta + d[2]));
}

/// Huber weight of a whitened residual of norm m.
double huber(double m, double k) { return m <= k ? 1.0 : k / m; }

/// d R(theta)^T / d theta.
Eigen::Matrix2d dRtT(double th) {
  const double c = std::cos(th), s = std::sin(th);
  Eigen::Matrix2d d;
  d << -s, c, -c, -s;
  return d;
}

/// Odometry residual of keyframes a -> b against the measured increment u, its distance
/// scaled by s.
Eigen::Vector3d odomResidual(const Pose2& a, const Pose2& b, const Pose2& u, double s) {
  return poseMinus(a.inverse() * b, Pose2(s * u.x, s * u.y, u.theta));
}

}  // namespace

/// A spatial hash of edge positions (cell = the association gate) for nearest-edge queries.
class Mapper::EdgeHash {
 public:
  explicit EdgeHash(double cell) : cell_(cell) {}
  void insert(int id, const Eigen::Vector2d& p) { cells_[key(p)].push_back(id); }
  template <typename F>
  void near(const Eigen::Vector2d& p, F&& f) const {
    const long cx = static_cast<long>(std::floor(p.x() / cell_));
    const long cy = static_cast<long>(std::floor(p.y() / cell_));
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        auto it = cells_.find(pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (int id : it->second) f(id);
      }
  }

 private:
  static long long pack(long x, long y) {
    return (static_cast<long long>(x) << 32) ^ (static_cast<long long>(y) & 0xffffffffLL);
  }
  long long key(const Eigen::Vector2d& p) const {
    return pack(static_cast<long>(std::floor(p.x() / cell_)),
                static_cast<long>(std::floor(p.y() / cell_)));
  }
  double cell_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

void MapperOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(positive(keyframe_distance), "keyframe_distance", "must be > 0 [m]");
  require(positive(keyframe_angle), "keyframe_angle", "must be > 0 [rad]");
  require(nonneg(odom_xy_random_walk), "odom_xy_random_walk", "must be >= 0 [m/sqrt(m)]");
  require(nonneg(odom_xy_per_m), "odom_xy_per_m", "must be >= 0 [m/m]");
  require(nonneg(odom_yaw_random_walk), "odom_yaw_random_walk", "must be >= 0 [rad/sqrt(m)]");
  require(nonneg(odom_yaw_per_m), "odom_yaw_per_m", "must be >= 0 [rad/m]");
  require(nonneg(odom_yaw_per_rad), "odom_yaw_per_rad", "must be >= 0 [rad/rad]");
  require(positive(odom_xy_min), "odom_xy_min", "must be > 0 [m]");
  require(positive(odom_yaw_min), "odom_yaw_min", "must be > 0 [rad]");
  require(nonneg(odom_scale_sigma) && odom_scale_sigma <= 0.5, "odom_scale_sigma",
          "must be in [0, 0.5] [-]");
  require(positive(heading_sigma_min), "heading_sigma_min", "must be > 0 [rad]");
  require(positive(heading_gate) && heading_gate < kPi / 4, "heading_gate",
          "must be in (0, pi/4) [rad]");
  require(std::isfinite(map_axis_offset), "map_axis_offset", "must be finite [rad]");
  require(positive(wall_sigma_min), "wall_sigma_min", "must be > 0 [m]");
  require(nonneg(min_range), "min_range", "must be >= 0 [m]");
  require(positive(max_range) && max_range > min_range, "max_range", "must be > min_range [m]");
  require(positive(point_sigma_min), "point_sigma_min", "must be > 0 [m]");
  require(positive(association_gate), "association_gate", "must be > 0 [m]");
  require(positive(association_sigma), "association_sigma", "must be > 0 [-]");
  require(positive(outlier_chi2), "outlier_chi2", "must be > 0 [-]");
  require(positive(huber_sigma), "huber_sigma", "must be > 0 [-]");
  require(iterations >= 1 && iterations <= 100, "iterations", "must be in [1, 100]");
  require(optimise_every >= 1, "optimise_every", "must be >= 1");
  require(min_sightings >= 2, "min_sightings", "must be >= 2");
  require(nonneg(min_baseline), "min_baseline", "must be >= 0 [m]");
  require(positive(max_sigma), "max_sigma", "must be > 0 [m]");
  require(nonneg(merge_distance), "merge_distance", "must be >= 0 [m]");
  require(nonneg(min_detection_ratio) && min_detection_ratio <= 1.0, "min_detection_ratio",
          "must be in [0, 1]");
  require(nonneg(min_separation), "min_separation", "must be >= 0 [m]");
  require(nonneg(min_height_span), "min_height_span", "must be >= 0 [m]");
}

Mapper::Mapper(const GlobalMap& plan, const MapperOptions& opt,
               const ObservationModelOptions& model)
    : opt_(opt), model_opt_(model), plan_(plan) {
  opt_.validate();
  if (plan_.walls.empty())
    throw std::invalid_argument("Mapper: the plan '" + plan_.name +
                                "' has no walls (the mapping run needs the building's walls: "
                                "plan_to_map makes them from a floor plan)");
  plan_.edges.clear();
  model_opt_.use_walls = opt_.use_walls;
  model_opt_.map_axis_offset = opt_.map_axis_offset;
  model_.reset(new ObservationModel(std::make_shared<const GlobalMap>(plan_), model_opt_));
}

std::string Mapper::startProblem(const GlobalMap& plan, const Pose2& start) {
  if (!(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.theta)))
    return "pose is not finite";
  if (std::abs(start.theta) > 2 * kPi)
    return "yaw " + std::to_string(start.theta) + " is outside [-2 pi, 2 pi]: radians, not degrees";
  const Eigen::Vector4d b = plan.bounds();
  const double margin = 5.0;
  if (start.x < b[0] - margin || start.x > b[2] + margin || start.y < b[1] - margin ||
      start.y > b[3] + margin) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "(%.3f, %.3f) is more than %.0f m outside the plan %s (x %.2f .. %.2f, y %.2f "
                  ".. %.2f m)",
                  start.x, start.y, margin,
                  (plan.source_path.empty() ? plan.name : plan.source_path).c_str(), b[0], b[2],
                  b[1], b[3]);
    return buf;
  }
  return "";
}

void Mapper::setStart(const Pose2& start, const Eigen::Matrix3d& cov, const Pose2& odom_T_base) {
  const std::string problem = startProblem(plan_, start);
  if (!problem.empty()) throw std::invalid_argument("Mapper::setStart: the start " + problem);
  if (!cov.allFinite() || !(cov.diagonal().array() > 0).all() ||
      !(std::isfinite(odom_T_base.x) && std::isfinite(odom_T_base.y) &&
        std::isfinite(odom_T_base.theta)))
    throw std::invalid_argument("Mapper::setStart: non-finite odometry or covariance");
  if (!keyframes_.empty()) throw std::logic_error("Mapper::setStart: the run has already started");
  start_pose_ = start;
  start_cov_ = cov;
  start_odom_ = odom_T_base;
  started_ = true;
}

Eigen::Matrix2d Mapper::worldCov(const Sighting& s, const Pose2& pose) const {
  const Eigen::Matrix2d R = pose.rotation();
  return R * s.cov * R.transpose();
}

int Mapper::inlierCount(int e) const {
  int n = 0;
  for (int s : edges_[e].sightings) n += sightings_[s].inlier ? 1 : 0;
  return n;
}

void Mapper::refreshEdge(int e) {
  Edge& ed = edges_[e];
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  for (int si : ed.sightings) {
    const Sighting& s = sightings_[si];
    if (!s.inlier) continue;
    const Pose2& x = keyframes_[s.keyframe].pose;
    const Eigen::Matrix2d W = worldCov(s, x).inverse();
    info += W;
    v += W * (x * s.z);
  }
  if (info.determinant() <= 0.0) return;
  ed.cov = info.inverse();
  ed.p = ed.cov * v;
}

bool Mapper::addLocalMap(const LocalMap& local, const Pose2& odom_T_base,
                         const HeadingObs& heading) {
  if (!started_) throw std::logic_error("Mapper::addLocalMap before setStart");
  if (!(std::isfinite(odom_T_base.x) && std::isfinite(odom_T_base.y) &&
        std::isfinite(odom_T_base.theta)))
    throw std::invalid_argument("Mapper::addLocalMap: non-finite odometry pose");
  ++stats_.local_maps;
  const Pose2 ref_odom = keyframes_.empty() ? start_odom_ : keyframes_.back().odom;
  const Pose2 ref_pose = keyframes_.empty() ? start_pose_ : keyframes_.back().pose;
  if (!keyframes_.empty()) {
    if (local.stamp <= keyframes_.back().stamp)
      throw std::invalid_argument("Mapper::addLocalMap: stamp " + std::to_string(local.stamp) +
                                  " is not after the last keyframe's " +
                                  std::to_string(keyframes_.back().stamp));
    const Pose2 u = ref_odom.inverse() * odom_T_base;
    if (u.translation().norm() < opt_.keyframe_distance && std::abs(u.theta) < opt_.keyframe_angle)
      return false;
  }
  Keyframe kf;
  kf.stamp = local.stamp;
  kf.odom = odom_T_base;
  kf.odom_increment = ref_odom.inverse() * odom_T_base;
  const double d = kf.odom_increment.translation().norm(), dth = std::abs(kf.odom_increment.theta);
  const double sxy =
      std::sqrt(opt_.odom_xy_random_walk * opt_.odom_xy_random_walk * d +
                std::pow(opt_.odom_xy_per_m * d, 2) + opt_.odom_xy_min * opt_.odom_xy_min);
  const double sth =
      std::sqrt(opt_.odom_yaw_random_walk * opt_.odom_yaw_random_walk * d +
                std::pow(opt_.odom_yaw_per_m * d, 2) + std::pow(opt_.odom_yaw_per_rad * dth, 2) +
                opt_.odom_yaw_min * opt_.odom_yaw_min);
  kf.odom_sigma = Eigen::Vector3d(sxy, sxy, sth);
  const Pose2& u = kf.odom_increment;
  kf.pose = ref_pose * Pose2(scale_ * u.x, scale_ * u.y, u.theta);
  kf.cam = local.views.empty() ? Eigen::Vector2d::Zero() : local.views.front().origin;
  for (const ViewCone& v : local.views)
    if (v.valid()) kf.views.push_back(v);
  if (opt_.use_heading && heading.valid && std::isfinite(heading.heading) &&
      std::isfinite(heading.variance) && heading.variance >= 0.0) {
    const double h =
        resolveManhattanAmbiguity(heading.heading + opt_.map_axis_offset, kf.pose.theta);
    if (std::abs(angleDiff(h, kf.pose.theta)) <= opt_.heading_gate) {
      kf.heading_valid = true;
      kf.heading = h;
      kf.heading_var = std::max(heading.variance, opt_.heading_sigma_min * opt_.heading_sigma_min);
      ++stats_.headings_used;
    }
  }
  // Points in range of the camera, with the model floor on their std.
  std::vector<FloorPoint> pts;
  for (const FloorPoint& p : local.points) {
    if (!p.p.allFinite() || !p.cov.allFinite()) continue;
    const double r = (p.p - kf.cam).norm();
    if (r < opt_.min_range || r > opt_.max_range) continue;
    FloorPoint q = p;
    q.cov += Eigen::Matrix2d::Identity() * opt_.point_sigma_min * opt_.point_sigma_min;
    if (q.cov.determinant() <= 0.0) continue;
    pts.push_back(q);
  }
  Eigen::Matrix3d prior = kf.odom_sigma.cwiseAbs2().asDiagonal();
  if (keyframes_.empty()) prior += start_cov_;
  std::vector<WallSegment> walls;
  if (opt_.use_walls)
    for (const WallSegment& w : local.walls)
      if (w.valid()) walls.push_back(w);
  keyframes_.push_back(kf);
  Keyframe& k = keyframes_.back();
  // The learned edges by position, for the alignment and the association alike (the edges as
  // they were before this keyframe).
  EdgeHash hash(std::max(opt_.association_gate, 0.05));
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
    if (edges_[e].merged_into < 0 && !edges_[e].sightings.empty()) hash.insert(e, edges_[e].p);
  alignKeyframe(k, pts, walls, prior, hash);
  stats_.wall_factors += k.walls.size();
  associate(static_cast<int>(keyframes_.size()) - 1, pts, hash);
  ++stats_.keyframes;
  if (keyframes_.size() % opt_.optimise_every == 0) {
    solve(opt_.iterations, false);
    rejectOutliers();
  }
  return true;
}

void Mapper::alignKeyframe(Keyframe& kf, const std::vector<FloorPoint>& points,
                           const std::vector<WallSegment>& walls, const Eigen::Matrix3d& prior_cov,
                           const EdgeHash& hash) {
  // Gauss-Newton on this keyframe's pose alone: the odometry prediction, the heading, the walls
  // and the points against the edges learned so far (held fixed).
  const Pose2 pred = kf.pose;
  const Eigen::Matrix3d prior_info = prior_cov.inverse();
  Pose2 x = pred;
  for (int it = 0; it < 4; ++it) {
    Eigen::Matrix3d H = prior_info;
    Eigen::Vector3d g = prior_info * poseMinus(x, pred);
    if (kf.heading_valid) {
      const double r = angleDiff(x.theta, kf.heading);
      const double w = huber(std::abs(r) / std::sqrt(kf.heading_var), opt_.huber_sigma);
      H(2, 2) += w / kf.heading_var;
      g(2) += w * r / kf.heading_var;
    }
    const Eigen::Matrix2d R = x.rotation();
    for (const FloorPoint& fp : points) {
      const Eigen::Vector2d pw = x * fp.p;
      int best = -1;
      double best_d2 = opt_.association_sigma * opt_.association_sigma;
      Eigen::Matrix2d best_W;
      hash.near(pw, [&](int e) {
        const Eigen::Vector2d dv = pw - edges_[e].p;
        if (dv.norm() > opt_.association_gate) return;
        const Eigen::Matrix2d W = (R * fp.cov * R.transpose() + edges_[e].cov).inverse();
        const double d2 = dv.dot(W * dv);
        if (d2 < best_d2) {
          best_d2 = d2;
          best = e;
          best_W = W;
        }
      });
      if (best < 0) continue;
      const Eigen::Vector2d r = pw - edges_[best].p;
      Eigen::Matrix<double, 2, 3> J;
      J.leftCols<2>().setIdentity();
      const double c = std::cos(x.theta), s = std::sin(x.theta);
      J.col(2) = Eigen::Vector2d(-s * fp.p.x() - c * fp.p.y(), c * fp.p.x() - s * fp.p.y());
      const double w = huber(std::sqrt(best_d2), opt_.huber_sigma);
      H += w * J.transpose() * best_W * J;
      g += w * J.transpose() * best_W * r;
    }
    if (!walls.empty() && it > 0) {
      // The walls once the edges and the heading have pulled the pose in, matched at the
      // current pose and kept linearised there (the solves use them so).
      kf.wall_pose = x;
      kf.walls = model_->matchWalls(walls, kf.cam, x, prior_cov);
      for (const WallMatch& wm : kf.walls) {
        const double var = std::max(wm.variance, opt_.wall_sigma_min * opt_.wall_sigma_min);
        const double w = huber(std::abs(wm.residual) / std::sqrt(var), opt_.huber_sigma);
        H += w * wm.jacobian.transpose() * wm.jacobian / var;
        g += w * wm.jacobian.transpose() * wm.residual / var;
      }
    }
    const Eigen::Vector3d dx = -H.ldlt().solve(g);
    if (!dx.allFinite()) break;
    x = posePlus(x, dx);
    // Converged, once the walls have had their say.
    if (it > 0 && dx.head<2>().norm() < 1e-5 && std::abs(dx[2]) < 1e-6) break;
  }
  kf.pose = x;
}

void Mapper::associate(int kf_index, const std::vector<FloorPoint>& points, const EdgeHash& hash) {
  Keyframe& kf = keyframes_[kf_index];
  const Eigen::Matrix2d R = kf.pose.rotation();
  std::vector<std::tuple<double, int, int>> pairs;  // (d^2, point, edge)
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const Eigen::Vector2d pw = kf.pose * points[i].p;
    hash.near(pw, [&](int e) {
      const Eigen::Vector2d dv = pw - edges_[e].p;
      if (dv.norm() > opt_.association_gate) return;
      const Eigen::Matrix2d C = R * points[i].cov * R.transpose() + edges_[e].cov;
      const double d2 = dv.dot(C.inverse() * dv);
      if (d2 <= opt_.association_sigma * opt_.association_sigma) pairs.emplace_back(d2, i, e);
    });
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> point_edge(points.size(), -1);
  std::set<int> taken;
  for (const auto& [d2, i, e] : pairs) {
    if (point_edge[i] >= 0 || taken.count(e)) continue;
    point_edge[i] = e;
    taken.insert(e);
  }
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    Sighting s;
    s.keyframe = kf_index;
    s.z = points[i].p;
    s.cov = points[i].cov;
    s.height_span = points[i].height_span;
    int e = point_edge[i];
    if (e < 0) {
      Edge ed;
      ed.p = kf.pose * s.z;
      ed.cov = worldCov(s, kf.pose);
      edges_.push_back(ed);
      e = static_cast<int>(edges_.size()) - 1;
    } else {
      ++stats_.sightings;
    }
    s.edge = e;
    sightings_.push_back(s);
    edges_[e].sightings.push_back(static_cast<int>(sightings_.size()) - 1);
    refreshEdge(e);
  }
}

void Mapper::solve(unsigned iterations, bool marginals) {
  const int K = static_cast<int>(keyframes_.size());
  if (K == 0) return;
  // Unknowns: every keyframe pose, then every edge with two inlier sightings or more.
  std::vector<int> edge_var(edges_.size(), -1);
  int E = 0;
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
    if (edges_[e].merged_into < 0 && inlierCount(e) >= 2) edge_var[e] = E++;
  const bool est_scale = opt_.odom_scale_sigma > 0.0;
  const int iscale = 3 * K + 2 * E;  // the odometry scale, last (when estimated)
  const int N = iscale + (est_scale ? 1 : 0);
  auto lv = [&](int e) { return 3 * K + 2 * edge_var[e]; };
  const Pose2 start_pred = start_pose_ * (start_odom_.inverse() * keyframes_[0].odom);
  const Eigen::Matrix3d start_info =
      (start_cov_ + Eigen::Matrix3d(keyframes_[0].odom_sigma.cwiseAbs2().asDiagonal())).inverse();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool factored = false;
  for (unsigned it = 0; it < iterations; ++it) {
    std::vector<Eigen::Triplet<double>> T;
    T.reserve(static_cast<std::size_t>(K) * 40 + sightings_.size() * 25);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(N);
    double cost = 0.0;
    auto addBlock = [&](int r0, int c0, const Eigen::MatrixXd& B) {
      for (int r = 0; r < B.rows(); ++r)
        for (int c = 0; c < B.cols(); ++c)
          if (B(r, c) != 0.0) T.emplace_back(r0 + r, c0 + c, B(r, c));
    };
    if (est_scale) {
      const double r = (scale_ - 1.0) / opt_.odom_scale_sigma;
      T.emplace_back(iscale, iscale, 1.0 / (opt_.odom_scale_sigma * opt_.odom_scale_sigma));
      g(iscale) += r / opt_.odom_scale_sigma;
      cost += r * r;
    }
    // Start prior.
    {
      const Eigen::Vector3d r = poseMinus(keyframes_[0].pose, start_pred);
      addBlock(0, 0, start_info);
      g.segment<3>(0) += start_info * r;
      cost += r.dot(start_info * r);
    }
    for (int k = 0; k < K; ++k) {
      const Keyframe& kf = keyframes_[k];
      if (k > 0) {
        const Keyframe& pk = keyframes_[k - 1];
        const Eigen::Vector3d r = odomResidual(pk.pose, kf.pose, kf.odom_increment, scale_);
        const Eigen::Matrix3d W = kf.odom_sigma.cwiseAbs2().cwiseInverse().asDiagonal();
        Eigen::Matrix<double, 3, 7> J;  // previous pose, this pose, scale
        const double h = 1e-6;
        for (int j = 0; j < 7; ++j) {
          Eigen::Vector3d d = Eigen::Vector3d::Zero();
          if (j < 6) d[j % 3] = h;
          const Pose2 a1 = j < 3 ? posePlus(pk.pose, d) : pk.pose,
                      b1 = j >= 3 && j < 6 ? posePlus(kf.pose, d) : kf.pose;
          const Pose2 a0 = j < 3 ? posePlus(pk.pose, -d) : pk.pose,
                      b0 = j >= 3 && j < 6 ? posePlus(kf.pose, -d) : kf.pose;
          const double s1 = j == 6 ? scale_ + h : scale_, s0 = j == 6 ? scale_ - h : scale_;
          J.col(j) = (odomResidual(a1, b1, kf.odom_increment, s1) -
                      odomResidual(a0, b0, kf.odom_increment, s0)) /
                     (2 * h);
        }
        if (!est_scale) J.col(6).setZero();
        const double m = std::sqrt(r.dot(W * r));
        const double w = huber(m, opt_.huber_sigma);
        const Eigen::Matrix<double, 7, 7> Hb = w * J.transpose() * W * J;
        const Eigen::Matrix<double, 7, 1> gb = w * J.transpose() * W * r;
        const int ia = 3 * (k - 1), ib = 3 * k;
        addBlock(ia, ia, Hb.block<3, 3>(0, 0));
        addBlock(ia, ib, Hb.block<3, 3>(0, 3));
        addBlock(ib, ia, Hb.block<3, 3>(3, 0));
        addBlock(ib, ib, Hb.block<3, 3>(3, 3));
        g.segment<3>(ia) += gb.head<3>();
        g.segment<3>(ib) += gb.segment<3>(3);
        if (est_scale) {
          addBlock(ia, iscale, Hb.block<3, 1>(0, 6));
          addBlock(ib, iscale, Hb.block<3, 1>(3, 6));
          addBlock(iscale, ia, Hb.block<1, 3>(6, 0));
          addBlock(iscale, ib, Hb.block<1, 3>(6, 3));
          T.emplace_back(iscale, iscale, Hb(6, 6));
          g(iscale) += gb(6);
        }
        cost += m * m;
      }
      if (kf.heading_valid) {
        const double r = angleDiff(kf.pose.theta, kf.heading);
        const double m = std::abs(r) / std::sqrt(kf.heading_var);
        const double w = huber(m, opt_.huber_sigma);
        T.emplace_back(3 * k + 2, 3 * k + 2, w / kf.heading_var);
        g(3 * k + 2) += w * r / kf.heading_var;
        cost += m * m;
      }
      for (const WallMatch& wm : kf.walls) {
        const double var = std::max(wm.variance, opt_.wall_sigma_min * opt_.wall_sigma_min);
        const double r = wm.residual + (wm.jacobian * poseMinus(kf.pose, kf.wall_pose))(0, 0);
        const double m = std::abs(r) / std::sqrt(var);
        const double w = huber(m, opt_.huber_sigma);
        addBlock(3 * k, 3 * k, w * wm.jacobian.transpose() * wm.jacobian / var);
        g.segment<3>(3 * k) += w * wm.jacobian.transpose() * r / var;
        cost += m * m;
      }
    }
    for (const Sighting& s : sightings_) {
      if (!s.inlier || edge_var[s.edge] < 0) continue;
      const Pose2& x = keyframes_[s.keyframe].pose;
      const Eigen::Vector2d& l = edges_[s.edge].p;
      const Eigen::Matrix2d Rt = x.rotation().transpose();
      const Eigen::Vector2d dl = l - x.translation();
      const Eigen::Vector2d r = Rt * dl - s.z;
      const Eigen::Matrix2d W = s.cov.inverse();
      Eigen::Matrix<double, 2, 5> J;
      J.leftCols<2>() = -Rt;
      J.col(2) = dRtT(x.theta) * dl;
      J.rightCols<2>() = Rt;
      const double m = std::sqrt(r.dot(W * r));
      const double w = huber(m, opt_.huber_sigma);
      const Eigen::Matrix<double, 5, 5> Hb = w * J.transpose() * W * J;
      const Eigen::Matrix<double, 5, 1> gb = w * J.transpose() * W * r;
      const int ip = 3 * s.keyframe, il = lv(s.edge);
      addBlock(ip, ip, Hb.topLeftCorner<3, 3>());
      addBlock(ip, il, Hb.topRightCorner<3, 2>());
      addBlock(il, ip, Hb.bottomLeftCorner<2, 3>());
      addBlock(il, il, Hb.bottomRightCorner<2, 2>());
      g.segment<3>(ip) += gb.head<3>();
      g.segment<2>(il) += gb.tail<2>();
      cost += m * m;
    }
    for (int i = 0; i < N; ++i) T.emplace_back(i, i, 1e-9);
    Eigen::SparseMatrix<double> H(N, N);
    H.setFromTriplets(T.begin(), T.end());
    ldlt.compute(H);
    stats_.final_cost = cost;
    if (ldlt.info() != Eigen::Success) {
      factored = false;
      break;
    }
    factored = true;
    const Eigen::VectorXd dx = -ldlt.solve(g);
    if (!dx.allFinite()) {
      factored = false;
      break;
    }
    for (int k = 0; k < K; ++k)
      keyframes_[k].pose = posePlus(keyframes_[k].pose, dx.segment<3>(3 * k));
    for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
      if (edge_var[e] >= 0) edges_[e].p += dx.segment<2>(lv(e));
    if (est_scale) scale_ = std::clamp(scale_ + dx(iscale), 0.5, 1.5);
    stats_.odom_scale = scale_;
    if (dx.cwiseAbs().maxCoeff() < 1e-6) break;
  }
  ++stats_.solves;
  // Edges outside the solve (one sighting) follow the new poses.
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
    if (edges_[e].merged_into < 0 && edge_var[e] < 0) refreshEdge(e);
  marginal_.assign(edges_.size(),
                   Eigen::Matrix2d::Constant(std::numeric_limits<double>::infinity()));
  if (marginals && factored) {
    // The 2x2 blocks of H^-1 (the factorisation of the last iteration: at most one step old).
    for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
      if (edge_var[e] < 0) continue;
      Eigen::MatrixXd B = Eigen::MatrixXd::Zero(N, 2);
      B(lv(e), 0) = 1.0;
      B(lv(e) + 1, 1) = 1.0;
      const Eigen::MatrixXd X = ldlt.solve(B);
      marginal_[e] = X.block<2, 2>(lv(e), 0);
      edges_[e].cov = marginal_[e];
    }
  }
}

void Mapper::rejectOutliers() {
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    Edge& ed = edges_[e];
    if (ed.merged_into >= 0 || inlierCount(e) < 2) continue;
    for (int si : ed.sightings) {
      Sighting& s = sightings_[si];
      if (!s.inlier) continue;
      const Pose2& x = keyframes_[s.keyframe].pose;
      const Eigen::Vector2d r = x.rotation().transpose() * (ed.p - x.translation()) - s.z;
      if (r.dot(s.cov.inverse() * r) > opt_.outlier_chi2) {
        s.inlier = false;
        ++stats_.outliers;
        if (stats_.sightings > 0) --stats_.sightings;
      }
    }
    refreshEdge(e);
  }
}

void Mapper::mergeDuplicates() {
  if (opt_.merge_distance <= 0.0) return;
  EdgeHash hash(std::max(opt_.merge_distance, 0.02));
  std::vector<int> cand;
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
    if (edges_[e].merged_into < 0 && inlierCount(e) >= 1) {
      hash.insert(e, edges_[e].p);
      cand.push_back(e);
    }
  auto keyframesOf = [&](int e) {
    std::set<int> k;
    for (int si : edges_[e].sightings)
      if (sightings_[si].inlier) k.insert(sightings_[si].keyframe);
    return k;
  };
  for (int a : cand) {
    if (edges_[a].merged_into >= 0) continue;
    hash.near(edges_[a].p, [&](int b) {
      if (b == a || edges_[b].merged_into >= 0 || edges_[a].merged_into >= 0) return;
      const Eigen::Vector2d dv = edges_[a].p - edges_[b].p;
      if (dv.norm() > opt_.merge_distance) return;
      if (dv.dot((edges_[a].cov + edges_[b].cov).inverse() * dv) >
          opt_.association_sigma * opt_.association_sigma)
        return;
      const std::set<int> ka = keyframesOf(a), kb = keyframesOf(b);
      for (int k : kb)
        if (ka.count(k)) return;  // seen side by side: two edges (a door frame's pair)
      for (int si : edges_[b].sightings) {
        sightings_[si].edge = a;
        edges_[a].sightings.push_back(si);
      }
      edges_[b].sightings.clear();
      edges_[b].merged_into = a;
      refreshEdge(a);
    });
  }
}

void Mapper::finish() {
  if (keyframes_.empty()) {
    learned_.clear();
    return;
  }
  solve(2 * opt_.iterations, false);
  rejectOutliers();
  mergeDuplicates();
  solve(opt_.iterations, false);
  rejectOutliers();
  solve(opt_.iterations, true);
  learned_.clear();
  stats_.candidates = stats_.accepted = 0;
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    const Edge& ed = edges_[e];
    if (ed.merged_into >= 0) continue;
    std::vector<Eigen::Vector2d> cams;
    double d2sum = 0.0, hspan = 0.0;
    Eigen::Matrix2d local_info = Eigen::Matrix2d::Zero();
    for (int si : ed.sightings) {
      const Sighting& s = sightings_[si];
      if (!s.inlier) continue;
      const Pose2& x = keyframes_[s.keyframe].pose;
      local_info += worldCov(s, x).inverse();
      cams.push_back(x * keyframes_[s.keyframe].cam);
      hspan = std::max(hspan, static_cast<double>(s.height_span));
      const Eigen::Vector2d r = x.rotation().transpose() * (ed.p - x.translation()) - s.z;
      d2sum += r.dot(s.cov.inverse() * r);
    }
    if (cams.size() < 2) continue;
    LearnedEdge le;
    le.p = ed.p;
    le.cov = std::isfinite(marginal_[e](0, 0)) ? marginal_[e] : ed.cov;
    le.sightings = static_cast<unsigned>(cams.size());
    for (std::size_t i = 0; i < cams.size(); ++i)
      for (std::size_t j = i + 1; j < cams.size(); ++j)
        le.baseline = std::max(le.baseline, (cams[i] - cams[j]).norm());
    le.rms_sigma = std::sqrt(d2sum / cams.size());
    le.height_span = hspan;
    // Views that held it: inside the stereo cone, in range, not behind a plan wall.
    for (const Keyframe& k : keyframes_) {
      const Eigen::Vector2d pb = k.pose.inverse() * ed.p;
      const double rng = (pb - k.cam).norm();
      if (rng < opt_.min_range || rng > opt_.max_range) continue;
      bool in = false;
      for (const ViewCone& v : k.views) in = in || v.contains(pb, 0.02, 0.05);
      if (!in) continue;
      const Eigen::Vector2d c = k.pose * k.cam, dir = (ed.p - c).normalized();
      if (plan_.crossesWall(c, ed.p - 0.05 * dir)) continue;
      ++le.expected;
    }
    const double ratio = le.expected > 0 ? static_cast<double>(le.sightings) / le.expected : 1.0;
    // The acceptance looks at the position given the path (what the sightings themselves
    // say): the marginal in `cov` also holds the path's drift since the start, which grows
    // along a long corridor without saying anything about the edge.
    const Eigen::Matrix2d local_cov = local_info.determinant() > 0.0
                                          ? Eigen::Matrix2d(local_info.inverse())
                                          : Eigen::Matrix2d::Constant(1e9);
    const double max_std = std::sqrt(std::max(
        0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(local_cov).eigenvalues().maxCoeff()));
    le.local_sigma = max_std;
    auto rule = [&](bool ok, const char* name) {
      if (ok) return;
      le.rejected_by += (le.rejected_by.empty() ? "" : ",") + std::string(name);
    };
    rule(le.sightings >= opt_.min_sightings, "sightings");
    rule(le.baseline >= opt_.min_baseline, "baseline");
    rule(std::isfinite(max_std) && max_std <= opt_.max_sigma, "sigma");
    rule(ratio >= opt_.min_detection_ratio, "detection_ratio");
    rule(hspan >= opt_.min_height_span, "height");
    le.accepted = le.rejected_by.empty();
    learned_.push_back(le);
  }
  // Unresolvable pairs: the edge seen more often stays.
  for (LearnedEdge& a : learned_) {
    if (!a.accepted) continue;
    for (const LearnedEdge& b : learned_)
      if (&a != &b && b.accepted && (a.p - b.p).norm() < opt_.min_separation &&
          (b.sightings > a.sightings || (b.sightings == a.sightings && &b < &a))) {
        a.accepted = false;
        a.rejected_by = "separation";
        break;
      }
  }
  stats_.candidates = learned_.size();
  for (const LearnedEdge& e : learned_) stats_.accepted += e.accepted ? 1 : 0;
}

GlobalMap Mapper::map() const {
  GlobalMap m = plan_;
  m.source_path.clear();
  m.edges.clear();
  for (const LearnedEdge& e : learned_)
    if (e.accepted) {
      MapEdge me;
      me.p = e.p;
      me.source = "learned";
      m.edges.push_back(me);
    }
  return m;
}

std::vector<std::pair<double, Pose2>> Mapper::path() const {
  std::vector<std::pair<double, Pose2>> p;
  for (const Keyframe& k : keyframes_) p.emplace_back(k.stamp, k.pose);
  return p;
}

Pose2 Mapper::pose() const { return keyframes_.empty() ? start_pose_ : keyframes_.back().pose; }

}  // namespace edgeloc
