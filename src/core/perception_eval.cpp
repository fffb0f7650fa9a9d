#include "edgeloc/core/perception_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "edgeloc/core/world.h"

namespace edgeloc {

void PerceptionEvalOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("PerceptionEvalOptions." + f + ": " + why);
  };
  if (!(match_gate > 0) || !std::isfinite(match_gate)) bad("match_gate", "must be > 0 [m]");
  if (!(min_range >= 0) || !std::isfinite(min_range)) bad("min_range", "must be >= 0 [m]");
  if (!(max_range > min_range) || !std::isfinite(max_range))
    bad("max_range", "must be > min_range [m]");
  if (!(fov_margin_px >= 0) || !std::isfinite(fov_margin_px))
    bad("fov_margin_px", "must be >= 0 [px]");
  if (!(occlusion_margin >= 0) || !std::isfinite(occlusion_margin))
    bad("occlusion_margin", "must be >= 0 [m]");
  if (!(band_min >= 0) || !std::isfinite(band_min)) bad("band_min", "must be >= 0 [m]");
  if (!(band_max > band_min) || !std::isfinite(band_max)) bad("band_max", "must be > band_min [m]");
  if (!(isolation_distance >= 0) || !std::isfinite(isolation_distance))
    bad("isolation_distance", "must be >= 0 [m]");
}

PerceptionTruth perceptionTruthFromWorld(const World& world, bool unmapped_optional) {
  PerceptionTruth t;
  t.map = deriveGlobalMap(world);
  // A see-through glass pane (an opening's `glass`) hides nothing: the stereo sees, and matches,
  // the edges behind it, and its face has no floor-wall junction a camera sees. Its outline
  // segments stay walls of the localizer's map (deriveGlobalMap: the robot cannot pass).
  std::vector<MapWall> walls;
  for (const MapWall& mw : t.map.walls) {
    bool on_pane = false;
    for (const Wall& w : world.walls) {
      const Eigen::Vector2d d = w.direction(), n = w.leftNormal();
      for (const WallOpening& o : w.openings) {
        if (!o.glass || !o.door) continue;
        const Eigen::Vector2d off = w.doorPanelOffsets(o);
        auto inside = [&](const Eigen::Vector2d& p) {
          const double s = (p - w.from).dot(d), q = (p - w.from).dot(n);
          constexpr double tol = 2e-3;
          return s > o.at - tol && s < o.at + o.width + tol && q > off.x() - tol &&
                 q < off.y() + tol;
        };
        if (inside(mw.a) && inside(mw.b)) on_pane = true;
      }
    }
    if (!on_pane) walls.push_back(mw);
  }
  t.map.walls.swap(walls);
  if (unmapped_optional)
    for (const Box& b : world.unmapped)
      for (const Eigen::Vector2d& c : b.corners()) t.optional_edges.push_back(c);
  return t;
}

namespace {

void checkView(const PerceptionView& v) {
  if (!(v.left.P(0, 0) > 0) || v.left.width <= 0)
    throw std::invalid_argument(
        "PerceptionView.left: camera_info needs a projection matrix P and a width");
  if (!(v.baseline >= 0) || !std::isfinite(v.baseline))
    throw std::invalid_argument("PerceptionView.baseline: must be >= 0 [m]");
  if (!v.base_to_left_optical.matrix().allFinite())
    throw std::invalid_argument("PerceptionView.base_to_left_optical: not finite");
}

}  // namespace

std::vector<double> visibleEdgeRanges(const PerceptionTruth& truth, const PerceptionView& view,
                                      const PerceptionEvalOptions& o) {
  o.validate();
  checkView(view);
  const Eigen::Isometry3d map_to_base = view.map_to_base.toIsometry();
  const Eigen::Isometry3d map_to_cam = map_to_base * view.base_to_left_optical;
  const Eigen::Isometry3d cam_from_map = map_to_cam.inverse();
  const Eigen::Vector3d c = map_to_cam.translation();
  const Eigen::Vector2d c2 = c.head<2>();
  const double fx = view.left.P(0, 0), cx = view.left.P(0, 2);
  const double umin = o.fov_margin_px, umax = view.left.width - 1 - o.fov_margin_px;
  std::vector<double> out(truth.map.edges.size(), -1.0);
  for (size_t i = 0; i < truth.map.edges.size(); ++i) {
    const Eigen::Vector2d e = truth.map.edges[i].p;
    const Eigen::Vector3d q = cam_from_map * Eigen::Vector3d(e.x(), e.y(), c.z());
    if (q.z() <= 1e-6) continue;
    const double u = cx + fx * q.x() / q.z();
    if (u < umin || u > umax) continue;
    const double u_right = u - fx * view.baseline / q.z();
    if (u_right < umin || u_right > umax) continue;
    const Eigen::Vector2d d = e - c2;
    const double range = d.norm();
    if (range > o.occlusion_margin) {
      const Eigen::Vector2d end = e - d / range * o.occlusion_margin;
      if (truth.map.crossesWall(c2, end)) continue;
    }
    out[i] = range;
  }
  return out;
}

void EdgeContrastOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("EdgeContrastOptions." + f + ": " + why);
  };
  if (!(offset_px > 0) || !std::isfinite(offset_px)) bad("offset_px", "must be > 0 [px]");
  if (!std::isfinite(z_min)) bad("z_min", "must be finite [m]");
  if (!(z_max > z_min) || !std::isfinite(z_max)) bad("z_max", "must be > z_min [m]");
  if (!(z_step > 0) || !std::isfinite(z_step)) bad("z_step", "must be > 0 [m]");
  if (!(window_m >= z_step) || !std::isfinite(window_m)) bad("window_m", "must be >= z_step [m]");
}

double trueEdgeImageContrast(const cv::Mat& img, const PerceptionView& view,
                             const Eigen::Vector2d& edge, const EdgeContrastOptions& o) {
  o.validate();
  checkView(view);
  if (img.type() != CV_8UC1 || img.empty())
    throw std::invalid_argument("trueEdgeImageContrast: the image must be CV_8UC1 (mono8)");
  const Eigen::Isometry3d cam_from_map =
      (view.map_to_base.toIsometry() * view.base_to_left_optical).inverse();
  const double fx = view.left.P(0, 0), fy = view.left.P(1, 1), cx = view.left.P(0, 2),
               cy = view.left.P(1, 2);
  auto grey = [&](double u, double v) {  // bilinear; the caller keeps (u, v) inside
    const int u0 = int(std::floor(u)), v0 = int(std::floor(v));
    const double a = u - u0, b = v - v0;
    const int u1 = std::min(u0 + 1, img.cols - 1), v1 = std::min(v0 + 1, img.rows - 1);
    return (1 - b) * ((1 - a) * img.at<uchar>(v0, u0) + a * img.at<uchar>(v0, u1)) +
           b * ((1 - a) * img.at<uchar>(v1, u0) + a * img.at<uchar>(v1, u1));
  };
  // |step| at each height, NaN where the line is behind the camera or off the image.
  const int n = int(std::floor((o.z_max - o.z_min) / o.z_step)) + 1;
  std::vector<double> step(n, std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d q =
        cam_from_map * Eigen::Vector3d(edge.x(), edge.y(), o.z_min + k * o.z_step);
    if (q.z() <= 1e-6) continue;
    const double u = cx + fx * q.x() / q.z(), v = cy + fy * q.y() / q.z();
    if (u - o.offset_px < 0 || u + o.offset_px > img.cols - 1 || v < 0 || v > img.rows - 1)
      continue;
    step[k] = std::abs(grey(u + o.offset_px, v) - grey(u - o.offset_px, v));
  }
  const int w = std::max(1, int(std::lround(o.window_m / o.z_step)));
  double best = -1.0;
  std::vector<double> win;
  for (int k0 = 0; k0 + w <= n; ++k0) {
    win.clear();
    for (int k = k0; k < k0 + w; ++k)
      if (std::isfinite(step[k])) win.push_back(step[k]);
    if (int(win.size()) < w) continue;  // the whole window must be in the image
    std::nth_element(win.begin(), win.begin() + w / 2, win.end());
    best = std::max(best, win[w / 2]);
  }
  return best;
}

