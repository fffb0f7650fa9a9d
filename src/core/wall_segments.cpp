#include "edgeloc/core/wall_segments.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

void WallSegmentOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("WallSegmentOptions." + f + ": " + why);
  };
  auto fin = [](double v) { return std::isfinite(v); };
  if (!(min_depression > 0) || !(min_depression < kPi / 2))
    bad("min_depression", "must be in (0, pi/2) [rad]");
  if (!(min_range >= 0) || !fin(min_range)) bad("min_range", "must be >= 0 [m]");
  if (!(max_range > min_range) || !fin(max_range)) bad("max_range", "must be > min_range [m]");
  if (!(min_length >= 0) || !fin(min_length)) bad("min_length", "must be >= 0 [m]");
  if (!(min_length_px >= 0) || !fin(min_length_px)) bad("min_length_px", "must be >= 0 [px]");
  if (!(min_contrast >= 0) || !fin(min_contrast)) bad("min_contrast", "must be >= 0 [grey levels]");
  if (!(stereo_min_angle > 0) || !(stereo_min_angle <= kPi / 2))
    bad("stereo_min_angle", "must be in (0, pi/2] [rad]");
  if (!(stereo_tolerance_px > 0) || !fin(stereo_tolerance_px))
    bad("stereo_tolerance_px", "must be > 0 [px]");
  if (!(stereo_max_angle_diff > 0) || !fin(stereo_max_angle_diff))
    bad("stereo_max_angle_diff", "must be > 0 [rad]");
  if (!(stereo_min_overlap_px > 0) || !fin(stereo_min_overlap_px))
    bad("stereo_min_overlap_px", "must be > 0 [px]");
  if (!(behind_max >= 0) || !fin(behind_max)) bad("behind_max", "must be >= 0 [m]");
  if (!(pixel_noise_px > 0) || !fin(pixel_noise_px)) bad("pixel_noise_px", "must be > 0 [px]");
  if (!(tilt_sigma >= 0) || !fin(tilt_sigma)) bad("tilt_sigma", "must be >= 0 [rad]");
  if (!(height_sigma >= 0) || !fin(height_sigma)) bad("height_sigma", "must be >= 0 [m]");
  if (!(end_sigma >= 0) || !fin(end_sigma)) bad("end_sigma", "must be >= 0 [m]");
}

WallSegmentStats& WallSegmentStats::operator+=(const WallSegmentStats& o) {
  candidates += o.candidates;
  weak += o.weak;
  horizon += o.horizon;
  range += o.range;
  length += o.length;
  stereo += o.stereo;
  unchecked += o.unchecked;
  behind += o.behind;
  accepted += o.accepted;
  accepted_checked += o.accepted_checked;
  return *this;
}

bool floorPointOfPixel(const Intrinsics& K, const Eigen::Isometry3d& T, double u, double v,
                       double min_depression, Eigen::Vector2d* p) {
  const Eigen::Vector3d c = T.translation();
  if (!(c.z() > 0)) return false;
  const Eigen::Vector3d d = T.linear() * K.ray(u, v);
  if (!(d.z() < -std::sin(min_depression))) return false;
  const double t = -c.z() / d.z();
  *p = (c + t * d).head<2>();
  return p->allFinite();
}

