#include "edgeloc/core/fusion.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace edgeloc {

void MapFuserOptions::validate() const {
  auto fail = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("MapFuserOptions." + f + " " + why);
  };
  if (max_maps < 1) fail("max_maps", "must be at least 1");
  if (!(max_travel > 0.0) || !std::isfinite(max_travel))
    fail("max_travel", "must be a finite positive distance [m]");
  if (!(gate_mahalanobis > 0.0) || !std::isfinite(gate_mahalanobis))
    fail("gate_mahalanobis", "must be positive");
  if (!(gate_euclidean_max > 0.0) || !std::isfinite(gate_euclidean_max))
    fail("gate_euclidean_max", "must be a positive distance [m]");
  if (min_observations < 1) fail("min_observations", "must be at least 1");
  if (!(odom_noise_per_m >= 0.0) || !std::isfinite(odom_noise_per_m))
    fail("odom_noise_per_m", "must be >= 0 [m/m]");
  if (!(heading_max_age >= 0.0) || !std::isfinite(heading_max_age))
    fail("heading_max_age", "must be >= 0 [s]");
  if (wall_min_observations < 1) fail("wall_min_observations", "must be at least 1");
  if (!(wall_gate_angle > 0.0 && wall_gate_angle < kPi / 4))
    fail("wall_gate_angle", "must be in (0, pi/4) [rad]");
  if (!(wall_gate_sigma > 0.0) || !std::isfinite(wall_gate_sigma))
    fail("wall_gate_sigma", "must be positive");
}

namespace {
// True when wall segments p and q (one frame) are sightings of one line: same group, parallel
// within `angle`, each middle within `k` combined stds of the other's line, overlapping.
bool sameWallLine(const WallSegment& p, const WallSegment& q, double angle, double k) {
  if (p.group != q.group) return false;
  if (std::abs(p.normal.dot(q.normal)) < std::cos(angle) || p.normal.dot(q.normal) < 0.0)
    return false;
  const double tol =
      k * std::sqrt(p.sigma_normal * p.sigma_normal + q.sigma_normal * q.sigma_normal);
  if (std::abs(p.normal.dot(q.midpoint() - p.midpoint())) > tol ||
      std::abs(q.normal.dot(p.midpoint() - q.midpoint())) > tol)
    return false;
  const Eigen::Vector2d t(-p.normal.y(), p.normal.x());
  double pa = t.dot(p.a), pb = t.dot(p.b), qa = t.dot(q.a), qb = t.dot(q.b);
  if (pa > pb) std::swap(pa, pb);
  if (qa > qb) std::swap(qa, qb);
  return std::min(pb, qb) > std::max(pa, qa);
}
}  // namespace

MapFuser::MapFuser(const MapFuserOptions& opt) : opt_(opt) { opt_.validate(); }

void MapFuser::setOptions(const MapFuserOptions& opt) {
  opt.validate();
  opt_ = opt;
}

void MapFuser::reset() {
  maps_.clear();
  headings_.clear();
}

void MapFuser::addLocalMap(const LocalMap& map, const Pose2& odom_T_base) {
  // Nothing non-finite gets into the fusion: one inf odometry would poison every map kept.
  if (!std::isfinite(odom_T_base.x) || !std::isfinite(odom_T_base.y) ||
      !std::isfinite(odom_T_base.theta) || !std::isfinite(map.stamp))
    throw std::invalid_argument(
        "MapFuser::addLocalMap: odometry or stamp not finite (odom_T_base " +
        std::to_string(odom_T_base.x) + ", " + std::to_string(odom_T_base.y) + ", " +
        std::to_string(odom_T_base.theta) + "): local map refused, check the odometry driver's tf");
  if (!maps_.empty() && map.stamp < maps_.back().map.stamp)
    throw std::invalid_argument("MapFuser::addLocalMap: local map stamp " +
                                std::to_string(map.stamp) + " is older than the newest kept (" +
                                std::to_string(maps_.back().map.stamp) + ")");
  Entry e{map, odom_T_base, 0.0};
  if (!maps_.empty())
    e.travel_from_prev =
        (odom_T_base.translation() - maps_.back().odom_T_base.translation()).norm();
  maps_.push_back(e);
  while (maps_.size() > opt_.max_maps) maps_.pop_front();
  // Forget maps whose travel to the newest exceeds max_travel.
  for (;;) {
    double travel = 0.0;
    for (std::size_t i = 1; i < maps_.size(); ++i) travel += maps_[i].travel_from_prev;
    if (maps_.size() <= 1 || travel <= opt_.max_travel) break;
    maps_.pop_front();
  }
  // Headings older than the oldest map are no longer needed.
  while (!headings_.empty() &&
         headings_.front().stamp < maps_.front().map.stamp - opt_.heading_max_age)
    headings_.pop_front();
}

void MapFuser::addHeading(const HeadingObs& h) {
  if (!h.valid) return;
  headings_.push_back(h);
  while (headings_.size() > 64) headings_.pop_front();
}

