#include "edgeloc/core/observation_model.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

#include "edgeloc/core/registration.h"

namespace edgeloc {

void ObservationModelOptions::validate() const {
  auto bad = [](const char* f, const std::string& what) {
    throw std::invalid_argument(std::string("ObservationModelOptions.") + f + " " + what);
  };
  if (!(detection_probability > 0.0 && detection_probability < 1.0))
    bad("detection_probability", "must be in (0, 1)");
  if (!(spurious_probability >= 0.0 && spurious_probability < 1.0))
    bad("spurious_probability", "must be in [0, 1)");
  if (!(missing_probability >= 0.0 && missing_probability < 1.0))
    bad("missing_probability", "must be in [0, 1)");
  if (!(clutter_density > 0.0) || !std::isfinite(clutter_density))
    bad("clutter_density", "must be > 0 [1/m^2]");
  if (!(position_sigma > 0.0) || !std::isfinite(position_sigma))
    bad("position_sigma", "must be > 0 [m]");
  if (!(max_match_distance > 0.0) || !std::isfinite(max_match_distance))
    bad("max_match_distance", "must be > 0 [m]");
  if (!(view_margin_angle >= 0.0 && view_margin_angle < kPi / 4))
    bad("view_margin_angle", "must be in [0, pi/4) [rad]");
  if (!(view_margin_depth >= 0.0) || !std::isfinite(view_margin_depth))
    bad("view_margin_depth", "must be >= 0 [m]");
  if (min_views_expected < 1) bad("min_views_expected", "must be >= 1");
  if (!(robot_radius >= 0.0) || !std::isfinite(robot_radius))
    bad("robot_radius", "must be >= 0 [m]");
  if (!(door_close_radius >= 0.0) || !std::isfinite(door_close_radius))
    bad("door_close_radius", "must be >= 0 [m]");
  if (!(behind_wall_clutter_ratio > 0.0 && behind_wall_clutter_ratio <= 1.0))
    bad("behind_wall_clutter_ratio", "must be in (0, 1]");
  if (!(heading_outlier_probability >= 0.0 && heading_outlier_probability < 1.0))
    bad("heading_outlier_probability", "must be in [0, 1)");
  if (!(min_heading_std > 0.0) || !std::isfinite(min_heading_std))
    bad("min_heading_std", "must be > 0 [rad]");
  if (!std::isfinite(map_axis_offset)) bad("map_axis_offset", "must be finite [rad]");
  if (!(free_space_resolution > 0.0) || !std::isfinite(free_space_resolution))
    bad("free_space_resolution", "must be > 0 [m]");
  if (!(wall_detection_probability > 0.0 && wall_detection_probability <= 1.0))
    bad("wall_detection_probability", "must be in (0, 1]");
  if (!(wall_clutter_density > 0.0) || !std::isfinite(wall_clutter_density))
    bad("wall_clutter_density", "must be > 0 [1/m]");
  if (!(wall_position_sigma > 0.0) || !std::isfinite(wall_position_sigma))
    bad("wall_position_sigma", "must be > 0 [m]");
  if (!(wall_max_angle > 0.0 && wall_max_angle < kPi / 4))
    bad("wall_max_angle", "must be in (0, pi/4) [rad]");
  if (!(wall_max_distance > 0.0) || !std::isfinite(wall_max_distance))
    bad("wall_max_distance", "must be > 0 [m]");
  if (!(wall_min_overlap >= 0.0) || !std::isfinite(wall_min_overlap))
    bad("wall_min_overlap", "must be >= 0 [m]");
  if (!(wall_max_gain > 0.0) || !std::isfinite(wall_max_gain))
    bad("wall_max_gain", "must be > 0 [nats]");
}

namespace {
// b moved towards a by `by` [m] (the end of a sight line stops short of the edge it looks at, so
// the wall the edge stands on does not hide it).
Eigen::Vector2d shortened(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double by) {
  const Eigen::Vector2d d = b - a;
  const double n = d.norm();
  return n > by ? Eigen::Vector2d(a + d * ((n - by) / n)) : a;
}
constexpr double kSightShort = 0.03;  // [m]
}  // namespace

ObservationModel::ObservationModel(std::shared_ptr<const GlobalMap> map,
                                   const ObservationModelOptions& opt)
    : map_(std::move(map)), opt_(opt) {
  opt_.validate();
  if (!map_) throw std::invalid_argument("ObservationModel: a map is required");
  if (map_->edges.empty() && map_->walls.empty())
    throw std::invalid_argument("ObservationModel: the global map '" + map_->name + "' is empty");
  const Eigen::Vector4d b = map_->bounds();
  if (!b.allFinite()) throw std::invalid_argument("ObservationModel: map bounds are not finite");

  // Coarse buckets of edges and walls.
  const double margin = 1.0;
  x0_ = b[0] - margin;
  y0_ = b[1] - margin;
  const double w = b[2] - b[0] + 2 * margin, h = b[3] - b[1] + 2 * margin;
  cell_ = std::max(1.0, std::sqrt(w * h / 4.0e6));  // at most about 4 million buckets
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));
  edge_cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  wall_cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  auto cx = [&](double x) { return std::clamp(int((x - x0_) / cell_), 0, nx_ - 1); };
  auto cy = [&](double y) { return std::clamp(int((y - y0_) / cell_), 0, ny_ - 1); };
  for (int i = 0; i < static_cast<int>(map_->edges.size()); ++i)
    edge_cells_[cy(map_->edges[i].p.y()) * nx_ + cx(map_->edges[i].p.x())].push_back(i);
  for (int i = 0; i < static_cast<int>(map_->walls.size()); ++i) {
    const MapWall& wl = map_->walls[i];
    for (int y = cy(std::min(wl.a.y(), wl.b.y())); y <= cy(std::max(wl.a.y(), wl.b.y())); ++y)
      for (int x = cx(std::min(wl.a.x(), wl.b.x())); x <= cx(std::max(wl.a.x(), wl.b.x())); ++x)
        if (pointSegmentDistance(Eigen::Vector2d(x0_ + (x + 0.5) * cell_, y0_ + (y + 0.5) * cell_),
                                 wl.a, wl.b) <= cell_)
          wall_cells_[y * nx_ + x].push_back(i);
  }

  // Free space: wall slabs (within robot_radius of a face) and the outside of the building.
  const double r = opt_.free_space_resolution;
  const double gx0 = std::floor((b[0] - margin) / r) * r, gy0 = std::floor((b[1] - margin) / r) * r;
  const double gx1 = std::ceil((b[2] + margin) / r) * r, gy1 = std::ceil((b[3] + margin) / r) * r;
  free_ = mrpt::maps::COccupancyGridMap2D(float(gx0), float(gx1), float(gy0), float(gy1), float(r));
  const int sx = int(free_.getSizeX()), sy = int(free_.getSizeY());
  std::vector<std::uint8_t> slab(std::size_t(sx) * sy, 0), blocked(std::size_t(sx) * sy, 0);
  const double reach = std::max(opt_.robot_radius, opt_.door_close_radius);
  for (const MapWall& wl : map_->walls) {
    const int ix0 = std::max(0, free_.x2idx(std::min(wl.a.x(), wl.b.x()) - reach) - 1);
    const int ix1 = std::min(sx - 1, free_.x2idx(std::max(wl.a.x(), wl.b.x()) + reach) + 1);
    const int iy0 = std::max(0, free_.y2idx(std::min(wl.a.y(), wl.b.y()) - reach) - 1);
    const int iy1 = std::min(sy - 1, free_.y2idx(std::max(wl.a.y(), wl.b.y()) + reach) + 1);
    for (int y = iy0; y <= iy1; ++y)
      for (int x = ix0; x <= ix1; ++x) {
        const double d =
            pointSegmentDistance(Eigen::Vector2d(free_.idx2x(x), free_.idx2y(y)), wl.a, wl.b);
        const std::size_t k = std::size_t(y) * sx + x;
        if (d < opt_.robot_radius) slab[k] = 1;
        if (d < opt_.door_close_radius) blocked[k] = 1;
      }
  }
  std::vector<std::uint8_t> outside(std::size_t(sx) * sy, 0);
  if (opt_.door_close_radius > 0.0 && !map_->walls.empty()) {
    // Flood from the border through cells away from walls (door gaps closed), then grow the
    // flooded region back to the wall faces.
    std::deque<std::pair<int, int>> q;
    auto seed = [&](int x, int y) {
      const std::size_t k = std::size_t(y) * sx + x;
      if (!blocked[k] && !outside[k]) {
        outside[k] = 1;
        q.emplace_back(x, y);
      }
    };
    for (int x = 0; x < sx; ++x) seed(x, 0), seed(x, sy - 1);
    for (int y = 0; y < sy; ++y) seed(0, y), seed(sx - 1, y);
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    while (!q.empty()) {
      const auto [x, y] = q.front();
      q.pop_front();
      for (int k = 0; k < 4; ++k) {
        const int u = x + dx[k], v = y + dy[k];
        if (u >= 0 && v >= 0 && u < sx && v < sy) seed(u, v);
      }
    }
    // Grow by door_close_radius through non-slab cells (distance in 4-connected steps).
    const int steps = std::max(0, int(std::floor(opt_.door_close_radius / r)) - 1);
    std::vector<int> dist(std::size_t(sx) * sy, -1);
    for (std::size_t k = 0; k < outside.size(); ++k)
      if (outside[k]) {
        dist[k] = 0;
        q.emplace_back(int(k % sx), int(k / sx));
      }
    while (!q.empty()) {
      const auto [x, y] = q.front();
      q.pop_front();
      const int d0 = dist[std::size_t(y) * sx + x];
      if (d0 >= steps) continue;
      for (int k = 0; k < 4; ++k) {
        const int u = x + dx[k], v = y + dy[k];
        if (u < 0 || v < 0 || u >= sx || v >= sy) continue;
        const std::size_t kk = std::size_t(v) * sx + u;
        if (dist[kk] >= 0 || slab[kk]) continue;
        dist[kk] = d0 + 1;
        outside[kk] = 1;
        q.emplace_back(u, v);
      }
    }
    std::size_t open = 0, out = 0;
    for (std::size_t k = 0; k < outside.size(); ++k)
      if (!slab[k]) {
        ++open;
        out += outside[k];
      }
    // Walls that do not close the building let the flood in everywhere: no outside test then.
    outside_known_ = open > 0 && out < 0.9 * open;
  }
  for (int y = 0; y < sy; ++y)
    for (int x = 0; x < sx; ++x) {
      const std::size_t k = std::size_t(y) * sx + x;
      const bool ok = !slab[k] && !(outside_known_ && outside[k]);
      free_.setCell(x, y, ok ? 1.0f : 0.0f);
    }
}

