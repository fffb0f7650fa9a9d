#include "edgeloc/core/edges.h"

#include "edgeloc/core/geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_drawing.hpp>
#include <opencv2/ximgproc/fast_line_detector.hpp>
#include <stdexcept>

namespace edgeloc {

const char* toString(LineDetector d) {
  switch (d) {
    case LineDetector::kFld:
      return "fld";
    case LineDetector::kLsd:
      return "lsd";
    case LineDetector::kEdLines:
      return "edlines";
    case LineDetector::kCanny:
      return "canny";
  }
  return "?";
}

LineDetector lineDetectorFromString(const std::string& name) {
  if (name == "fld") return LineDetector::kFld;
  if (name == "lsd") return LineDetector::kLsd;
  if (name == "edlines") return LineDetector::kEdLines;
  if (name == "canny") return LineDetector::kCanny;
  throw std::invalid_argument("detector: unknown line detector '" + name +
                              "' (use fld, lsd, edlines or canny)");
}

Eigen::Vector3d Intrinsics::ray(double u, double v) const {
  return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0).normalized();
}

Eigen::Vector3d Intrinsics::project(const Eigen::Vector3d& d) const {
  return Eigen::Vector3d(fx * d.x() + cx * d.z(), fy * d.y() + cy * d.z(), d.z());
}

Eigen::Vector2d Segment::direction() const {
  const Eigen::Vector2d d = p2 - p1;
  const double n = d.norm();
  return n > 0 ? Eigen::Vector2d(d / n) : Eigen::Vector2d(0, 1);
}

double Segment::uAtRow(double v) const {
  const Eigen::Vector2d d = p2 - p1;
  if (std::abs(d.y()) < 1e-9) return midpoint().x();
  return p1.x() + (v - p1.y()) * d.x() / d.y();
}

Eigen::Vector3d Segment::greatCircleNormal(const Intrinsics& K) const {
  const Eigen::Vector3d n = K.ray(p1.x(), p1.y()).cross(K.ray(p2.x(), p2.y()));
  const double nn = n.norm();
  return nn > 0 ? Eigen::Vector3d(n / nn) : Eigen::Vector3d(0, 0, 1);
}

void EdgeOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("EdgeOptions." + f + ": " + why);
  };
  if (!(min_length_px > 0)) bad("min_length_px", "must be > 0 [px]");
  if (!(min_contrast >= 0)) bad("min_contrast", "must be >= 0 [grey levels]");
  if (!(canny_low > 0)) bad("canny_low", "must be > 0");
  if (!(canny_high >= canny_low)) bad("canny_high", "must be >= canny_low");
  if (!(smoothing_sigma >= 0)) bad("smoothing_sigma", "must be >= 0 [px]");
  if (!(fit_tolerance_px > 0)) bad("fit_tolerance_px", "must be > 0 [px]");
  if (!(contrast_offset_px > 0)) bad("contrast_offset_px", "must be > 0 [px]");
  if (contrast_samples < 2) bad("contrast_samples", "must be >= 2");
}