std::vector<FloorPoint> fusePointSets(const std::vector<std::vector<FloorPoint>>& sets,
                                      const MapFuserOptions& opt) {
  std::vector<FloorPoint> fused;
  const double g2 = opt.gate_mahalanobis * opt.gate_mahalanobis;
  const double e2 = opt.gate_euclidean_max * opt.gate_euclidean_max;
  for (const auto& set : sets) {
    // Candidate pairs within both gates, matched greedily by Mahalanobis distance.
    struct Pair {
      double d2;
      std::size_t f, s;
    };
    std::vector<Pair> pairs;
    for (std::size_t s = 0; s < set.size(); ++s) {
      for (std::size_t f = 0; f < fused.size(); ++f) {
        const Eigen::Vector2d d = set[s].p - fused[f].p;
        if (d.squaredNorm() > e2) continue;
        const Eigen::Matrix2d S = set[s].cov + fused[f].cov;
        const double m2 = d.dot(S.inverse() * d);
        if (m2 <= g2) pairs.push_back({m2, f, s});
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d2 < b.d2; });
    std::vector<char> f_used(fused.size(), 0), s_used(set.size(), 0);
    for (const auto& pr : pairs) {
      if (f_used[pr.f] || s_used[pr.s]) continue;
      f_used[pr.f] = s_used[pr.s] = 1;
      FloorPoint& a = fused[pr.f];
      const FloorPoint& b = set[pr.s];
      const Eigen::Matrix2d Ia = a.cov.inverse(), Ib = b.cov.inverse();
      const Eigen::Matrix2d C = (Ia + Ib).inverse();
      a.p = C * (Ia * a.p + Ib * b.p);
      a.cov = C;
      const float na = static_cast<float>(a.observations), nb = static_cast<float>(b.observations);
      a.score = (na * a.score + nb * b.score) / (na + nb);
      a.contrast = (na * a.contrast + nb * b.contrast) / (na + nb);
      a.length_px = std::max(a.length_px, b.length_px);
      a.height_span = std::max(a.height_span, b.height_span);
      if (a.contrast_sign == 0) a.contrast_sign = b.contrast_sign;
      a.observations += b.observations;
    }
    for (std::size_t s = 0; s < set.size(); ++s)
      if (!s_used[s]) fused.push_back(set[s]);
  }
  return fused;
}

MatureMap MapFuser::mature() const {
  MatureMap out;
  if (maps_.empty()) return out;
  const Entry& newest = maps_.back();
  out.stamp = newest.map.stamp;
  out.maps_merged = static_cast<uint32_t>(maps_.size());
  const Pose2 base_T_odom = newest.odom_T_base.inverse();
  std::vector<std::vector<FloorPoint>> sets;
  std::vector<std::size_t> wall_map;  // which local map each of out.walls came from
  double travel_after = 0.0;          // path length from map i to the newest
  std::vector<double> travel(maps_.size(), 0.0);
  for (std::size_t i = maps_.size(); i-- > 0;) {
    travel[i] = travel_after;
    travel_after += maps_[i].travel_from_prev;
  }
  for (std::size_t i = 1; i < maps_.size(); ++i)
    out.distance_travelled += maps_[i].travel_from_prev;
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    const Pose2 T = base_T_odom * maps_[i].odom_T_base;  // newest base <- base at map i
    const Eigen::Matrix2d R = T.rotation();
    const double extra = opt_.odom_noise_per_m * travel[i];
    std::vector<FloorPoint> pts = maps_[i].map.points;
    for (auto& p : pts) {
      p.p = T * p.p;
      p.cov = R * p.cov * R.transpose() + Eigen::Matrix2d::Identity() * extra * extra;
    }
    sets.push_back(std::move(pts));
    for (ViewCone v : maps_[i].map.views) {
      v.origin = T * v.origin;
      v.yaw = wrapAngle(v.yaw + T.theta);
      out.views.push_back(v);
    }
    for (WallSegment w : maps_[i].map.walls) {
      w.a = T * w.a;
      w.b = T * w.b;
      w.normal = R * w.normal;
      w.cov = R * w.cov * R.transpose() + Eigen::Matrix2d::Identity() * extra * extra;
      w.sigma_normal = std::sqrt(w.sigma_normal * w.sigma_normal + extra * extra);
      w.sigma_along = std::sqrt(w.sigma_along * w.sigma_along + extra * extra);
      out.walls.push_back(w);
      wall_map.push_back(i);
    }
  }
  // Walls: kept when enough of the fused maps saw the same line.
  if (!out.walls.empty()) {
    const unsigned need_w = std::min<unsigned>(opt_.wall_min_observations, out.maps_merged);
    std::vector<WallSegment> kept;
    for (std::size_t i = 0; i < out.walls.size(); ++i) {
      std::vector<char> seen(maps_.size(), 0);
      seen[wall_map[i]] = 1;
      for (std::size_t j = 0; j < out.walls.size(); ++j)
        if (!seen[wall_map[j]] &&
            sameWallLine(out.walls[i], out.walls[j], opt_.wall_gate_angle, opt_.wall_gate_sigma))
          seen[wall_map[j]] = 1;
      WallSegment w = out.walls[i];
      w.observations = static_cast<uint32_t>(std::count(seen.begin(), seen.end(), 1));
      if (w.observations >= need_w) kept.push_back(w);
    }
    out.walls = std::move(kept);
  }
  std::vector<FloorPoint> fused = fusePointSets(sets, opt_);
  const unsigned need = std::min<unsigned>(opt_.min_observations, out.maps_merged);
  for (const auto& p : fused)
    if (p.observations >= need) out.points.push_back(p);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& h : headings_) {
    const double dt = std::abs(h.stamp - out.stamp);
    if (h.valid && dt <= opt_.heading_max_age && dt < best) {
      best = dt;
      out.heading = h;
    }
  }
  return out;
}

FloatGrid MapFuser::scoreGrid(const ScoreGridOptions& opt) const {
  return localScoreGrid(mature().points, opt);
}

}  // namespace edgeloc