bool ObservationModel::isFree(const Eigen::Vector2d& p) const {
  if (!p.allFinite()) return false;
  const int x = free_.x2idx(p.x()), y = free_.y2idx(p.y());
  if (x < 0 || y < 0 || x >= int(free_.getSizeX()) || y >= int(free_.getSizeY())) return false;
  return free_.getCell(x, y) > 0.5f;
}

void ObservationModel::indexCandidates(const Eigen::Vector2d& c, double radius,
                                       std::vector<int>* edges, std::vector<int>* walls) const {
  const int x0 = std::clamp(int((c.x() - radius - x0_) / cell_), 0, nx_ - 1);
  const int x1 = std::clamp(int((c.x() + radius - x0_) / cell_), 0, nx_ - 1);
  const int y0 = std::clamp(int((c.y() - radius - y0_) / cell_), 0, ny_ - 1);
  const int y1 = std::clamp(int((c.y() + radius - y0_) / cell_), 0, ny_ - 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::size_t k = std::size_t(y) * nx_ + x;
      if (edges)
        for (int i : edge_cells_[k])
          if ((map_->edges[i].p - c).norm() <= radius) edges->push_back(i);
      if (walls) walls->insert(walls->end(), wall_cells_[k].begin(), wall_cells_[k].end());
    }
  if (walls) {
    std::sort(walls->begin(), walls->end());
    walls->erase(std::unique(walls->begin(), walls->end()), walls->end());
  }
}