namespace {

// ---- Thesis detector: Canny edge chains, split recursively, orthogonal regression fits. ----

// Traces 8-connected chains of edge pixels; a chain stops at junctions and ends.
std::vector<std::vector<cv::Point>> traceChains(cv::Mat& edges) {
  static const int du[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static const int dv[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  std::vector<std::vector<cv::Point>> chains;
  const int W = edges.cols, H = edges.rows;
  auto on = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < W && v < H && edges.at<uchar>(v, u) != 0;
  };
  auto follow = [&](cv::Point p, std::vector<cv::Point>& out) {
    for (;;) {
      bool moved = false;
      for (int k = 0; k < 8; ++k) {
        const int u = p.x + du[k], v = p.y + dv[k];
        if (on(u, v)) {
          edges.at<uchar>(v, u) = 0;
          p = cv::Point(u, v);
          out.push_back(p);
          moved = true;
          break;
        }
      }
      if (!moved) return;
    }
  };
  for (int v = 0; v < H; ++v) {
    const uchar* row = edges.ptr<uchar>(v);
    for (int u = 0; u < W; ++u) {
      if (!row[u]) continue;
      edges.at<uchar>(v, u) = 0;
      std::vector<cv::Point> fwd, bwd;
      follow(cv::Point(u, v), fwd);
      follow(cv::Point(u, v), bwd);
      std::vector<cv::Point> chain(bwd.rbegin(), bwd.rend());
      chain.emplace_back(u, v);
      chain.insert(chain.end(), fwd.begin(), fwd.end());
      if (chain.size() >= 8) chains.push_back(std::move(chain));
    }
  }
  return chains;
}

// Orthogonal regression (total least squares) of chain[a..b]; end points are the projections of
// the extreme points on the fitted line.
bool fitTls(const std::vector<cv::Point>& c, int a, int b, cv::Vec4f& out) {
  const int n = b - a + 1;
  if (n < 2) return false;
  double mx = 0, my = 0;
  for (int i = a; i <= b; ++i) mx += c[i].x, my += c[i].y;
  mx /= n, my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (int i = a; i <= b; ++i) {
    const double x = c[i].x - mx, y = c[i].y - my;
    sxx += x * x, sxy += x * y, syy += y * y;
  }
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);
  const double dx = std::cos(theta), dy = std::sin(theta);
  const double t1 = (c[a].x - mx) * dx + (c[a].y - my) * dy;
  const double t2 = (c[b].x - mx) * dx + (c[b].y - my) * dy;
  out =
      cv::Vec4f(float(mx + t1 * dx), float(my + t1 * dy), float(mx + t2 * dx), float(my + t2 * dy));
  return true;
}

void splitChain(const std::vector<cv::Point>& c, int a, int b, double tol, double min_len,
                std::vector<cv::Vec4f>& out) {
  if (b - a + 1 < 2) return;
  const double chord = std::hypot(c[b].x - c[a].x, c[b].y - c[a].y);
  if (chord < min_len) {
    // A closed or folded chain: split at the point farthest from its start.
    double far = 0;
    int ifar = -1;
    for (int i = a + 1; i < b; ++i) {
      const double d = std::hypot(c[i].x - c[a].x, c[i].y - c[a].y);
      if (d > far) far = d, ifar = i;
    }
    if (far >= min_len) {
      splitChain(c, a, ifar, tol, min_len, out);
      splitChain(c, ifar, b, tol, min_len, out);
    }
    return;
  }
  // Farthest point from the chord.
  const double nx = -(c[b].y - c[a].y) / chord, ny = (c[b].x - c[a].x) / chord;
  double worst = 0;
  int iw = -1;
  for (int i = a + 1; i < b; ++i) {
    const double d = std::abs((c[i].x - c[a].x) * nx + (c[i].y - c[a].y) * ny);
    if (d > worst) worst = d, iw = i;
  }
  if (worst > tol && iw > 0) {
    splitChain(c, a, iw, tol, min_len, out);
    splitChain(c, iw, b, tol, min_len, out);
    return;
  }
  cv::Vec4f l;
  if (fitTls(c, a, b, l)) out.push_back(l);
}

// Moves segment l to the sub-pixel gradient peak across it. A mostly vertical segment is
// sampled along each image row it crosses (a mostly horizontal one along each column): the grey
// levels at the 7 whole pixels around the line, their 6 differences, the largest one of the
// segment's sign and the vertex of the parabola through it and its neighbours. The peaks are
// refitted by orthogonal regression; the end points are those of the old extent projected on
// the new line. Whole-pixel samples need no interpolation. Leaves l as it is when fewer than
// half the rows (columns) give a peak.
void refineSubpixel(const cv::Mat& smooth, cv::Vec4f& l) {
  const Eigen::Vector2d a(l[0], l[1]), b(l[2], l[3]);
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (len < 4) return;
  const bool vertical = std::abs(d.y()) >= std::abs(d.x());
  // Along-axis coordinate t (row or column) and across-axis coordinate s (column or row).
  const double t0 = vertical ? a.y() : a.x(), t1 = vertical ? b.y() : b.x();
  const double s0 = vertical ? a.x() : a.y(), s1 = vertical ? b.x() : b.y();
  const double slope = (s1 - s0) / (t1 - t0);
  const int W = smooth.cols, H = smooth.rows;
  const int n_across = vertical ? W : H, n_along = vertical ? H : W;
  constexpr int kHalf = 3;
  auto at = [&](int t, int s) -> int {
    return vertical ? smooth.ptr<uchar>(t)[s] : smooth.ptr<uchar>(s)[t];
  };
  const int ta = int(std::ceil(std::min(t0, t1))) + 1, tb = int(std::floor(std::max(t0, t1))) - 1;
  if (tb - ta < 3) return;
  // Which way the grey level rises across the line (+s or -s), by the summed differences.
  std::vector<std::array<int, 2 * kHalf + 1>> prof;
  std::vector<int> rows;
  prof.reserve(size_t(tb - ta + 1));
  rows.reserve(size_t(tb - ta + 1));
  long sum = 0;
  for (int t = std::max(ta, 0); t <= std::min(tb, n_along - 1); ++t) {
    const int sc = int(std::lround(s0 + slope * (t - t0)));
    if (sc - kHalf < 0 || sc + kHalf >= n_across) continue;
    std::array<int, 2 * kHalf + 1> g;
    for (int k = -kHalf; k <= kHalf; ++k) g[size_t(k + kHalf)] = at(t, sc + k);
    sum += g[2 * kHalf] - g[0];
    prof.push_back(g);
    rows.push_back(t);
  }
  const int sgn = sum >= 0 ? 1 : -1;
  double n = 0, mt = 0, ms = 0, stt = 0, sts = 0, sss = 0;
  for (size_t i = 0; i < prof.size(); ++i) {
    const auto& g = prof[i];
    double D[2 * kHalf];
    for (int k = 0; k < 2 * kHalf; ++k) D[k] = sgn * (g[size_t(k + 1)] - g[size_t(k)]);
    int best = -1;
    double bv = 0;
    for (int k = 1; k + 1 < 2 * kHalf; ++k)
      if (D[k] > bv && D[k] >= D[k - 1] && D[k] >= D[k + 1]) bv = D[k], best = k;
    if (best < 0) continue;
    const double den = D[best - 1] - 2 * D[best] + D[best + 1];
    const double delta = den < 0 ? 0.5 * (D[best - 1] - D[best + 1]) / den : 0.0;
    const int t = rows[i];
    const int sc = int(std::lround(s0 + slope * (t - t0)));
    // D[k] is the step between pixels sc + k - kHalf and sc + k - kHalf + 1.
    const double sp = sc + best - kHalf + 0.5 + delta;
    if (std::abs(sp - (s0 + slope * (t - t0))) > 1.5) continue;
    n += 1;
    mt += t;
    ms += sp;
    stt += double(t) * t;
    sts += double(t) * sp;
    sss += sp * sp;
  }
  if (n < 4 || 2 * n < double(prof.size())) return;
  mt /= n;
  ms /= n;
  const double ctt = stt / n - mt * mt, cts = sts / n - mt * ms, css = sss / n - ms * ms;
  // Principal direction of the (t, s) scatter.
  const double theta = 0.5 * std::atan2(2 * cts, ctt - css);
  Eigen::Vector2d dir(std::cos(theta), std::sin(theta));  // in (t, s)
  Eigen::Vector2d mean(mt, ms);
  if (vertical) {
    dir = Eigen::Vector2d(dir.y(), dir.x());  // to (u, v) = (s, t)
    mean = Eigen::Vector2d(ms, mt);
  }
  if (dir.dot(d) < 0) dir = -dir;
  const Eigen::Vector2d na = mean + (a - mean).dot(dir) * dir,
                        nb = mean + (b - mean).dot(dir) * dir;
  l = cv::Vec4f(float(na.x()), float(na.y()), float(nb.x()), float(nb.y()));
}

std::vector<cv::Vec4f> detectCanny(const cv::Mat& img, const EdgeOptions& o) {
  cv::Mat smooth;
  if (o.smoothing_sigma > 0)
    cv::GaussianBlur(img, smooth, cv::Size(0, 0), o.smoothing_sigma);
  else
    smooth = img;
  cv::Mat edges;
  cv::Canny(smooth, edges, o.canny_low, o.canny_high, 3, true);
  std::vector<cv::Vec4f> lines;
  for (const auto& c : traceChains(edges))
    splitChain(c, 0, int(c.size()) - 1, o.fit_tolerance_px, o.min_length_px, lines);
  if (o.subpixel)
    for (auto& l : lines) refineSubpixel(smooth, l);
  return lines;
}

// Mean grey level of both sides of a segment, sampled at +-offset along the normal.
void measureContrast(const cv::Mat& img, Segment& s, const EdgeOptions& o) {
  const Eigen::Vector2d d = s.direction();
  const Eigen::Vector2d n(d.y(), -d.x());
  double sp = 0, sm = 0;
  int np = 0, nm = 0;
  for (int k = 0; k < o.contrast_samples; ++k) {
    const double t = (k + 0.5) / o.contrast_samples;
    const Eigen::Vector2d q = s.p1 + t * (s.p2 - s.p1);
    for (int side = -1; side <= 1; side += 2) {
      const Eigen::Vector2d r = q + side * o.contrast_offset_px * n;
      const int u = int(std::lround(r.x())), v = int(std::lround(r.y()));
      if (u < 0 || v < 0 || u >= img.cols || v >= img.rows) continue;
      const double g = img.at<uchar>(v, u);
      if (side > 0)
        sp += g, ++np;
      else
        sm += g, ++nm;
    }
  }
  if (np == 0 || nm == 0) {
    s.contrast = 0;
    s.contrast_sign = 0;
    return;
  }
  const double c = sp / np - sm / nm;
  s.contrast = std::abs(c);
  s.contrast_sign = c >= 0 ? 1 : -1;
}

}  // namespace

