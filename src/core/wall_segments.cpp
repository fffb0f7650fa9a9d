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
  if (!(beyond_min >= 0) || !fin(beyond_min)) bad("beyond_min", "must be >= 0 [m]");
  if (!(beyond_max_start >= 0) || !fin(beyond_max_start))
    bad("beyond_max_start", "must be >= 0 [m]");
  if (!(beyond_end_margin >= 0) || !fin(beyond_end_margin))
    bad("beyond_end_margin", "must be >= 0 [m]");
  if (!(band_max_fit > 0) || !fin(band_max_fit)) bad("band_max_fit", "must be > 0");
  if (!(band_near_px >= 0) || !fin(band_near_px)) bad("band_near_px", "must be >= 0 [px]");
  if (!(band_far_px > band_near_px) || !fin(band_far_px))
    bad("band_far_px", "must be > band_near_px [px]");
  if (!(band_step_px > 0) || !fin(band_step_px)) bad("band_step_px", "must be > 0 [px]");
  if (!(band_min_pixels >= 1)) bad("band_min_pixels", "must be >= 1");
  if (!(band_min_texture >= 0) || !fin(band_min_texture))
    bad("band_min_texture", "must be >= 0 [grey levels / px]");
  if (!(band_min_separation_px >= 0) || !fin(band_min_separation_px))
    bad("band_min_separation_px", "must be >= 0 [px]");
  if (!(band_margin >= 0) || !fin(band_margin)) bad("band_margin", "must be >= 0");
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
  beyond += o.beyond;
  band += o.band;
  band_unsure += o.band_unsure;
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

// The beyond rule: does a floor line of `others` (the other horizontal group) run on behind the
// candidate line fa-fb (floor, unclipped; n its normal away from the camera)?
bool floorGoesOnBehind(const Eigen::Vector2d& fa, const Eigen::Vector2d& fb,
                       const Eigen::Vector2d& n, const std::vector<Segment>& others,
                       const Intrinsics& K, const Eigen::Isometry3d& T,
                       const WallSegmentOptions& o) {
  const double L = (fb - fa).norm();
  if (!(L > 2 * o.beyond_end_margin)) return false;
  const Eigen::Vector2d t = (fb - fa) / L;
  for (const Segment& e : others) {
    Eigen::Vector2d g1, g2;
    if (!floorPointOfPixel(K, T, e.p1.x(), e.p1.y(), o.min_depression, &g1) ||
        !floorPointOfPixel(K, T, e.p2.x(), e.p2.y(), o.min_depression, &g2))
      continue;
    const Eigen::Vector2d te = g2 - g1;
    const double le = te.norm();
    if (!(le > 1e-6) || std::abs(te.dot(t)) > 0.5 * le) continue;  // not across the candidate
    const double h1 = n.dot(g1 - fa), h2 = n.dot(g2 - fa);         // behind the line [m]
    const double far = std::max(h1, h2);
    if (!(far >= o.beyond_min)) continue;
    // The near end at most beyond_max_start behind the line, or in front of it (crossing).
    if (!(std::min(h1, h2) <= o.beyond_max_start)) continue;
    // Where it meets the candidate's line, along the candidate [m].
    const double denom = n.dot(te);
    if (std::abs(denom) < 1e-9) continue;
    const double lam = -h1 / denom;  // g1 + lam * te lies on the line
    const double along = t.dot(g1 + lam * te - fa);
    if (along >= o.beyond_end_margin && along <= L - o.beyond_end_margin) return true;
  }
  return false;
}