bool ObservationModel::crosses(const std::vector<int>& walls, const Eigen::Vector2d& a,
                               const Eigen::Vector2d& b) const {
  if ((b - a).squaredNorm() == 0.0) return false;
  for (int i : walls)
    if (segmentCrossesSegment(a, b, map_->walls[i].a, map_->walls[i].b)) return true;
  return false;
}

bool ObservationModel::inSight(const std::vector<int>& walls, const Eigen::Vector2d& from,
                               const Eigen::Vector2d& e) const {
  // A plan's edge and the wall faces it bounds are surveyed apart: with its survey error an
  // edge at a corner may lie a few centimetres inside its own wall, and a sight line that
  // grazes a face crosses it far before the edge for a millimetre of tilt. The edge is in sight
  // when the line to it, stopping 2.5 position_sigma short, is clear, or the line to a point
  // 2.5 position_sigma to either side of it (a thick ray): only a wall that covers the edge
  // and its surroundings hides it (a pillar's back corner stays hidden behind 0.4 m of pillar).
  const double tol = std::max(kSightShort, 2.5 * opt_.position_sigma);
  if (!crosses(walls, from, shortened(from, e, tol))) return true;
  const Eigen::Vector2d d = e - from;
  const double n = d.norm();
  if (!(n > tol)) return false;
  const Eigen::Vector2d side = Eigen::Vector2d(-d.y(), d.x()) * (tol / n);
  return !crosses(walls, from, shortened(from, e + side, kSightShort)) ||
         !crosses(walls, from, shortened(from, e - side, kSightShort));
}