std::vector<Segment> detectSegments(const cv::Mat& img, const EdgeOptions& o) {
  if (img.empty() || img.type() != CV_8UC1)
    throw std::invalid_argument("detectSegments: need a non-empty mono8 (CV_8UC1) image");
  std::vector<cv::Vec4f> raw;
  switch (o.detector) {
    case LineDetector::kFld: {
      auto fld = cv::ximgproc::createFastLineDetector(int(std::floor(o.min_length_px)), 1.414f,
                                                      o.canny_low, o.canny_high, 3, false);
      fld->detect(img, raw);
      break;
    }
    case LineDetector::kLsd: {
      auto lsd = cv::createLineSegmentDetector(cv::LSD_REFINE_STD);
      lsd->detect(img, raw);
      break;
    }
    case LineDetector::kEdLines: {
      auto ed = cv::ximgproc::createEdgeDrawing();
      ed->params.MinLineLength = std::max(5, int(std::floor(o.min_length_px)));
      ed->params.Sigma = float(std::max(0.5, o.smoothing_sigma));
      ed->detectEdges(img);
      ed->detectLines(raw);
      break;
    }
    case LineDetector::kCanny:
      raw = detectCanny(img, o);
      break;
  }
  std::vector<Segment> out;
  out.reserve(raw.size());
  for (const auto& l : raw) {
    Segment s;
    s.p1 = Eigen::Vector2d(l[0], l[1]);
    s.p2 = Eigen::Vector2d(l[2], l[3]);
    const Eigen::Vector2d d = s.p2 - s.p1;
    if (d.y() < 0 || (d.y() == 0 && d.x() < 0)) std::swap(s.p1, s.p2);
    s.length = d.norm();
    if (s.length < o.min_length_px) continue;
    measureContrast(img, s, o);
    if (s.contrast_sign == 0 || s.contrast < o.min_contrast) continue;
    out.push_back(s);
  }
  return out;
}