PerceptionFrameResult evaluatePerceptionFrame(const PerceptionTruth& truth,
                                              const PerceptionView& view,
                                              const std::vector<Eigen::Vector2d>& points_base,
                                              const PerceptionEvalOptions& o) {
  const std::vector<double> ranges = visibleEdgeRanges(truth, view, o);
  PerceptionFrameResult r;
  r.stamp = view.stamp;
  r.points = int(points_base.size());
  r.points_map.reserve(points_base.size());
  for (const auto& p : points_base) r.points_map.push_back(view.map_to_base * p);
  const Eigen::Vector2d c2 =
      (view.map_to_base.toIsometry() * view.base_to_left_optical).translation().head<2>();

  // Candidate pairs within the gate, nearest first; each point and each edge used once.
  struct Pair {
    double dist;
    int point, edge;
  };
  std::vector<Pair> pairs;
  for (int k = 0; k < r.points; ++k) {
    const Eigen::Vector2d& p = r.points_map[k];
    for (size_t i = 0; i < ranges.size(); ++i) {
      if (ranges[i] < 0) continue;
      const double d = (p - truth.map.edges[i].p).norm();
      if (d <= o.match_gate) pairs.push_back({d, k, int(i)});
    }
    for (size_t i = 0; i < truth.optional_edges.size(); ++i) {
      const double d = (p - truth.optional_edges[i]).norm();
      if (d <= o.match_gate) pairs.push_back({d, k, -1 - int(i)});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& a, const Pair& b) { return a.dist < b.dist; });
  std::vector<char> point_used(r.points, 0), edge_used(ranges.size(), 0),
      opt_used(truth.optional_edges.size(), 0);
  for (const Pair& pr : pairs) {
    if (point_used[pr.point]) continue;
    char& used = pr.edge >= 0 ? edge_used[pr.edge] : opt_used[-1 - pr.edge];
    if (used) continue;
    used = 1;
    point_used[pr.point] = 1;
    PerceptionMatch m;
    m.point = pr.point;
    m.edge = pr.edge;
    m.error = pr.dist;
    const Eigen::Vector2d e =
        pr.edge >= 0 ? truth.map.edges[pr.edge].p : truth.optional_edges[-1 - pr.edge];
    m.range = (e - c2).norm();
    m.range_error = (r.points_map[pr.point] - c2).norm() - m.range;
    r.matches.push_back(m);
  }
  std::sort(r.matches.begin(), r.matches.end(),
            [](const PerceptionMatch& a, const PerceptionMatch& b) { return a.point < b.point; });
  r.matched_points = int(r.matches.size());
  for (int k = 0; k < r.points; ++k)
    if (!point_used[k]) r.false_points.push_back(k);
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (ranges[i] < o.min_range || ranges[i] > o.max_range) continue;
    r.visible_edge_indices.push_back(int(i));
    r.visible_edge_ranges.push_back(ranges[i]);
    bool isolated = true;
    for (size_t j = 0; j < ranges.size() && isolated; ++j)
      if (j != i && ranges[j] >= 0 &&
          (truth.map.edges[j].p - truth.map.edges[i].p).norm() < o.isolation_distance)
        isolated = false;
    r.visible_edge_isolated.push_back(isolated);
    if (edge_used[i])
      ++r.matched_visible;
    else
      r.missed_edges.push_back(int(i));
  }
  r.visible_edges = int(r.visible_edge_indices.size());
  return r;
}

PerceptionScore::PerceptionScore(const PerceptionEvalOptions& options) : o_(options) {
  o_.validate();
}

void PerceptionScore::add(const PerceptionFrameResult& f) {
  ++frames_;
  points_ += f.points;
  matched_points_ += f.matched_points;
  visible_ += f.visible_edges;
  matched_visible_ += f.matched_visible;
  for (const auto& m : f.matches) {
    errors_.emplace_back(m.range, m.error);
    range_errors_.emplace_back(m.range, m.range_error);
  }
  for (size_t i = 0; i < f.visible_edge_indices.size(); ++i) {
    const bool missed = std::find(f.missed_edges.begin(), f.missed_edges.end(),
                                  f.visible_edge_indices[i]) != f.missed_edges.end();
    visible_ranges_.emplace_back(f.visible_edge_ranges[i], !missed);
    if (i < f.visible_edge_isolated.size() && f.visible_edge_isolated[i]) {
      ++isolated_visible_;
      isolated_matched_ += !missed;
    }
  }
}

double PerceptionScore::precision() const {
  return points_ ? double(matched_points_) / points_ : 1.0;
}

double PerceptionScore::recall() const {
  return visible_ ? double(matched_visible_) / visible_ : 1.0;
}

double PerceptionScore::recallIsolated() const {
  return isolated_visible_ ? double(isolated_matched_) / isolated_visible_ : 1.0;
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t n = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + n, v.end());
  if (v.size() % 2) return v[n];
  const double hi = v[n];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + n));
}
}  // namespace

double PerceptionScore::medianError() const {
  return medianErrorInRange(-std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity());
}

double PerceptionScore::medianErrorInRange(double lo, double hi, long* count) const {
  std::vector<double> v;
  for (const auto& e : errors_)
    if (e.first >= lo && e.first <= hi) v.push_back(e.second);
  if (count) *count = long(v.size());
  return median(v);
}

double PerceptionScore::medianErrorInBand(long* count) const {
  return medianErrorInRange(o_.band_min, o_.band_max, count);
}

double PerceptionScore::medianRangeErrorInRange(double lo, double hi) const {
  std::vector<double> v;
  for (const auto& e : range_errors_)
    if (e.first >= lo && e.first <= hi) v.push_back(e.second);
  return median(v);
}