bool ObservationModel::occluded(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  std::vector<int> walls;
  indexCandidates(0.5 * (a + b), 0.5 * (b - a).norm() + cell_, nullptr, &walls);
  return crosses(walls, a, b);
}

bool ObservationModel::motionAllowed(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  return isFree(b) && !occluded(a, b);
}

std::vector<WallMatch> ObservationModel::matchWalls(const std::vector<WallSegment>& segs,
                                                    const Eigen::Vector2d& cam, const Pose2& pose,
                                                    const Eigen::Matrix3d& pose_cov,
                                                    int* behind) const {
  if (behind) *behind = 0;
  if (!opt_.use_walls || segs.empty() || !pose.translation().allFinite() ||
      !std::isfinite(pose.theta))
    return {};
  double radius = 1.0;
  for (const WallSegment& w : segs)
    if (w.a.allFinite() && w.b.allFinite()) radius = std::max({radius, w.a.norm(), w.b.norm()});
  std::vector<int> walls;
  indexCandidates(pose.translation(), radius + opt_.wall_max_distance, nullptr, &walls);
  return matchWallsIn(segs, walls, pose * cam, pose, pose_cov, behind);
}

std::vector<WallMatch> ObservationModel::matchWallsIn(const std::vector<WallSegment>& segs,
                                                      const std::vector<int>& walls,
                                                      const Eigen::Vector2d& cam, const Pose2& pose,
                                                      const Eigen::Matrix3d& pose_cov,
                                                      int* behind) const {
  if (behind) *behind = 0;
  std::vector<WallMatch> out;
  if (!opt_.use_walls || segs.empty()) return out;
  const Eigen::Matrix2d R = pose.rotation();
  const double cos_max = std::cos(opt_.wall_max_angle);
  const double wall_var = opt_.wall_position_sigma * opt_.wall_position_sigma;
  const bool with_pose = pose_cov.allFinite() && !pose_cov.isZero();
  // Per face: its sightings (residual, variance without the pose, jacobian).
  struct Sighting {
    double r, v, m2;
    Eigen::RowVector3d H;
  };
  std::vector<std::vector<Sighting>> acc(walls.size());
  for (const WallSegment& s : segs) {
    if (!s.valid()) continue;
    const Eigen::Vector2d A = pose * s.a, B = pose * s.b, M = pose * s.midpoint();
    const Eigen::Vector2d N = R * s.normal;
    const double line_var = s.sigma_normal * s.sigma_normal + wall_var;
    const Eigen::Vector2d rm = R * s.midpoint();
    int best = -1;
    double best_m2 = std::numeric_limits<double>::infinity(), best_r = 0.0;
    Eigen::RowVector3d best_H;
    for (std::size_t k = 0; k < walls.size(); ++k) {
      const MapWall& wl = map_->walls[walls[k]];
      const Eigen::Vector2d d = wl.b - wl.a;
      const double len = d.norm();
      if (!(len > 1e-6)) continue;
      const Eigen::Vector2d t = d / len;
      Eigen::Vector2d n(-t.y(), t.x());
      const double side = n.dot(wl.a - cam);
      if (std::abs(side) < 1e-3) continue;  // the camera on the face's line
      if (side < 0.0) n = -n;               // away from the camera
      if (N.dot(n) < cos_max) continue;
      const double r = n.dot(M - wl.a);
      if (std::abs(r) > opt_.wall_max_distance) continue;
      double sa = t.dot(A - wl.a), sb = t.dot(B - wl.a);
      if (sa > sb) std::swap(sa, sb);
      const double overlap = std::min(sb, len) - std::max(sa, 0.0);
      if (overlap < std::min(opt_.wall_min_overlap, 0.5 * (sb - sa))) continue;
      Eigen::RowVector3d H;
      H << n.x(), n.y(), n.x() * -rm.y() + n.y() * rm.x();
      double v = line_var;
      if (with_pose) v += H * pose_cov * H.transpose();
      const double m2 = r * r / v;
      if (m2 >= best_m2) continue;
      // The face behind the line must be in sight from the camera (not another wall between).
      const Eigen::Vector2d foot = M - r * n;
      if (crosses(walls, cam, shortened(cam, foot, kSightShort))) continue;
      best = static_cast<int>(k);
      best_m2 = m2;
      best_r = r;
      best_H = H;
    }
    if (best < 0) {
      if (behind) {
        const double slack = std::clamp(2.5 * std::sqrt(line_var), kSightShort, 0.3);
        if (crosses(walls, cam, shortened(cam, M, slack))) ++*behind;
      }
      continue;
    }
    acc[best].push_back({best_r, line_var, best_m2, best_H});
  }
  const double base = std::log(opt_.wall_detection_probability) -
                      std::log(opt_.wall_clutter_density) - 0.5 * std::log(2.0 * kPi);
  for (std::size_t k = 0; k < walls.size(); ++k) {
    if (acc[k].empty()) continue;
    // The sightings of one face that agree with its best (nearest) one: a floor tile's edge or
    // a mat 10-30 cm in front of the face is another line, not a second look at the junction.
    const Sighting& anchor =
        *std::min_element(acc[k].begin(), acc[k].end(),
                          [](const Sighting& a, const Sighting& b) { return a.m2 < b.m2; });
    int n = 0;
    double w = 0.0, r = 0.0;
    Eigen::RowVector3d H = Eigen::RowVector3d::Zero();
    for (const Sighting& s : acc[k]) {
      if (std::abs(s.r - anchor.r) > 3.0 * std::sqrt(s.v + anchor.v)) continue;
      ++n;
      w += 1.0 / s.v;
      r += s.r / s.v;
      H += s.H / s.v;
    }
    WallMatch m;
    m.wall = walls[k];
    m.sightings = n;
    m.residual = r / w;
    m.jacobian = H / w;
    // The sightings share the camera's height and tilt error: taken as one line of their mean
    // variance (n / sum(1 / v)), not as n independent ones.
    m.variance = n / w;
    double v = m.variance;
    if (with_pose) v += m.jacobian * pose_cov * m.jacobian.transpose();
    m.gain =
        std::min(base - 0.5 * std::log(v) - 0.5 * m.residual * m.residual / v, opt_.wall_max_gain);
    // Only a face that explains its lines better than clutter does: its term is a max over the
    // two explanations, and the tracker must not be pulled by lines the model calls clutter.
    if (m.gain > 0.0) out.push_back(m);
  }
  return out;
}