namespace {

struct Candidate {
  const Segment* s = nullptr;
  int group = 0;
  Eigen::Vector2d a, b;  // clipped floor segment [m]
  Eigen::Vector2d n;     // unit floor normal away from the camera
  bool checked = false;
  double residual = 0.0;
};

// The part [s0, s1] of a + s (b - a), s in [0, 1], within range r of c; false when empty.
bool clipToRange(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                 double r, double* s0, double* s1) {
  const Eigen::Vector2d d = b - a, w = a - c;
  const double A = d.squaredNorm(), B = 2 * w.dot(d), C = w.squaredNorm() - r * r;
  if (A < 1e-18) {
    *s0 = 0;
    *s1 = 1;
    return C <= 0;
  }
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return false;
  const double q = std::sqrt(disc);
  *s0 = std::max(0.0, (-B - q) / (2 * A));
  *s1 = std::min(1.0, (-B + q) / (2 * A));
  return *s1 > *s0;
}

// Angle of a direction to the image rows, in [0, pi/2].
double angleToRows(const Eigen::Vector2d& d) {
  return std::atan2(std::abs(d.y()), std::abs(d.x()));
}

// Measured - floor-predicted disparity [px] of the best right partner of an oblique left
// segment, or NaN when there is none. The floor hypothesis transfers the left segment into the
// right image (its floor end points projected there); a partner has the transferred line's
// orientation (the disparity changes along a line that recedes, so the two images' lines differ
// in slope) and shares its rows; the residual is the column offset of the transferred line from
// the partner at the middle of those rows (> 0: the partner is nearer than the floor).
double stereoResidual(const Segment& s, const Eigen::Vector2d& fa, const Eigen::Vector2d& fb,
                      const std::vector<Segment>& right, const StereoModel& m,
                      const Eigen::Isometry3d& T, const WallSegmentOptions& o) {
  const Eigen::Isometry3d right_from_base =
      (T * Eigen::Translation3d(m.baseline, 0.0, 0.0)).inverse();
  auto toRight = [&](const Eigen::Vector2d& f) {
    const Eigen::Vector3d c = right_from_base * Eigen::Vector3d(f.x(), f.y(), 0.0);
    return Eigen::Vector2d(m.cx + m.fx * c.x() / c.z(), m.cy + m.fy * c.y() / c.z());
  };
  if (!((right_from_base * Eigen::Vector3d(fa.x(), fa.y(), 0.0)).z() > 0) ||
      !((right_from_base * Eigen::Vector3d(fb.x(), fb.y(), 0.0)).z() > 0))
    return std::numeric_limits<double>::quiet_NaN();
  Segment t = s;  // the transferred line, oriented down the image like s
  t.p1 = toRight(fa);
  t.p2 = toRight(fb);
  if (t.p2.y() < t.p1.y()) std::swap(t.p1, t.p2);
  const double ang = std::atan2(t.p2.y() - t.p1.y(), t.p2.x() - t.p1.x());
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const Segment& r : right) {
    if (r.contrast_sign != s.contrast_sign) continue;
    const double ar = std::atan2(r.p2.y() - r.p1.y(), r.p2.x() - r.p1.x());
    if (std::abs(angleDiff(ar, ang)) > o.stereo_max_angle_diff) continue;
    const double v0 = std::max(t.p1.y(), r.p1.y()), v1 = std::min(t.p2.y(), r.p2.y());
    if (v1 - v0 < o.stereo_min_overlap_px) continue;
    const double v = 0.5 * (v0 + v1);
    const double res = t.uAtRow(v) - r.uAtRow(v);
    if (!(std::abs(res) <= o.stereo_tolerance_px)) continue;
    if (std::isnan(best) || std::abs(res) < std::abs(best)) best = res;
  }
  return best;
}

}  // namespace

