#include "edgeloc/core/stereo_edges.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace edgeloc {

void StereoMatchOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("StereoMatchOptions." + f + ": " + why);
  };
  if (!(min_depth > 0)) bad("min_depth", "must be > 0 [m]");
  if (!(max_depth > min_depth)) bad("max_depth", "must be > min_depth [m]");
  if (!(max_angle_diff > 0)) bad("max_angle_diff", "must be > 0 [rad]");
  if (!(max_contrast_diff > 0 && max_contrast_diff <= 1))
    bad("max_contrast_diff", "must be in (0, 1]");
  if (!(min_overlap_fraction > 0 && min_overlap_fraction <= 1))
    bad("min_overlap_fraction", "must be in (0, 1]");
  if (!(min_overlap_px > 0)) bad("min_overlap_px", "must be > 0 [px]");
  if (!(min_segment_px > 0)) bad("min_segment_px", "must be > 0 [px]");
  if (!(min_contrast >= 0)) bad("min_contrast", "must be >= 0 [grey levels]");
  if (!(max_end_row_diff_px >= 0)) bad("max_end_row_diff_px", "must be >= 0 [px]");
  if (!(min_height_span >= 0)) bad("min_height_span", "must be >= 0 [m]");
  if (!(ambiguity_margin >= 0)) bad("ambiguity_margin", "must be >= 0");
  if (!(merge_sigma >= 0) || !std::isfinite(merge_sigma)) bad("merge_sigma", "must be >= 0");
  if (!(pixel_noise_px > 0)) bad("pixel_noise_px", "must be > 0 [px]");
  if (!(score_full_height > 0)) bad("score_full_height", "must be > 0 [m]");
  if (!(score_height_sigma > 0)) bad("score_height_sigma", "must be > 0 [m]");
  if (!(limb_max_width >= 0) || !std::isfinite(limb_max_width))
    bad("limb_max_width", "must be >= 0 [m] (0: off)");
  if (!(limb_min_width >= 0) || !std::isfinite(limb_min_width) ||
      (limb_max_width > 0 && !(limb_min_width < limb_max_width)))
    bad("limb_min_width", "must be >= 0 and < limb_max_width [m]");
  if (!(limb_max_height > 0) || !std::isfinite(limb_max_height))
    bad("limb_max_height", "must be > 0 [m]");
}

namespace {

double orientation(const Segment& s) {
  const Eigen::Vector2d d = s.direction();
  return std::atan2(d.x(), d.y());  // 0 for a vertical segment (d points down)
}

// Covariance [m^2] of the triangulated point from independent column noise on both images and
// row noise, all with std sigma [px].
Eigen::Matrix3d pointCovariance(const StereoModel& m, double uL, double v, double d, double sigma) {
  const double fB = m.fx * m.baseline;
  const double z = fB / d;
  const double dz = -fB / (d * d);  // dz/dd; d = uL - uR
  Eigen::Matrix3d J;                // rows X, Y, Z; columns uL, uR, v
  J(2, 0) = dz, J(2, 1) = -dz, J(2, 2) = 0;
  J(0, 0) = z / m.fx + (uL - m.cx) / m.fx * dz;
  J(0, 1) = -(uL - m.cx) / m.fx * dz;
  J(0, 2) = 0;
  J(1, 0) = (v - m.cy) / m.fy * dz;
  J(1, 1) = -(v - m.cy) / m.fy * dz;
  J(1, 2) = z / m.fy;
  return sigma * sigma * J * J.transpose();
}

}  // namespace