ViewEvaluation ObservationModel::evaluate(const std::vector<FloorPoint>& points,
                                          const std::vector<ViewCone>& views, const Pose2& pose,
                                          const HeadingObs& heading,
                                          const Eigen::Matrix3d& pose_cov,
                                          const std::vector<WallSegment>* wall_segs) const {
  ViewEvaluation ev;
  ev.points = static_cast<int>(points.size());
  ev.point_edge.assign(points.size(), -1);
  ev.point_gain.assign(points.size(), 0.0);
  ev.point_var.assign(points.size(), 0.0);
  ev.position_var = opt_.position_sigma * opt_.position_sigma;
  if (!isFree(pose.translation()) || !std::isfinite(pose.theta)) {
    ev.possible = false;
    ev.log_likelihood = -std::numeric_limits<double>::infinity();
    return ev;
  }
  std::vector<ViewCone> vm;
  double radius = 5.0;
  for (const ViewCone& v : views) {
    if (!v.valid()) continue;
    ViewCone w = v;
    w.origin = pose * v.origin;
    w.yaw = wrapAngle(v.yaw + pose.theta);
    vm.push_back(w);
    radius = std::max(radius,
                      (w.origin - pose.translation()).norm() + v.max_depth / std::cos(v.half_fov));
  }
  radius += opt_.max_match_distance;
  const Eigen::Vector2d cam = vm.empty() ? pose.translation() : vm.back().origin;
  std::vector<int> edges, walls;
  indexCandidates(pose.translation(), radius, &edges, &walls);

  const double pd = opt_.detection_probability * (1.0 - opt_.spurious_probability);
  const double log_miss = std::log(1.0 - pd);
  ev.miss_term = log_miss;
  const unsigned need =
      std::min<unsigned>(opt_.min_views_expected, static_cast<unsigned>(vm.size()));
  std::vector<char> assignable(edges.size(), 0), expected(edges.size(), 0);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Eigen::Vector2d& e = map_->edges[edges[i]].p;
    assignable[i] = inSight(walls, cam, e);
    if (vm.empty()) continue;
    unsigned in = 0;
    for (std::size_t k = 0; k < vm.size(); ++k) {
      if (!vm[k].contains(e, opt_.view_margin_angle, opt_.view_margin_depth)) continue;
      const bool newest = k + 1 == vm.size();
      if (newest ? assignable[i] : inSight(walls, vm[k].origin, e)) ++in;
    }
    if (in >= need) {
      expected[i] = 1;
      ++ev.expected;
      ev.log_likelihood += log_miss;
    }
  }
  struct Pair {
    double gain;
    int point, edge;
  };
  std::vector<Pair> pairs;
  const double sigma2 = opt_.position_sigma * opt_.position_sigma;
  const double base = std::log(pd) - std::log(opt_.clutter_density) - std::log(2.0 * kPi);
  const double max_d2 = opt_.max_match_distance * opt_.max_match_distance;
  const double cap = opt_.missing_probability > 0.0 ? -std::log(opt_.missing_probability)
                                                    : std::numeric_limits<double>::infinity();
  const Eigen::Matrix2d R = pose.rotation();
  for (int j = 0; j < ev.points; ++j) {
    const Eigen::Vector2d q = pose * points[j].p;
    if (!q.allFinite()) continue;
    Eigen::Matrix2d S = R * points[j].cov * R.transpose();
    if (!S.allFinite()) S.setZero();
    S += Eigen::Matrix2d::Identity() * sigma2;
    if (pose_cov.allFinite() && !pose_cov.isZero()) {
      // q = R(theta) p + t: dq / d(x, y, theta) = [I | R' p].
      const Eigen::Vector2d rp = R * points[j].p;
      Eigen::Matrix<double, 2, 3> J;
      J << 1.0, 0.0, -rp.y(), 0.0, 1.0, rp.x();
      S += J * pose_cov * J.transpose();
    }
    ev.point_var[j] = std::max(0.0, 0.5 * S.trace() - sigma2);
    // A point on a wall's face may lie a little behind it (stereo range noise, 8 cm at 4 m):
    // the sight line stops 2.5 sigma short of it.
    const double slack = std::clamp(2.5 * std::sqrt(S.trace()), kSightShort, 0.3);
    if (crosses(walls, cam, shortened(cam, q, slack))) {
      ++ev.behind_wall;
      ev.point_gain[j] = std::log(opt_.behind_wall_clutter_ratio);
      ev.log_likelihood += ev.point_gain[j];
      continue;
    }
    const double det = S.determinant();
    if (!(det > 0.0)) continue;
    const Eigen::Matrix2d Si = S.inverse();
    for (std::size_t i = 0; i < edges.size(); ++i) {
      if (!assignable[i]) continue;
      const Eigen::Vector2d d = q - map_->edges[edges[i]].p;
      if (d.squaredNorm() > max_d2) continue;
      const double term = std::min(base - 0.5 * std::log(det) - 0.5 * d.dot(Si * d), cap);
      const double gain = term - (expected[i] ? log_miss : 0.0);
      if (gain > 0.0) pairs.push_back({gain, j, static_cast<int>(i)});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.gain > b.gain; });
  std::vector<char> p_used(points.size(), 0), e_used(edges.size(), 0);
  int matched_expected = 0;
  for (const Pair& pr : pairs) {
    if (p_used[pr.point] || e_used[pr.edge]) continue;
    p_used[pr.point] = e_used[pr.edge] = 1;
    ev.log_likelihood += pr.gain;
    ev.point_edge[pr.point] = edges[pr.edge];
    ev.point_gain[pr.point] = pr.gain;
    ++ev.matched;
    matched_expected += expected[pr.edge];
  }
  ev.missed = ev.expected - matched_expected;
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (expected[i] && !e_used[i]) ev.missed_edges.push_back(edges[i]);
  if (heading.valid && std::isfinite(heading.heading)) {
    const double r = resolveManhattanAmbiguity(heading.heading + opt_.map_axis_offset, pose.theta);
    ev.heading_error = angleDiff(r, pose.theta);
    double var = std::max(std::isfinite(heading.variance) ? heading.variance : 0.0,
                          opt_.min_heading_std * opt_.min_heading_std);
    if (std::isfinite(pose_cov(2, 2)) && pose_cov(2, 2) > 0.0) var += pose_cov(2, 2);
    const double e = opt_.heading_outlier_probability;
    const double n =
        std::exp(-0.5 * ev.heading_error * ev.heading_error / var) / std::sqrt(2.0 * kPi * var);
    ev.log_likelihood += std::log((1.0 - e) * n * (kPi / 2.0) + e);
  }
  if (wall_segs && opt_.use_walls && !wall_segs->empty()) {
    ev.wall_segments = static_cast<int>(wall_segs->size());
    double wr = 0.0;
    for (const WallSegment& w : *wall_segs)
      if (w.valid()) wr = std::max({wr, w.a.norm(), w.b.norm()});
    std::vector<int> wcand = walls;
    if (wr + opt_.wall_max_distance > radius) {
      wcand.clear();
      indexCandidates(pose.translation(), wr + opt_.wall_max_distance, nullptr, &wcand);
    }
    const Eigen::Vector2d wcam = views.empty() || !views.back().valid()
                                     ? pose.translation()
                                     : Eigen::Vector2d(pose * views.back().origin);
    ev.wall_matches = matchWallsIn(*wall_segs, wcand, wcam, pose, pose_cov, &ev.walls_behind);
    for (const WallMatch& m : ev.wall_matches) {
      ev.walls_matched += m.sightings;
      ev.wall_log_likelihood += m.gain;
    }
    ev.wall_log_likelihood += ev.walls_behind * std::log(opt_.behind_wall_clutter_ratio);
    ev.log_likelihood += ev.wall_log_likelihood;
  }
  return ev;
}

}  // namespace edgeloc