double angleToVanishingPointH(const Segment& s, const Eigen::Vector3d& vp) {
  const Eigen::Vector2d m = s.midpoint();
  // Line through the midpoint and the vanishing point.
  const Eigen::Vector3d l = Eigen::Vector3d(m.x(), m.y(), 1.0).cross(vp);
  const double ln = std::hypot(l.x(), l.y());
  if (ln < 1e-12) return 0.0;  // the vanishing point is the midpoint itself
  const double dist = std::abs(l.x() * s.p1.x() + l.y() * s.p1.y() + l.z()) / ln;
  const double half = 0.5 * s.length;
  if (half <= 0) return 0.5 * kPi;
  return std::asin(std::min(1.0, dist / half));
}

double angleToVanishingPoint(const Segment& s, const Intrinsics& K, const Eigen::Vector3d& d) {
  return angleToVanishingPointH(s, K.project(d));
}

std::vector<Segment> selectVertical(const std::vector<Segment>& segments, const Intrinsics& K,
                                    const Eigen::Vector3d& up_cam, double tolerance) {
  const Eigen::Vector3d vp = K.project(up_cam);
  std::vector<Segment> out;
  for (const auto& s : segments)
    if (angleToVanishingPointH(s, vp) <= tolerance) out.push_back(s);
  return out;
}

GroupedSegments groupSegments(const std::vector<Segment>& segments, const Intrinsics& K,
                              const Eigen::Matrix3d& R, double tolerance) {
  GroupedSegments g;
  const Eigen::Vector3d vp[3] = {K.project(R.col(0)), K.project(R.col(1)), K.project(R.col(2))};
  for (const auto& s : segments) {
    int best = -1;
    double ba = tolerance;
    for (int k = 0; k < 3; ++k) {
      const double a = angleToVanishingPointH(s, vp[k]);
      if (a <= ba) ba = a, best = k;
    }
    if (best == 0)
      g.vertical.push_back(s);
    else if (best == 1)
      g.along.push_back(s);
    else if (best == 2)
      g.across.push_back(s);
    else
      ++g.dropped;
  }
  return g;
}

}  // namespace edgeloc