// Bilinear grey value of a mono8 image at (x, y); false outside (1 px margin).
bool grey(const cv::Mat& im, double x, double y, double* g) {
  if (!(x >= 1 && y >= 1 && x < im.cols - 2 && y < im.rows - 2)) return false;
  const int x0 = int(x), y0 = int(y);
  const double fx = x - x0, fy = y - y0;
  const uint8_t* r0 = im.ptr<uint8_t>(y0);
  const uint8_t* r1 = im.ptr<uint8_t>(y0 + 1);
  *g =
      (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  return true;
}

// The band rule: is the image band just beyond the candidate's line (band_near_px to
// band_far_px from it, towards the horizon) a vertical surface standing on the line, or the
// floor receding behind it? Both hypotheses give each band pixel a disparity (its ray meets the
// vertical plane through the floor line, or the floor); the band is matched into the right image
// at each (sum of absolute differences, bilinear). -1: the floor fits better by band_margin and
// explains the band (SAD within band_max_fit x 2 x the mean horizontal gradient, what noise alone
// gives); +1: otherwise; 0: cannot tell (too little texture along the rows, the hypotheses less
// than band_min_separation_px apart, too few pixels in both images, neither explains the band).
int bandVerdict(const Candidate& c, const StereoModel& m, const Eigen::Isometry3d& T,
                const WallImages& im, const WallSegmentOptions& o) {
  const Eigen::Isometry3d Ti = T.inverse();
  const Intrinsics K{m.fx, m.fy, m.cx, m.cy};
  auto pixel = [&](const Eigen::Vector2d& f) {
    const Eigen::Vector3d q = Ti * Eigen::Vector3d(f.x(), f.y(), 0.0);
    return Eigen::Vector2d(m.cx + m.fx * q.x() / q.z(), m.cy + m.fy * q.y() / q.z());
  };
  const Eigen::Vector2d pa = pixel(c.a), pb = pixel(c.b);
  const double len = (pb - pa).norm();
  if (!(len > 2)) return 0;
  const Eigen::Vector2d dir = (pb - pa) / len;
  Eigen::Vector2d pn(-dir.y(), dir.x());
  {  // towards the far side: the side whose floor points lie behind the line
    Eigen::Vector2d f;
    const Eigen::Vector2d mid = 0.5 * (pa + pb) + 2.0 * pn;
    if (!floorPointOfPixel(K, T, mid.x(), mid.y(), 1e-6, &f) || c.n.dot(f - c.a) < 0) pn = -pn;
  }
  const Eigen::Vector3d c3 = T.translation();
  const double fb = m.fx * m.baseline;
  double cost_w = 0, cost_f = 0, texture = 0, sep = 0;
  int n = 0;
  for (double s = 0; s <= len; s += o.band_step_px)
    for (double k = o.band_near_px; k <= o.band_far_px; k += 1.0) {
      const Eigen::Vector2d q = pa + s * dir + k * pn;
      double gl, gm, gp;
      if (!grey(im.left, q.x(), q.y(), &gl) || !grey(im.left, q.x() - 1, q.y(), &gm) ||
          !grey(im.left, q.x() + 1, q.y(), &gp))
        continue;
      const Eigen::Vector3d r = T.linear() * K.ray(q.x(), q.y());
      // Wall: the vertical plane through the floor line.
      const double den = c.n.dot(r.head<2>());
      if (!(den > 1e-9)) continue;
      const double tw = c.n.dot(c.a - c3.head<2>()) / den;
      const double zw = (Ti * (c3 + tw * r)).z();
      // Floor: z = 0 (at infinity when the ray does not point down).
      double zf = std::numeric_limits<double>::infinity();
      if (r.z() < -1e-9) zf = (Ti * (c3 - c3.z() / r.z() * r)).z();
      if (!(zw > 0) || !(zf > 0)) continue;
      const double dw = fb / zw, df = fb / zf;
      double gw, gf;
      if (!grey(im.right, q.x() - dw, q.y(), &gw) || !grey(im.right, q.x() - df, q.y(), &gf))
        continue;
      cost_w += std::abs(gl - gw);
      cost_f += std::abs(gl - gf);
      texture += 0.5 * std::abs(gp - gm);
      sep += std::abs(dw - df);
      ++n;
    }
  if (n < o.band_min_pixels) return 0;
  texture /= n;
  sep /= n;
  if (texture < o.band_min_texture || sep < o.band_min_separation_px) return 0;
  if (cost_f / n > o.band_max_fit * 2.0 * texture) return 0;  // the floor does not explain it
  return cost_f * (1.0 + o.band_margin) < cost_w ? -1 : 1;
}

}  // namespace

std::vector<WallSegment> extractWallSegments(const GroupedSegments& groups,
                                             const std::vector<Segment>& right,
                                             const StereoModel& m, const Eigen::Isometry3d& T,
                                             const WallSegmentOptions& o, WallSegmentStats* stats,
                                             const WallImages* images) {
  WallSegmentStats st;
  std::vector<WallSegment> out;
  if (!o.enabled) return out;
  const Intrinsics K{m.fx, m.fy, m.cx, m.cy};
  const Eigen::Vector2d c2 = T.translation().head<2>();
  const bool use_band = o.band_check && images && images->left.type() == CV_8UC1 &&
                        images->right.type() == CV_8UC1 && !images->left.empty() &&
                        images->left.size() == images->right.size();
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
      if (o.beyond_min > 0 &&
          floorGoesOnBehind(a, b, c.n, g == 1 ? groups.across : groups.along, K, T, o)) {
        ++st.beyond;
        continue;
      }
      if (use_band) {
        const int v = bandVerdict(c, m, T, *images, o);
        if (v < 0) {
          ++st.band;
          continue;
        }
        if (v == 0) ++st.band_unsure;
      }
      cands.push_back(c);
    }
  }

  // Baseboard tops: a line just behind another one of the same direction.
  std::vector<char> refused(cands.size(), 0);
  if (o.behind_max > 0)
    for (size_t i = 0; i < cands.size(); ++i) {
      if (cands[i].checked && !o.behind_checked) continue;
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