double PerceptionScore::recallInRange(double lo, double hi) const {
  long n = 0, m = 0;
  for (const auto& v : visible_ranges_)
    if (v.first >= lo && v.first <= hi) {
      ++n;
      m += v.second;
    }
  return n ? double(m) / n : std::numeric_limits<double>::quiet_NaN();
}

void WallEvalOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("WallEvalOptions." + f + ": " + why);
  };
  if (!(gate > 0) || !std::isfinite(gate)) bad("gate", "must be > 0 [m]");
  if (!(search_gate >= gate) || !std::isfinite(search_gate))
    bad("search_gate", "must be >= gate [m]");
  if (!(max_angle > 0) || !(max_angle < kPi / 2)) bad("max_angle", "must be in (0, pi/2) [rad]");
  if (!(min_overlap >= 0) || !std::isfinite(min_overlap)) bad("min_overlap", "must be >= 0 [m]");
  if (!(band_min >= 0) || !std::isfinite(band_min)) bad("band_min", "must be >= 0 [m]");
  if (!(band_max > band_min) || !std::isfinite(band_max)) bad("band_max", "must be > band_min [m]");
}

WallFrameResult evaluateWallFrame(const PerceptionTruth& truth, const PerceptionView& view,
                                  const std::vector<WallSegment>& walls, const WallEvalOptions& o) {
  o.validate();
  checkView(view);
  WallFrameResult r;
  r.stamp = view.stamp;
  r.segments = int(walls.size());
  const Eigen::Vector2d c2 =
      (view.map_to_base.toIsometry() * view.base_to_left_optical).translation().head<2>();
  const double cos_max = std::cos(o.max_angle);
  for (int k = 0; k < r.segments; ++k) {
    const Eigen::Vector2d a = view.map_to_base * walls[k].a, b = view.map_to_base * walls[k].b;
    r.segments_map.emplace_back(a, b);
    const Eigen::Vector2d mid = 0.5 * (a + b);
    WallSegmentMatch m;
    m.segment = k;
    m.range = (mid - c2).norm();
    const Eigen::Vector2d sd =
        (b - a).norm() > 0 ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d::UnitX();
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < truth.map.walls.size(); ++i) {
      const MapWall& w = truth.map.walls[i];
      const double len = (w.b - w.a).norm();
      if (len <= 0) continue;
      const Eigen::Vector2d t = (w.b - w.a) / len;
      if (std::abs(t.dot(sd)) < cos_max) continue;
      const double sa = t.dot(a - w.a), sb = t.dot(b - w.a);
      const double overlap = std::min(len, std::max(sa, sb)) - std::max(0.0, std::min(sa, sb));
      if (!(overlap > o.min_overlap)) continue;
      Eigen::Vector2d n(-t.y(), t.x());
      if (n.dot(w.a - c2) < 0) n = -n;  // away from the camera
      const double e = n.dot(mid - w.a);
      if (std::abs(e) > o.search_gate || std::abs(e) >= std::abs(best)) continue;
      best = e;
      m.wall = int(i);
      m.error = e;
      m.overlap = overlap;
    }
    m.correct = m.wall >= 0 && std::abs(m.error) <= o.gate;
    r.correct += m.correct;
    r.matches.push_back(m);
  }
  return r;
}

WallScore::WallScore(const WallEvalOptions& options) : o_(options) { o_.validate(); }

void WallScore::add(const WallFrameResult& f) {
  ++frames_;
  all_.insert(all_.end(), f.matches.begin(), f.matches.end());
}

long WallScore::correct() const {
  return long(
      std::count_if(all_.begin(), all_.end(), [](const WallSegmentMatch& m) { return m.correct; }));
}

double WallScore::precision() const {
  return all_.empty() ? std::numeric_limits<double>::quiet_NaN() : double(correct()) / all_.size();
}

double WallScore::precisionInRange(double lo, double hi, long* count) const {
  long n = 0, c = 0;
  for (const auto& m : all_)
    if (m.range >= lo && m.range <= hi) {
      ++n;
      c += m.correct;
    }
  if (count) *count = n;
  return n ? double(c) / n : std::numeric_limits<double>::quiet_NaN();
}

double WallScore::medianAbsErrorInRange(double lo, double hi, long* count) const {
  std::vector<double> v;
  for (const auto& m : all_)
    if (m.wall >= 0 && m.range >= lo && m.range <= hi) v.push_back(std::abs(m.error));
  if (count) *count = long(v.size());
  return median(v);
}

double WallScore::medianErrorInRange(double lo, double hi) const {
  std::vector<double> v;
  for (const auto& m : all_)
    if (m.wall >= 0 && m.range >= lo && m.range <= hi) v.push_back(m.error);
  return median(v);
}

}  // namespace edgeloc