std::vector<StereoMatch> matchVerticalSegments(const std::vector<Segment>& left,
                                               const std::vector<Segment>& right,
                                               const StereoModel& m, const StereoMatchOptions& o) {
  o.validate();
  // Candidates are searched over every disparity up to the nearest depth, so that an edge beyond
  // max_depth finds its true partner (and is then dropped by the depth gate) instead of a wrong
  // one inside the depth range; the depth range is applied to the accepted matches.
  const double d_min = 0.5, d_max = m.disparityAt(o.min_depth);
  std::vector<StereoMatch> best(left.size());
  std::vector<int> chosen_by(right.size(), 0);
  for (size_t i = 0; i < left.size(); ++i) {
    const Segment& L = left[i];
    if (L.length < o.min_segment_px || L.contrast < o.min_contrast) continue;
    const double aL = orientation(L);
    double c1 = 1e30, c2 = 1e30, best_dc = 0;
    StereoMatch bm;
    for (size_t j = 0; j < right.size(); ++j) {
      const Segment& Rs = right[j];
      if (Rs.contrast_sign != L.contrast_sign || Rs.length < o.min_segment_px) continue;
      if (std::abs(L.p1.y() - Rs.p1.y()) > o.max_end_row_diff_px &&
          std::abs(L.p2.y() - Rs.p2.y()) > o.max_end_row_diff_px)
        continue;
      const double top = std::max(L.p1.y(), Rs.p1.y()), bot = std::min(L.p2.y(), Rs.p2.y());
      const double overlap = bot - top;
      const double shorter = std::min(L.p2.y() - L.p1.y(), Rs.p2.y() - Rs.p1.y());
      if (overlap < o.min_overlap_px || overlap < o.min_overlap_fraction * shorter) continue;
      const double vm = 0.5 * (top + bot);
      const double d = L.uAtRow(vm) - Rs.uAtRow(vm);
      if (d < d_min || d > d_max) continue;
      const double da = std::abs(aL - orientation(Rs));
      if (da > o.max_angle_diff) continue;
      // The contrast magnitude enters the cost but is not a gate here: a geometrically
      // compatible candidate with a different contrast still makes the match ambiguous.
      const double cmax = std::max(L.contrast, Rs.contrast);
      const double dc = cmax > 0 ? std::abs(L.contrast - Rs.contrast) / cmax : 0.0;
      const double frac = overlap / std::max(L.p2.y() - L.p1.y(), Rs.p2.y() - Rs.p1.y());
      const double cost = da / o.max_angle_diff + dc / o.max_contrast_diff + (1.0 - frac);
      if (cost < c1) {
        c2 = c1;
        c1 = cost;
        bm.left = int(i), bm.right = int(j), bm.disparity = d, bm.v_top = top, bm.v_bottom = bot;
        bm.cost = cost;
        best_dc = dc;
      } else if (cost < c2) {
        c2 = cost;
      }
    }
    if (bm.right < 0 || best_dc > o.max_contrast_diff || c2 - c1 < o.ambiguity_margin) continue;
    best[i] = bm;
    ++chosen_by[bm.right];
  }
  std::vector<StereoMatch> out;
  for (auto& bm : best) {
    if (bm.right < 0 || chosen_by[bm.right] != 1) continue;
    const Segment& L = left[bm.left];
    const Segment& Rs = right[bm.right];
    auto tri = [&](double v) {
      const double uL = L.uAtRow(v), d = uL - Rs.uAtRow(v);
      return m.triangulate(uL, v, d > 1e-6 ? d : 1e-6);
    };
    bm.top = tri(bm.v_top);
    bm.bottom = tri(bm.v_bottom);
    const double vm = 0.5 * (bm.v_top + bm.v_bottom);
    const double uL = L.uAtRow(vm);
    bm.mid = m.triangulate(uL, vm, bm.disparity);
    if (bm.mid.z() < o.min_depth || bm.mid.z() > o.max_depth) continue;
    if ((bm.bottom - bm.top).norm() < o.min_height_span) continue;
    bm.mid_covariance = pointCovariance(m, uL, vm, bm.disparity, o.pixel_noise_px);
    out.push_back(bm);
  }
  return out;
}

std::vector<VerticalEdgePoint> floorPoints(const std::vector<StereoMatch>& matches,
                                           const std::vector<Segment>& left,
                                           const Eigen::Isometry3d& T,
                                           const StereoMatchOptions& o) {
  o.validate();
  std::vector<VerticalEdgePoint> out;
  out.reserve(matches.size());
  const Eigen::Matrix3d R = T.linear();
  for (const auto& mt : matches) {
    if (mt.left < 0 || mt.left >= int(left.size())) continue;
    const Segment& s = left[mt.left];
    VerticalEdgePoint f;
    const Eigen::Vector3d pm = T * mt.mid, pt = T * mt.top, pb = T * mt.bottom;
    f.xy = pm.head<2>();
    f.covariance = (R * mt.mid_covariance * R.transpose()).topLeftCorner<2, 2>();
    f.contrast = s.contrast;
    f.contrast_sign = s.contrast_sign;
    f.length_px = s.length;
    f.z_top = std::max(pt.z(), pb.z());
    f.z_bottom = std::min(pt.z(), pb.z());
    f.height_span = f.z_top - f.z_bottom;
    f.depth = mt.mid.z();
    const double missing = std::max(0.0, o.score_full_height - f.height_span);
    f.score = 10.0 * std::exp(-0.5 * std::pow(missing / o.score_height_sigma, 2));
    out.push_back(f);
  }
  return out;
}

namespace {
// Pieces of one edge may overlap by this much in height [m] (segment ends are fitted).
constexpr double kPieceOverlapTolerance = 0.05;
}  // namespace