std::vector<WallSegment> extractWallSegments(const GroupedSegments& groups,
                                             const std::vector<Segment>& right,
                                             const StereoModel& m, const Eigen::Isometry3d& T,
                                             const WallSegmentOptions& o, WallSegmentStats* stats) {
  WallSegmentStats st;
  std::vector<WallSegment> out;
  if (!o.enabled) return out;
  const Intrinsics K{m.fx, m.fy, m.cx, m.cy};
  const Eigen::Vector2d c2 = T.translation().head<2>();
  std::vector<Candidate> cands;
  for (int g = 1; g <= 2; ++g) {
    for (const Segment& s : g == 1 ? groups.along : groups.across) {
      ++st.candidates;
      if (s.length < o.min_length_px || s.contrast < o.min_contrast) {
        ++st.weak;
        continue;
      }
      Eigen::Vector2d a, b;
      if (!floorPointOfPixel(K, T, s.p1.x(), s.p1.y(), o.min_depression, &a) ||
          !floorPointOfPixel(K, T, s.p2.x(), s.p2.y(), o.min_depression, &b)) {
        ++st.horizon;
        continue;
      }
      double s0 = 0, s1 = 1;
      if (!clipToRange(a, b, c2, o.max_range, &s0, &s1) ||
          pointSegmentDistance(c2, a + s0 * (b - a), a + s1 * (b - a)) < o.min_range) {
        ++st.range;
        continue;
      }
      Candidate c;
      c.s = &s;
      c.group = g;
      c.a = a + s0 * (b - a);
      c.b = a + s1 * (b - a);
      if ((c.b - c.a).norm() < std::max(o.min_length, 1e-6)) {
        ++st.length;
        continue;
      }
      const Eigen::Vector2d t = (c.b - c.a).normalized();
      c.n = Eigen::Vector2d(-t.y(), t.x());
      if (c.n.dot(0.5 * (c.a + c.b) - c2) < 0) c.n = -c.n;
      if (angleToRows(s.p2 - s.p1) >= o.stereo_min_angle) {
        c.residual = stereoResidual(s, a, b, right, m, T, o);
        if (std::isnan(c.residual)) {
          ++st.stereo;
          continue;
        }
        c.checked = true;
      } else if (o.require_stereo) {
        ++st.unchecked;
        continue;
      }
      cands.push_back(c);
    }
  }

  // Baseboard tops: an unchecked line just behind another one of the same direction.
  std::vector<char> refused(cands.size(), 0);
  if (o.behind_max > 0)
    for (size_t i = 0; i < cands.size(); ++i) {
      if (cands[i].checked) continue;
      const Eigen::Vector2d mi = 0.5 * (cands[i].a + cands[i].b);
      for (size_t j = 0; j < cands.size() && !refused[i]; ++j) {
        if (j == i) continue;
        const Candidate& f = cands[j];
        if (std::abs(f.n.dot(cands[i].n)) < std::cos(0.1)) continue;  // not parallel
        const double behind = f.n.dot(mi - f.a);
        if (!(behind > 0.005 && behind <= o.behind_max)) continue;
        const Eigen::Vector2d t(f.n.y(), -f.n.x());
        const double fa = t.dot(f.a), fb = t.dot(f.b), ia = t.dot(cands[i].a),
                     ib = t.dot(cands[i].b);
        const double overlap = std::min(std::max(fa, fb), std::max(ia, ib)) -
                               std::max(std::min(fa, fb), std::min(ia, ib));
        if (overlap > 0) refused[i] = 1;
      }
    }

  const Eigen::Vector3d c3 = T.translation();
  for (size_t i = 0; i < cands.size(); ++i) {
    if (refused[i]) {
      ++st.behind;
      continue;
    }
    const Candidate& c = cands[i];
    WallSegment w;
    w.a = c.a;
    w.b = c.b;
    w.normal = c.n;
    // Depth along the normal at the middle: the middle's pixel moved across its line by the
    // pixel noise, the camera tilted and raised by their sigmas.
    const Eigen::Vector2d mid = w.midpoint();
    const Eigen::Vector3d pc = T.inverse() * Eigen::Vector3d(mid.x(), mid.y(), 0.0);
    const double u = m.cx + m.fx * pc.x() / pc.z(), v = m.cy + m.fy * pc.y() / pc.z();
    const Eigen::Vector2d dir = c.s->direction();
    const Eigen::Vector2d pn(-dir.y(), dir.x());  // image normal of the line
    double var = 0.0;
    Eigen::Vector2d q;
    if (floorPointOfPixel(K, T, u + o.pixel_noise_px * pn.x(), v + o.pixel_noise_px * pn.y(),
                          0.5 * o.min_depression, &q))
      var += std::pow(w.normal.dot(q - mid), 2);
    Eigen::Isometry3d Tt = T;
    Tt.linear() = Eigen::AngleAxisd(o.tilt_sigma, T.linear().col(0)) * T.linear();
    Tt.translation() = c3;
    if (floorPointOfPixel(K, Tt, u, v, 0.5 * o.min_depression, &q))
      var += std::pow(w.normal.dot(q - mid), 2);
    Eigen::Isometry3d Th = T;
    Th.translation().z() += o.height_sigma;
    if (floorPointOfPixel(K, Th, u, v, 0.5 * o.min_depression, &q))
      var += std::pow(w.normal.dot(q - mid), 2);
    w.sigma_normal = std::max(std::sqrt(var), 1e-4);
    w.sigma_along = o.end_sigma;
    const Eigen::Vector2d t(w.normal.y(), -w.normal.x());
    w.cov = w.sigma_normal * w.sigma_normal * w.normal * w.normal.transpose() +
            w.sigma_along * w.sigma_along * t * t.transpose();
    w.length_px = float(c.s->length);
    w.contrast = float(c.s->contrast);
    w.contrast_sign = int8_t(c.s->contrast_sign);
    w.group = uint8_t(c.group);
    w.stereo_checked = c.checked;
    w.disparity_residual_px = c.checked ? float(c.residual) : 0.0f;
    out.push_back(w);
    ++st.accepted;
    st.accepted_checked += c.checked;
  }
  if (stats) *stats += st;
  return out;
}

}  // namespace edgeloc