void mergeEdgePieces(std::vector<StereoMatch>* matches, std::vector<VerticalEdgePoint>* points,
                     const StereoMatchOptions& o) {
  o.validate();
  if (matches->size() != points->size())
    throw std::invalid_argument("mergeEdgePieces: matches and points must be parallel");
  const size_t n = points->size();
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return (*points)[a].height_span > (*points)[b].height_span;
  });
  std::vector<int> kept;  // indices of representatives, in processing order
  std::vector<char> keep(n, 0);
  auto pieces = [&](const VerticalEdgePoint& a, const VerticalEdgePoint& b) {
    const Eigen::Vector2d d = a.xy - b.xy;
    if (o.merge_sigma <= 0) return false;
    // Pieces split by an occluder are disjoint in height; two edges seen at once along nearly
    // the same ray (a door frame and the recessed door panel beside it) overlap.
    const double overlap = std::min(a.z_top, b.z_top) - std::max(a.z_bottom, b.z_bottom);
    if (overlap > kPieceOverlapTolerance) return false;
    const Eigen::Matrix2d S = a.covariance + b.covariance;
    if (!(S.determinant() > 0)) return false;
    return d.dot(S.ldlt().solve(d)) <= o.merge_sigma * o.merge_sigma;
  };
  for (size_t idx : order) {
    VerticalEdgePoint& p = (*points)[idx];
    int into = -1;
    for (int k : kept)
      if (pieces((*points)[k], p)) {
        into = k;
        break;
      }
    if (into < 0) {
      kept.push_back(int(idx));
      keep[idx] = 1;
      continue;
    }
    VerticalEdgePoint& q = (*points)[into];
    const Eigen::Matrix2d Ia = q.covariance.inverse(), Ib = p.covariance.inverse();
    if (Ia.allFinite() && Ib.allFinite() && (Ia + Ib).determinant() > 0) {
      const Eigen::Matrix2d C = (Ia + Ib).inverse();
      q.xy = C * (Ia * q.xy + Ib * p.xy);
      q.covariance = C;
    }
    q.z_top = std::max(q.z_top, p.z_top);
    q.z_bottom = std::min(q.z_bottom, p.z_bottom);
    q.height_span = q.z_top - q.z_bottom;
    const double missing = std::max(0.0, o.score_full_height - q.height_span);
    q.score = 10.0 * std::exp(-0.5 * std::pow(missing / o.score_height_sigma, 2));
    StereoMatch& mq = (*matches)[into];
    const StereoMatch& mp = (*matches)[idx];
    if (mp.v_top < mq.v_top) {
      mq.v_top = mp.v_top;
      mq.top = mp.top;
    }
    if (mp.v_bottom > mq.v_bottom) {
      mq.v_bottom = mp.v_bottom;
      mq.bottom = mp.bottom;
    }
  }
  std::vector<StereoMatch> m2;
  std::vector<VerticalEdgePoint> p2;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) {
      m2.push_back((*matches)[i]);
      p2.push_back((*points)[i]);
    }
  *matches = std::move(m2);
  *points = std::move(p2);
}

int dropLimbPairs(std::vector<StereoMatch>* matches, std::vector<VerticalEdgePoint>* points,
                  const StereoMatchOptions& o) {
  o.validate();
  if (matches->size() != points->size())
    throw std::invalid_argument("dropLimbPairs: matches and points must be parallel");
  if (o.limb_max_width <= 0) return 0;
  const size_t n = points->size();
  std::vector<char> drop(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const VerticalEdgePoint& a = (*points)[i];
    if (a.height_span >= o.limb_max_height || a.contrast_sign == 0) continue;
    for (size_t j = i + 1; j < n; ++j) {
      const VerticalEdgePoint& b = (*points)[j];
      if (b.height_span >= o.limb_max_height || b.contrast_sign != -a.contrast_sign) continue;
      const double d = (a.xy - b.xy).norm();
      if (d < o.limb_min_width || d > o.limb_max_width) continue;
      const double overlap = std::min(a.z_top, b.z_top) - std::max(a.z_bottom, b.z_bottom);
      if (overlap < 0.5 * std::min(a.height_span, b.height_span)) continue;
      drop[i] = drop[j] = 1;
    }
  }
  std::vector<StereoMatch> m2;
  std::vector<VerticalEdgePoint> p2;
  int dropped = 0;
  for (size_t i = 0; i < n; ++i) {
    if (drop[i]) {
      ++dropped;
      continue;
    }
    m2.push_back((*matches)[i]);
    p2.push_back((*points)[i]);
  }
  *matches = std::move(m2);
  *points = std::move(p2);
  return dropped;
}

}  // namespace edgeloc
