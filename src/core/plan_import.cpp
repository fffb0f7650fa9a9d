// Floor plans as occupancy images: wall faces from a map_server map or a plan image, and the
// walls of a map.yaml written as a map_server map (include/edgeloc/core/plan_import.h).
#include "edgeloc/core/plan_import.h"

#include <yaml-cpp/yaml.h>

#include <mrpt/img/CImage.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/wall_grid.h"
#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

// Angle wrapped into [-pi/4, pi/4): the orientation of a direction modulo 90 deg.
double wrapQuarter(double a) {
  double r = std::fmod(a + kPi / 4.0, kPi / 2.0);
  if (r < 0.0) r += kPi / 2.0;
  return r - kPi / 4.0;
}

Eigen::Vector2d perpLeft(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }

}  // namespace

// ------------------------------------------------------------------------------------------------
// Options.

void PlanImageOptions::validate() const {
  if (!finitePositive(resolution))
    throw std::invalid_argument(
        "PlanImageOptions.resolution must be a finite number > 0 [m], got " + num(resolution));
  if (!origin.allFinite())
    throw std::invalid_argument("PlanImageOptions.origin must be finite [m]");
  if (!(occupied_thresh > 0.0 && occupied_thresh <= 1.0))
    throw std::invalid_argument("PlanImageOptions.occupied_thresh must be in (0, 1], got " +
                                num(occupied_thresh));
  if (!(free_thresh >= 0.0 && free_thresh < occupied_thresh))
    throw std::invalid_argument(
        "PlanImageOptions.free_thresh must be in [0, occupied_thresh), got " + num(free_thresh));
}

void PlanImportOptions::validate() const {
  if (despeckle_cells < 0)
    throw std::invalid_argument("PlanImportOptions.despeckle_cells must be >= 0 [cells]");
  if (!(fit_tolerance_cells >= 0.25 && fit_tolerance_cells <= 10.0))
    throw std::invalid_argument(
        "PlanImportOptions.fit_tolerance_cells must be in [0.25, 10] [cells], got " +
        num(fit_tolerance_cells));
  if (!(snap_tolerance >= 0.0 && snap_tolerance < kPi / 4.0))
    throw std::invalid_argument(
        "PlanImportOptions.snap_tolerance must be in [0, pi/4) [rad], got " + num(snap_tolerance));
  if (!(merge_offset_cells >= 0.0 && std::isfinite(merge_offset_cells)))
    throw std::invalid_argument("PlanImportOptions.merge_offset_cells must be >= 0 [cells]");
  if (!(merge_gap_cells >= 0.0 && std::isfinite(merge_gap_cells)))
    throw std::invalid_argument("PlanImportOptions.merge_gap_cells must be >= 0 [cells]");
  if (!(min_length >= 0.0 && std::isfinite(min_length)))
    throw std::invalid_argument("PlanImportOptions.min_length must be >= 0 [m], got " +
                                num(min_length));
}

void PlanExportOptions::validate() const {
  if (!finitePositive(resolution))
    throw std::invalid_argument(
        "PlanExportOptions.resolution must be a finite number > 0 [m], got " + num(resolution));
  if (!(margin >= 0.0 && std::isfinite(margin)))
    throw std::invalid_argument("PlanExportOptions.margin must be >= 0 [m], got " + num(margin));
  if (!finitePositive(wall_thickness))
    throw std::invalid_argument("PlanExportOptions.wall_thickness must be > 0 [m], got " +
                                num(wall_thickness));
  if (!(free_band >= 0.0 && std::isfinite(free_band)))
    throw std::invalid_argument("PlanExportOptions.free_band must be >= 0 [m], got " +
                                num(free_band));
}

// ------------------------------------------------------------------------------------------------
// Plans.

Eigen::Vector2d OccupancyPlan::toMap(double u, double v) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double x = u * resolution, y = v * resolution;
  return origin + Eigen::Vector2d(c * x - s * y, s * x + c * y);
}

std::size_t OccupancyPlan::count(int8_t value) const {
  return static_cast<std::size_t>(std::count(cells.begin(), cells.end(), value));
}

OccupancyPlan planFromGrid(const mrpt::maps::COccupancyGridMap2D& grid, double occupied_thresh,
                           double free_thresh) {
  OccupancyPlan p;
  p.width = static_cast<int>(grid.getSizeX());
  p.height = static_cast<int>(grid.getSizeY());
  p.resolution = grid.getResolution();
  p.origin = Eigen::Vector2d(grid.getXMin(), grid.getYMin());
  p.cells.assign(static_cast<std::size_t>(p.width) * p.height, OccupancyPlan::kUnknown);
  for (int j = 0; j < p.height; ++j)
    for (int i = 0; i < p.width; ++i) {
      const double occ = 1.0 - grid.getCell(i, j);  // MRPT cells hold the probability of free
      if (occ > occupied_thresh)
        p.at(i, j) = OccupancyPlan::kOccupied;
      else if (occ < free_thresh)
        p.at(i, j) = OccupancyPlan::kFree;
    }
  return p;
}

namespace {

[[noreturn]] void yamlFail(const std::string& file, const std::string& key,
                           const std::string& what) {
  throw std::runtime_error(file + ": " + key + ": " + what);
}

double yamlNumber(const std::string& file, const YAML::Node& root, const std::string& key) {
  const YAML::Node n = root[key];
  if (!n.IsDefined() || n.IsNull())
    yamlFail(file, key, "missing (required in a map_server YAML, as map_saver writes it)");
  if (!n.IsScalar()) yamlFail(file, key, "must be a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    yamlFail(file, key, "must be a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) yamlFail(file, key, "must be finite, got '" + n.Scalar() + "'");
  return v;
}

// The pixels of an image file read with MRPT's CImage and thresholded in float exactly as
// loadFromROSMapServerYAML does (occupancy p = 1 - v, v = 1 - v first with negate). Not through
// loadFromBitmapFile: it stores the grey values as 8-bit log-odds cells, which moves map_saver's
// unknown grey 205 (p = 0.196) to either side of the default free_thresh 0.196.
OccupancyPlan classifyBitmap(const std::string& image, double resolution, bool negate,
                             double occupied_thresh, double free_thresh) {
  mrpt::img::CImage im;
  if (!im.loadFromFile(image, 0))
    throw std::runtime_error(image + ": cannot read the plan image (check that it is a PGM, PNG " +
                             "or other image file)");
  OccupancyPlan p;
  p.width = static_cast<int>(im.getWidth());
  p.height = static_cast<int>(im.getHeight());
  p.resolution = resolution;
  p.cells.assign(static_cast<std::size_t>(p.width) * p.height, OccupancyPlan::kUnknown);
  for (int j = 0; j < p.height; ++j)
    for (int i = 0; i < p.width; ++i) {
      // Image row 0 is the top: grid row j is image row height - 1 - j.
      float v = im.getAsFloat(static_cast<unsigned>(i), static_cast<unsigned>(p.height - 1 - j));
      if (negate) v = 1.0f - v;
      v = std::min(0.99f, std::max(0.01f, v));
      const float occ = 1.0f - v;
      if (occ > static_cast<float>(occupied_thresh))
        p.at(i, j) = OccupancyPlan::kOccupied;
      else if (occ < static_cast<float>(free_thresh))
        p.at(i, j) = OccupancyPlan::kFree;
    }
  return p;
}

void checkImageFile(const std::string& image, const std::string& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image, ec))
    throw std::runtime_error(where + "'" + image + "' does not exist (check the path" +
                             (where.empty() ? std::string(")")
                                            : std::string("; a map_server YAML names its image "
                                                          "relative to the YAML's directory)")));
  std::ifstream in(image, std::ios::binary);
  if (!in) throw std::runtime_error(where + "'" + image + "' cannot be read");
  if (cv::imread(image, cv::IMREAD_UNCHANGED).empty())
    throw std::runtime_error(where + "'" + image +
                             "' is not an image OpenCV or MRPT can read (PGM, PNG, ...)");
}

}  // namespace

OccupancyPlan loadMapServerPlan(const std::string& yaml_path) {
  YAML::Node root;
  {
    std::ifstream in(yaml_path);
    if (!in)
      throw std::runtime_error(yaml_path +
                               ": cannot open the map_server YAML (check the path; map_saver " +
                               "writes map.yaml beside map.pgm)");
    std::stringstream ss;
    ss << in.rdbuf();
    try {
      root = YAML::Load(ss.str());
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(yaml_path + ": not valid YAML (line " +
                               std::to_string(e.mark.line + 1) + "): " + e.msg);
    }
  }
  rejectDuplicateKeys(root, yaml_path);
  if (!root.IsMap())
    yamlFail(yaml_path, "the document",
             "must be a map_server mapping (image, resolution, origin, negate, occupied_thresh, "
             "free_thresh)");
  try {
    const YAML::Node img = root["image"];
    if (!img.IsDefined() || !img.IsScalar() || img.Scalar().empty())
      yamlFail(yaml_path, "image", "missing (required): the PGM or PNG file of the map");
    const double resolution = yamlNumber(yaml_path, root, "resolution");
    if (!(resolution > 0.0))
      yamlFail(yaml_path, "resolution", "must be > 0 [m per pixel], got " + num(resolution));
    const YAML::Node o = root["origin"];
    if (!o.IsDefined() || o.IsNull())
      yamlFail(yaml_path, "origin", "missing (required): [x, y, yaw] of the lower-left pixel");
    if (!o.IsSequence() || o.size() < 2 || o.size() > 3)
      yamlFail(yaml_path, "origin", "must be a list [x, y, yaw] [m, m, rad]");
    double ov[3] = {0, 0, 0};
    for (std::size_t k = 0; k < o.size(); ++k) {
      const std::string key = "origin[" + std::to_string(k) + "]";
      if (!o[k].IsScalar()) yamlFail(yaml_path, key, "must be a number");
      try {
        ov[k] = o[k].as<double>();
      } catch (const YAML::Exception&) {
        yamlFail(yaml_path, key, "must be a number, got '" + o[k].Scalar() + "'");
      }
      if (!std::isfinite(ov[k])) yamlFail(yaml_path, key, "must be finite");
    }
    bool negate = false;
    {
      const YAML::Node n = root["negate"];
      if (!n.IsDefined() || n.IsNull()) yamlFail(yaml_path, "negate", "missing (required): 0 or 1");
      const std::string s = n.IsScalar() ? n.Scalar() : "";
      if (s == "0" || s == "false" || s == "False")
        negate = false;
      else if (s == "1" || s == "true" || s == "True")
        negate = true;
      else
        yamlFail(yaml_path, "negate", "must be 0 or 1, got '" + s + "'");
    }
    const double occ_t = yamlNumber(yaml_path, root, "occupied_thresh");
    const double free_t = yamlNumber(yaml_path, root, "free_thresh");
    if (!(occ_t > 0.0 && occ_t <= 1.0))
      yamlFail(yaml_path, "occupied_thresh", "must be in (0, 1], got " + num(occ_t));
    if (!(free_t >= 0.0 && free_t < occ_t))
      yamlFail(yaml_path, "free_thresh",
               "must be in [0, occupied_thresh = " + num(occ_t) + "), got " + num(free_t));
    std::string mode = "trinary";
    if (root["mode"].IsDefined()) {
      if (!root["mode"].IsScalar()) yamlFail(yaml_path, "mode", "must be trinary or scale");
      mode = root["mode"].Scalar();
      if (mode == "raw")
        yamlFail(yaml_path, "mode",
                 "'raw' is not supported (MRPT's map_server loader reads trinary and scale)");
      if (mode != "trinary" && mode != "scale")
        yamlFail(yaml_path, "mode", "must be trinary or scale, got '" + mode + "'");
    }
    const std::filesystem::path img_rel(img.Scalar());
    const std::filesystem::path img_path =
        img_rel.is_absolute() ? img_rel : std::filesystem::path(yaml_path).parent_path() / img_rel;
    checkImageFile(img_path.string(), yaml_path + ": image: ");

    OccupancyPlan plan;
    if (img_rel.is_absolute()) {
      // MRPT joins the image to the YAML's directory: an absolute path is read as a bitmap.
      plan = classifyBitmap(img_path.string(), resolution, negate, occ_t, free_t);
    } else {
      mrpt::maps::COccupancyGridMap2D grid;
      if (!grid.loadFromROSMapServerYAML(yaml_path))
        throw std::runtime_error(yaml_path +
                                 ": MRPT's loadFromROSMapServerYAML refused the map (its message "
                                 "is above; check image, resolution, origin, thresholds)");
      if (mode == "trinary") {
        // MRPT has applied the thresholds: cells are 0 (occupied), 0.5, 1 (free).
        plan = planFromGrid(grid, 0.75, 0.25);
      } else {
        plan = planFromGrid(grid, occ_t, free_t);
      }
    }
    // The geometry from the YAML itself: MRPT 2.5.8 rounds its grid limits to multiples of the
    // resolution (origin 1.03 with 0.1 m cells becomes 1.0) and keeps them as floats. Cell (0, 0)'s
    // lower-left corner at origin, map_server's convention.
    plan.resolution = resolution;
    plan.origin = Eigen::Vector2d(ov[0], ov[1]);
    plan.yaw = ov[2];
    plan.source = yaml_path;
    if (plan.width <= 0 || plan.height <= 0)
      throw std::runtime_error(yaml_path + ": image: '" + img_path.string() + "' has no pixels");
    return plan;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ": " + e.what());
  }
}

OccupancyPlan loadPlanImage(const std::string& image_path, const PlanImageOptions& options) {
  options.validate();
  checkImageFile(image_path, "");
  OccupancyPlan plan = classifyBitmap(image_path, options.resolution, options.negate,
                                      options.occupied_thresh, options.free_thresh);
  plan.origin = options.origin;
  plan.source = image_path;
  return plan;
}

// ------------------------------------------------------------------------------------------------
// Wall faces.

namespace {

// One free/occupied cell edge: its midpoint [cells], its unit normal toward the free cell.
struct BoundaryEdge {
  Eigen::Vector2d m;
  Eigen::Vector2d n;
};

// A straight face in grid coordinates [cells]: the line through `c` with direction `d` (unit),
// free on the side of `n` (unit, perpendicular to d), from c + t0 d to c + t1 d.
struct Face {
  Eigen::Vector2d c, d, n;
  double t0 = 0, t1 = 0;
  double weight = 0;  // number of cell edges fitted
  bool snapped = false;
  std::vector<BoundaryEdge> es;  // the cell edges it was fitted to
  double length() const { return t1 - t0; }
};

// Douglas-Peucker on a closed chain of points: indices of the kept vertices, in order.
void dpOpen(const std::vector<cv::Point>& pts, int i0, int i1, double eps, std::vector<int>* out) {
  const int n = static_cast<int>(pts.size());
  const Eigen::Vector2d a(pts[i0 % n].x, pts[i0 % n].y), b(pts[i1 % n].x, pts[i1 % n].y);
  const Eigen::Vector2d ab = b - a;
  const double L = ab.norm();
  double worst = -1.0;
  int wi = -1;
  for (int k = i0 + 1; k < i1; ++k) {
    const Eigen::Vector2d p(pts[k % n].x, pts[k % n].y);
    const double d =
        L > 1e-9 ? std::abs(ab.x() * (p - a).y() - ab.y() * (p - a).x()) / L : (p - a).norm();
    if (d > worst) {
      worst = d;
      wi = k;
    }
  }
  if (wi >= 0 && worst > eps) {
    dpOpen(pts, i0, wi, eps, out);
    dpOpen(pts, wi, i1, eps, out);
  } else {
    out->push_back(i1);
  }
}

std::vector<int> dpClosed(const std::vector<cv::Point>& pts, double eps) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> v;
  if (n < 2) return v;
  // Start at point 0 and split at the point farthest from it.
  int far = 0;
  double fd = -1;
  for (int k = 0; k < n; ++k) {
    const double d = std::hypot(pts[k].x - pts[0].x, pts[k].y - pts[0].y);
    if (d > fd) {
      fd = d;
      far = k;
    }
  }
  v.push_back(0);
  if (far == 0) return v;
  dpOpen(pts, 0, far, eps, &v);
  dpOpen(pts, far, n, eps, &v);  // back to point 0 (index n wraps)
  return v;
}

// Least-squares line through edge midpoints (PCA); false when degenerate.
bool fitLine(const std::vector<BoundaryEdge>& es, Eigen::Vector2d* c, Eigen::Vector2d* d) {
  if (es.size() < 2) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& e : es) mean += e.m;
  mean /= static_cast<double>(es.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& e : es) C += (e.m - mean) * (e.m - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
  if (eig.eigenvalues()[1] < 1e-9) return false;
  *c = mean;
  *d = eig.eigenvectors().col(1).normalized();
  return true;
}

// A face from its cell edges with direction d fixed: the line through their mean, the extent
// covering every edge (each edge spans |u . d| along the line, u its own direction).
Face faceFrom(const std::vector<BoundaryEdge>& es, const Eigen::Vector2d& d_in,
              const Eigen::Vector2d& n_hint) {
  Face f;
  f.d = d_in.normalized();
  f.n = perpLeft(f.d);
  if (f.n.dot(n_hint) < 0) f.n = -f.n;
  f.c = Eigen::Vector2d::Zero();
  for (const auto& e : es) f.c += e.m;
  f.c /= static_cast<double>(es.size());
  f.t0 = std::numeric_limits<double>::infinity();
  f.t1 = -f.t0;
  for (const auto& e : es) {
    const Eigen::Vector2d u = perpLeft(e.n);
    const double t = (e.m - f.c).dot(f.d), h = 0.5 * std::abs(u.dot(f.d));
    f.t0 = std::min(f.t0, t - h);
    f.t1 = std::max(f.t1, t + h);
  }
  f.weight = static_cast<double>(es.size());
  f.es = es;
  return f;
}

}  // namespace

PlanImportResult extractWallFaces(const OccupancyPlan& plan, const PlanImportOptions& options) {
  options.validate();
  const std::string src = plan.source.empty() ? std::string("the plan") : plan.source;
  if (plan.width <= 0 || plan.height <= 0 ||
      plan.cells.size() != static_cast<std::size_t>(plan.width) * plan.height)
    throw std::runtime_error(src + ": the plan has no cells");
  if (!finitePositive(plan.resolution))
    throw std::runtime_error(src + ": resolution must be > 0 [m], got " + num(plan.resolution));
  PlanImportResult res;
  const int W = plan.width, H = plan.height;
  // Occupied mask, specks removed (they become unknown: no face).
  cv::Mat occ(H, W, CV_8U, cv::Scalar(0));
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      if (plan.at(i, j) == OccupancyPlan::kOccupied) occ.at<uint8_t>(j, i) = 255;
  std::vector<int8_t> cls = plan.cells;
  if (options.despeckle_cells > 0) {
    cv::Mat labels, stats, centroids;
    const int nl = cv::connectedComponentsWithStats(occ, labels, stats, centroids, 8, CV_32S);
    std::vector<bool> speck(static_cast<std::size_t>(nl), false);
    for (int l = 1; l < nl; ++l)
      if (stats.at<int>(l, cv::CC_STAT_AREA) < options.despeckle_cells) {
        speck[static_cast<std::size_t>(l)] = true;
        ++res.despeckled;
      }
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i)
        if (speck[static_cast<std::size_t>(labels.at<int>(j, i))]) {
          occ.at<uint8_t>(j, i) = 0;
          cls[static_cast<std::size_t>(j) * W + i] = OccupancyPlan::kUnknown;
        }
  }
  auto isFree = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < W && j < H &&
           cls[static_cast<std::size_t>(j) * W + i] == OccupancyPlan::kFree;
  };
  // The free-facing cell edges of an occupied pixel.
  auto pixelEdges = [&](int i, int j, std::vector<BoundaryEdge>* out) {
    if (isFree(i, j + 1)) out->push_back({{i + 0.5, j + 1.0}, {0, 1}});
    if (isFree(i, j - 1)) out->push_back({{i + 0.5, j + 0.0}, {0, -1}});
    if (isFree(i + 1, j)) out->push_back({{i + 1.0, j + 0.5}, {1, 0}});
    if (isFree(i - 1, j)) out->push_back({{i + 0.0, j + 0.5}, {-1, 0}});
  };
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      if (occ.at<uint8_t>(j, i)) {
        std::vector<BoundaryEdge> es;
        pixelEdges(i, j, &es);
        res.boundary_cells += es.size();
      }
  if (res.boundary_cells == 0)
    throw std::runtime_error(src + ": no boundary between free and occupied cells (" +
                             std::to_string(plan.count(OccupancyPlan::kOccupied)) + " occupied, " +
                             std::to_string(plan.count(OccupancyPlan::kFree)) + " free of " +
                             std::to_string(plan.cells.size()) +
                             " cells): an empty plan, or check negate and the thresholds");

  // Contours of the occupied region (pixel centres), split into straight runs.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(occ, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  std::vector<Face> faces;
  for (const auto& ct : contours) {
    const int n = static_cast<int>(ct.size());
    if (n < 2) continue;
    const std::vector<int> vtx = dpClosed(ct, options.fit_tolerance_cells);
    for (std::size_t s = 0; s < vtx.size(); ++s) {
      const int k0 = vtx[s], k1 = s + 1 < vtx.size() ? vtx[s + 1] : n;
      if (k1 <= k0) continue;
      const Eigen::Vector2d p0(ct[k0 % n].x, ct[k0 % n].y), p1(ct[k1 % n].x, ct[k1 % n].y);
      Eigen::Vector2d d = p1 - p0;
      if (d.norm() < 1e-9) continue;
      d.normalize();
      std::vector<BoundaryEdge> cand;
      for (int k = k0; k <= k1; ++k) pixelEdges(ct[k % n].x, ct[k % n].y, &cand);
      // The run's cell edges: those facing along the axis closest to the run's normal, on the
      // side most of them face. On a staircase (a rotated plan) these are the treads; the
      // risers and the edges of a neighbouring run's corner pixel are left out, and the treads
      // alone lie evenly about the true line (least squares on them is unbiased).
      const Eigen::Vector2d nl = perpLeft(d);
      const Eigen::Vector2d axis =
          std::abs(nl.x()) >= std::abs(nl.y()) ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1);
      int pos = 0, neg = 0;
      for (const auto& e : cand) {
        if (e.n.dot(axis) > 0.5) ++pos;
        if (e.n.dot(axis) < -0.5) ++neg;
      }
      if (pos == 0 && neg == 0) continue;
      const Eigen::Vector2d an = pos >= neg ? axis : Eigen::Vector2d(-axis);
      const Eigen::Vector2d nf = nl.dot(an) >= 0 ? nl : Eigen::Vector2d(-nl);
      std::vector<BoundaryEdge> es;
      for (const auto& e : cand)
        if (e.n.dot(an) > 0.5) {
          bool dup = false;
          for (const auto& q : es) dup = dup || (q.m - e.m).squaredNorm() < 1e-12;
          if (!dup) es.push_back(e);
        }
      // Levels: a run may hold parallel faces a cell or so apart that the straight-run
      // tolerance did not separate (a door panel recessed 3 cm between frame trims 2 cm proud,
      // at 0.02 m per cell). Fit a line, keep the edges within 0.75 cell of it (a rotated
      // plan's treads lie within half a cell), refit them; the others are fitted again in turn.
      // Each level is split where its edges stop (a door gap, unknown or a recess in front).
      std::function<void(std::vector<BoundaryEdge>, int)> levels =
          [&](std::vector<BoundaryEdge> part, int depth) {
            if (part.empty()) return;
            Eigen::Vector2d c = Eigen::Vector2d::Zero(), dd = d;
            for (const auto& e : part) c += e.m;
            c /= static_cast<double>(part.size());
            fitLine(part, &c, &dd);
            std::vector<BoundaryEdge> in, out;
            for (int pass = 0; pass < 2; ++pass) {
              in.clear();
              out.clear();
              const Eigen::Vector2d nn = perpLeft(dd);
              for (const auto& e : part)
                (std::abs((e.m - c).dot(nn)) <= 0.75 ? in : out).push_back(e);
              if (in.empty()) {
                // Two levels with the line between them: take the edges on one side.
                for (const auto& e : out) ((e.m - c).dot(nn) >= 0 ? in : part).push_back(e);
                out.clear();
                for (const auto& e : part)
                  if ((e.m - c).dot(nn) < 0) out.push_back(e);
                if (in.empty()) return;
              }
              if (pass == 0 && !out.empty()) {
                c.setZero();
                for (const auto& e : in) c += e.m;
                c /= static_cast<double>(in.size());
                dd = d;
                fitLine(in, &c, &dd);
              }
            }
            if (dd.dot(d) < 0) dd = -dd;
            std::sort(in.begin(), in.end(), [&](const BoundaryEdge& a, const BoundaryEdge& b) {
              return a.m.dot(d) < b.m.dot(d);
            });
            std::size_t a = 0;
            while (a < in.size()) {
              std::size_t b = a + 1;
              while (b < in.size() && (in[b].m - in[b - 1].m).dot(d) <= 1.5) ++b;
              const std::vector<BoundaryEdge> piece(in.begin() + static_cast<long>(a),
                                                    in.begin() + static_cast<long>(b));
              a = b;
              Eigen::Vector2d pc, pd = dd;
              // A piece shorter than the level keeps the level's direction unless it is long
              // enough to fit its own.
              if (piece.size() >= 8 && fitLine(piece, &pc, &pd)) {
                if (pd.dot(d) < 0) pd = -pd;
              } else {
                pd = dd;
              }
              faces.push_back(faceFrom(piece, pd, nf));
            }
            if (!out.empty() && depth < 6) levels(out, depth + 1);
          };
      levels(es, 0);
    }
  }
  res.raw_segments = faces.size();

  // Dominant orientation: the length-weighted median of the runs' angles modulo 90 deg (about
  // their circular mean, so that the wrap at +-45 deg does not split them), refined by the mean
  // of the runs within 0.5 deg of it. Robust: most runs of a Manhattan plan agree exactly, a
  // few short diagonal pieces at corners do not move it.
  {
    std::vector<std::pair<double, double>> aw;  // angle modulo 90 deg, weight
    double C = 0, S = 0;
    for (const Face& f : faces) {
      const double L = f.length();
      if (L < 4.0) continue;
      const double a = std::atan2(f.d.y(), f.d.x());
      aw.emplace_back(a, L * L);
      C += L * L * std::cos(4.0 * a);
      S += L * L * std::sin(4.0 * a);
    }
    const double centre = (C == 0 && S == 0) ? 0.0 : std::atan2(S, C) / 4.0;
    double total = 0;
    for (auto& [a, w] : aw) {
      a = wrapQuarter(a - centre);
      total += w;
    }
    std::sort(aw.begin(), aw.end());
    double med = 0, acc = 0;
    for (const auto& [a, w] : aw) {
      acc += w;
      if (acc >= 0.5 * total) {
        med = a;
        break;
      }
    }
    double sw = 0, sa = 0;
    for (const auto& [a, w] : aw)
      if (std::abs(a - med) <= 0.5 * kPi / 180.0) {
        sw += w;
        sa += w * a;
      }
    res.dominant_angle = wrapQuarter(centre + (sw > 0 ? sa / sw : med));
  }
  // A plan drawn on the grid axes (the usual case): every face is one row or column of cell
  // edges. A run that mixes levels a cell apart (a wall face beside a 2 cm frame trim at
  // 0.02 m per cell, fitted as one slightly tilted line) is split into its levels.
  if (std::abs(res.dominant_angle) <= std::min(options.snap_tolerance, 0.5 * kPi / 180.0)) {
    std::vector<Face> out;
    for (const Face& f : faces) {
      if (f.es.empty()) {
        out.push_back(f);
        continue;
      }
      const Eigen::Vector2d an = f.es.front().n;
      std::map<long, std::vector<BoundaryEdge>> lv;
      bool one_axis = true;
      for (const auto& e : f.es) {
        one_axis = one_axis && e.n.dot(an) > 0.99;
        lv[std::lround(e.m.dot(an))].push_back(e);
      }
      if (!one_axis || lv.size() == 1) {
        out.push_back(f);
        continue;
      }
      const Eigen::Vector2d ad = perpLeft(an);
      for (auto& [level, es] : lv) {
        std::sort(es.begin(), es.end(), [&](const BoundaryEdge& a, const BoundaryEdge& b) {
          return a.m.dot(ad) < b.m.dot(ad);
        });
        std::size_t a = 0;
        while (a < es.size()) {
          std::size_t b = a + 1;
          while (b < es.size() && (es[b].m - es[b - 1].m).dot(ad) <= 1.5) ++b;
          const std::vector<BoundaryEdge> piece(es.begin() + static_cast<long>(a),
                                                es.begin() + static_cast<long>(b));
          a = b;
          out.push_back(faceFrom(piece, f.d.dot(ad) >= 0 ? ad : Eigen::Vector2d(-ad), an));
        }
      }
    }
    faces = out;
  }
  // A face a little beyond the snap tolerance is usually two parallel faces a cell or two apart
  // fitted as one tilted line (a notice board beside the wall on a rotated plan): its edges are
  // taken along the nearest axis in order and cut where their offset across it jumps by more
  // than 0.75 cell from the current piece's mean; each piece is a face on that axis.
  {
    std::vector<Face> out;
    for (const Face& f : faces) {
      const double a = std::atan2(f.d.y(), f.d.x());
      const double delta = wrapQuarter(a - res.dominant_angle);
      if (std::abs(delta) <= options.snap_tolerance ||
          std::abs(delta) > 3.0 * options.snap_tolerance || f.es.size() < 4) {
        out.push_back(f);
        continue;
      }
      const double na = a - delta;
      const Eigen::Vector2d ad(std::cos(na), std::sin(na));
      const Eigen::Vector2d nn =
          perpLeft(ad).dot(f.n) >= 0 ? perpLeft(ad) : Eigen::Vector2d(-perpLeft(ad));
      std::vector<BoundaryEdge> es = f.es;
      std::sort(es.begin(), es.end(), [&](const BoundaryEdge& p, const BoundaryEdge& q) {
        return p.m.dot(ad) < q.m.dot(ad);
      });
      std::vector<std::vector<BoundaryEdge>> pieces(1);
      double sum = 0.0;
      for (const auto& e : es) {
        const double o = e.m.dot(nn);
        auto& cur = pieces.back();
        if (!cur.empty() && std::abs(o - sum / cur.size()) > 0.75) {
          pieces.emplace_back();
          sum = 0.0;
        }
        pieces.back().push_back(e);
        sum += o;
      }
      if (pieces.size() == 1) {
        out.push_back(f);
        continue;
      }
      for (const auto& pc : pieces)
        out.push_back(faceFrom(pc, f.d.dot(ad) >= 0 ? ad : Eigen::Vector2d(-ad), nn));
    }
    faces = out;
  }
  // Snap: refit the offset with the axis direction; the extent is re-projected.
  for (Face& f : faces) {
    const double a = std::atan2(f.d.y(), f.d.x());
    const double delta = wrapQuarter(a - res.dominant_angle);
    if (std::abs(delta) > options.snap_tolerance) continue;
    const Eigen::Vector2d e0 = f.c + f.t0 * f.d, e1 = f.c + f.t1 * f.d;
    const double na = a - delta;
    f.d = Eigen::Vector2d(std::cos(na), std::sin(na));
    const Eigen::Vector2d nn = perpLeft(f.d);
    f.n = nn.dot(f.n) >= 0 ? nn : Eigen::Vector2d(-nn);
    // c stays the mean of the fitted edges (the least-squares offset for a fixed direction).
    f.t0 = (e0 - f.c).dot(f.d);
    f.t1 = (e1 - f.c).dot(f.d);
    if (f.t0 > f.t1) std::swap(f.t0, f.t1);
    f.snapped = true;
  }
  // Absorb: a short unsnapped piece lying along a snapped face (a corner of a rotated plan's
  // staircase, one row of cells long) extends that face instead of standing alone.
  for (std::size_t i = 0; i < faces.size();) {
    const Face& F = faces[i];
    bool absorbed = false;
    if (!F.snapped) {
      const Eigen::Vector2d f0 = F.c + F.t0 * F.d, f1 = F.c + F.t1 * F.d;
      for (Face& G : faces) {
        if (&G == &F || !G.snapped || G.n.dot(F.n) < 0.7) continue;
        const double o0 = std::abs((f0 - G.c).dot(G.n)), o1 = std::abs((f1 - G.c).dot(G.n));
        if (std::max(o0, o1) > options.merge_offset_cells + 0.5) continue;
        const double p0 = (f0 - G.c).dot(G.d), p1 = (f1 - G.c).dot(G.d);
        const double lo = std::min(p0, p1), hi = std::max(p0, p1);
        if (std::max(lo - G.t1, G.t0 - hi) > options.merge_gap_cells) continue;
        G.t0 = std::min(G.t0, lo);
        G.t1 = std::max(G.t1, hi);
        absorbed = true;
        break;
      }
    }
    if (absorbed)
      faces.erase(faces.begin() + static_cast<long>(i));
    else
      ++i;
  }
  // Merge collinear pieces (same direction within 0.5 deg, same free side, lines close, gap
  // small), until nothing changes.
  const double cos_merge = std::cos(0.5 * kPi / 180.0);
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < faces.size() && !changed; ++i)
      for (std::size_t j = i + 1; j < faces.size() && !changed; ++j) {
        Face& A = faces[i];
        const Face& B = faces[j];
        if (A.d.dot(B.d) < 0 ? -A.d.dot(B.d) < cos_merge : A.d.dot(B.d) < cos_merge) continue;
        if (A.n.dot(B.n) < cos_merge) continue;
        if (std::abs((B.c - A.c).dot(A.n)) > options.merge_offset_cells) continue;
        const double sb = A.d.dot(B.d) >= 0 ? 1.0 : -1.0;
        const double b0 = (B.c - A.c).dot(A.d) + sb * B.t0, b1 = (B.c - A.c).dot(A.d) + sb * B.t1;
        const double lo = std::min(b0, b1), hi = std::max(b0, b1);
        const double gap = std::max(lo - A.t1, A.t0 - hi);
        if (gap > options.merge_gap_cells) continue;
        // Weighted mean line (direction of the heavier one when they differ slightly).
        const double wa = A.weight, wb = B.weight;
        const Eigen::Vector2d c = (wa * A.c + wb * B.c) / (wa + wb);
        const Eigen::Vector2d ea0 = A.c + A.t0 * A.d, ea1 = A.c + A.t1 * A.d;
        const Eigen::Vector2d eb0 = A.c + lo * A.d, eb1 = A.c + hi * A.d;
        if (wb > wa) A.d = sb * B.d;
        A.n = perpLeft(A.d).dot(A.n) >= 0 ? perpLeft(A.d) : Eigen::Vector2d(-perpLeft(A.d));
        double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
        for (const Eigen::Vector2d& e : {ea0, ea1, eb0, eb1}) {
          t0 = std::min(t0, (e - c).dot(A.d));
          t1 = std::max(t1, (e - c).dot(A.d));
        }
        A.c = c;
        A.t0 = t0;
        A.t1 = t1;
        A.weight = wa + wb;
        A.snapped = A.snapped || B.snapped;
        A.es.insert(A.es.end(), B.es.begin(), B.es.end());
        faces.erase(faces.begin() + static_cast<long>(j));
        changed = true;
      }
  }
  // To the map frame; solid on the right walking from a to b (free on the left).
  for (const Face& f : faces) {
    if (f.length() * plan.resolution < options.min_length) {
      ++res.dropped_short;
      continue;
    }
    if (f.snapped) ++res.snapped;
    Eigen::Vector2d a = f.c + f.t0 * f.d, b = f.c + f.t1 * f.d;
    if (perpLeft(f.d).dot(f.n) < 0) std::swap(a, b);
    MapWall w;
    w.a = plan.toMap(a.x(), a.y());
    w.b = plan.toMap(b.x(), b.y());
    res.walls.push_back(w);
  }
  std::sort(res.walls.begin(), res.walls.end(), [](const MapWall& p, const MapWall& q) {
    return std::make_pair(p.a.x(), p.a.y()) < std::make_pair(q.a.x(), q.a.y());
  });
  if (res.walls.empty())
    throw std::runtime_error(src + ": no wall face of at least " + num(options.min_length) +
                             " m found (" + std::to_string(res.raw_segments) +
                             " shorter pieces): check the resolution and the thresholds");
  return res;
}

// ------------------------------------------------------------------------------------------------
// Export.

OccupancyPlan rasterisePlan(const GlobalMap& map, const PlanExportOptions& options) {
  options.validate();
  if (map.walls.empty())
    throw std::invalid_argument("rasterisePlan: the global map '" + map.name +
                                "' has no walls to draw");
  WallGridOptions go;
  go.resolution = options.resolution;
  go.margin = options.margin + options.wall_thickness;
  const mrpt::maps::COccupancyGridMap2D frame = makeWallGrid(map, go);  // the grid frame
  const double r = options.resolution;
  OccupancyPlan p;
  p.resolution = r;
  p.width = static_cast<int>(frame.getSizeX());
  p.height = static_cast<int>(frame.getSizeY());
  // makeWallGrid puts the origin on a multiple of the resolution; keep it exact in double.
  p.origin =
      Eigen::Vector2d(std::round(frame.getXMin() / r) * r, std::round(frame.getYMin() / r) * r);
  p.cells.assign(static_cast<std::size_t>(p.width) * p.height, OccupancyPlan::kUnknown);
  p.source = map.source_path.empty() ? map.name : map.source_path;
  const int W = p.width, H = p.height;
  // Cells whose centre lies in the band of depth `depth` on side `side` (+1 left, -1 right) of
  // each wall, [0, depth) from the face; `visit(i, j)` for each.
  auto band = [&](const MapWall& w, double depth, double side, const auto& visit) {
    const Eigen::Vector2d ab = w.b - w.a;
    const double L = ab.norm();
    if (L < 1e-12) return;
    const Eigen::Vector2d d = ab / L, nside = side * perpLeft(d);
    const Eigen::Vector2d q[4] = {w.a, w.b, w.a + depth * nside, w.b + depth * nside};
    double x0 = q[0].x(), x1 = x0, y0 = q[0].y(), y1 = y0;
    for (const auto& v : q) {
      x0 = std::min(x0, v.x());
      x1 = std::max(x1, v.x());
      y0 = std::min(y0, v.y());
      y1 = std::max(y1, v.y());
    }
    const int i0 = std::max(0, static_cast<int>(std::floor((x0 - p.origin.x()) / r)) - 1);
    const int i1 = std::min(W - 1, static_cast<int>(std::floor((x1 - p.origin.x()) / r)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::floor((y0 - p.origin.y()) / r)) - 1);
    const int j1 = std::min(H - 1, static_cast<int>(std::floor((y1 - p.origin.y()) / r)) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d c = p.origin + Eigen::Vector2d((i + 0.5) * r, (j + 0.5) * r);
        const double t = (c - w.a).dot(d), s = (c - w.a).dot(nside);
        if (t >= -1e-9 && t <= L + 1e-9 && s >= -1e-9 && s < depth) visit(i, j);
      }
  };
  for (const MapWall& w : map.walls) {
    const double L = (w.b - w.a).norm();
    // A face shorter than the thickness belongs to a small object (a frame trim, a board's
    // side): its band is only as deep as it is long, so it does not spill past the object.
    const double depth = std::min(options.wall_thickness, std::max(L, r));
    if (options.solid_on_right) {
      band(w, depth, -1.0, [&](int i, int j) { p.at(i, j) = OccupancyPlan::kOccupied; });
    } else {
      MapWall back = w;
      const Eigen::Vector2d sh = 0.5 * depth * perpLeft((w.b - w.a) / L);
      back.a = w.a + sh;
      back.b = w.b + sh;
      band(back, depth, -1.0, [&](int i, int j) { p.at(i, j) = OccupancyPlan::kOccupied; });
    }
  }
  // Free space: what each face sees in front of it. From every point of a face (every half
  // cell) a ray along its free normal marks cells free up to free_band or the first occupied
  // cell, so free space never reaches behind a wall (not even through an opening in the
  // outline, as a flood fill would), and the inside of a solid block stays unknown.
  for (const MapWall& w : map.walls) {
    const Eigen::Vector2d ab = w.b - w.a;
    const double L = ab.norm();
    if (L < 1e-12) continue;
    const Eigen::Vector2d d = ab / L, nl = perpLeft(d);
    const int ns = std::max(1, static_cast<int>(std::ceil(L / (0.5 * r))));
    const int nr = static_cast<int>(std::ceil(options.free_band / (0.5 * r)));
    for (int k = 0; k < ns; ++k) {
      const Eigen::Vector2d q = w.a + d * (L * (k + 0.5) / ns);
      for (int m = 1; m <= nr; ++m) {
        const Eigen::Vector2d c = q + nl * (0.5 * r * m);
        const int i = static_cast<int>(std::floor((c.x() - p.origin.x()) / r));
        const int j = static_cast<int>(std::floor((c.y() - p.origin.y()) / r));
        if (i < 0 || j < 0 || i >= W || j >= H) break;
        if (p.at(i, j) == OccupancyPlan::kOccupied) {
          // Within a cell of the face the cell may be its own band's (a face through cell
          // centres): step over it.
          if (m <= 2) continue;
          break;
        }
        p.at(i, j) = OccupancyPlan::kFree;
      }
    }
  }
  return p;
}

mrpt::maps::COccupancyGridMap2D planToGrid(const OccupancyPlan& plan) {
  const double r = plan.resolution;
  mrpt::maps::COccupancyGridMap2D grid(
      static_cast<float>(plan.origin.x()), static_cast<float>(plan.origin.x() + plan.width * r),
      static_cast<float>(plan.origin.y()), static_cast<float>(plan.origin.y() + plan.height * r),
      static_cast<float>(r));
  for (int j = 0; j < plan.height && j < static_cast<int>(grid.getSizeY()); ++j)
    for (int i = 0; i < plan.width && i < static_cast<int>(grid.getSizeX()); ++i) {
      const int8_t c = plan.at(i, j);
      grid.setCell(i, j,
                   c == OccupancyPlan::kFree       ? 1.0f
                   : c == OccupancyPlan::kOccupied ? 0.0f
                                                   : 0.5f);
    }
  return grid;
}

std::string saveMapServerPlan(const OccupancyPlan& plan, const std::string& yaml_path) {
  const std::filesystem::path yp(yaml_path);
  if (yp.extension() != ".yaml" && yp.extension() != ".yml")
    throw std::runtime_error(yaml_path + ": the map_server YAML must end in .yaml");
  const std::filesystem::path img = yp.parent_path() / (yp.stem().string() + ".pgm");
  cv::Mat im(plan.height, plan.width, CV_8U);
  for (int j = 0; j < plan.height; ++j)
    for (int i = 0; i < plan.width; ++i) {
      const int8_t c = plan.at(i, j);
      // Image rows top-down: row 0 is the top (largest y) row of the grid.
      im.at<uint8_t>(plan.height - 1 - j, i) = c == OccupancyPlan::kOccupied ? 0
                                               : c == OccupancyPlan::kFree   ? 254
                                                                             : 205;
    }
  std::error_code ec;
  if (!yp.parent_path().empty()) std::filesystem::create_directories(yp.parent_path(), ec);
  bool ok = false;
  try {
    ok = cv::imwrite(img.string(), im, {cv::IMWRITE_PXM_BINARY, 1});
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(img.string() + ": cannot write the plan image");
  std::ofstream out(yaml_path);
  if (!out) throw std::runtime_error(yaml_path + ": cannot write the map_server YAML");
  out << std::setprecision(10);
  out << "image: " << img.filename().string() << "\n"
      << "resolution: " << plan.resolution << "\n"
      << "origin: [" << plan.origin.x() << ", " << plan.origin.y() << ", " << plan.yaw << "]\n"
      << "negate: 0\n"
      << "occupied_thresh: 0.65\n"
      << "free_thresh: 0.196\n"
      << "mode: trinary\n";
  if (!out) throw std::runtime_error(yaml_path + ": write failed");
  return img.string();
}

// ------------------------------------------------------------------------------------------------
// Quality figures.

void WallMatchOptions::validate() const {
  if (!finitePositive(max_distance))
    throw std::invalid_argument("WallMatchOptions.max_distance must be > 0 [m]");
  if (!(max_angle > 0.0 && max_angle < kPi / 2.0))
    throw std::invalid_argument("WallMatchOptions.max_angle must be in (0, pi/2) [rad]");
  if (!(coverage > 0.0 && coverage <= 1.0))
    throw std::invalid_argument("WallMatchOptions.coverage must be in (0, 1]");
  if (!(min_length >= 0.0 && std::isfinite(min_length)))
    throw std::invalid_argument("WallMatchOptions.min_length must be >= 0 [m]");
  if (!finitePositive(step)) throw std::invalid_argument("WallMatchOptions.step must be > 0 [m]");
}

namespace {

// The normal distance from p to face w when p projects inside it and the directions agree,
// else -1.
double coverDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& dir, const MapWall& w,
                     double cos_max) {
  const Eigen::Vector2d ab = w.b - w.a;
  const double L = ab.norm();
  if (L < 1e-12) return -1.0;
  const Eigen::Vector2d d = ab / L;
  if (d.dot(dir) < cos_max) return -1.0;
  const double t = (p - w.a).dot(d);
  if (t < -1e-9 || t > L + 1e-9) return -1.0;
  return std::abs((p - w.a).dot(perpLeft(d)));
}

}  // namespace

WallMatchResult compareWalls(const std::vector<MapWall>& truth,
                             const std::vector<MapWall>& imported,
                             const WallMatchOptions& options) {
  options.validate();
  const double cos_max = std::cos(options.max_angle);
  WallMatchResult r;
  r.true_faces = truth.size();
  r.imported = imported.size();
  std::vector<double> dists;
  for (std::size_t ti = 0; ti < truth.size(); ++ti) {
    const MapWall& t = truth[ti];
    const double L = (t.b - t.a).norm();
    const bool is_long = L >= options.min_length;
    if (is_long) ++r.true_long;
    if (L < 1e-12) {
      r.missed.push_back(ti);
      r.face_distance.push_back(-1.0);
      continue;
    }
    const Eigen::Vector2d d = (t.b - t.a) / L;
    const int n = std::max(2, static_cast<int>(std::ceil(L / options.step)));
    int covered = 0;
    std::vector<int> votes(imported.size(), 0);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = t.a + d * (L * (k + 0.5) / n);
      double best = -1.0;
      std::size_t bi = 0;
      for (std::size_t ii = 0; ii < imported.size(); ++ii) {
        const double dist = coverDistance(p, d, imported[ii], cos_max);
        if (dist >= 0.0 && dist <= options.max_distance && (best < 0.0 || dist < best)) {
          best = dist;
          bi = ii;
        }
      }
      if (best < 0.0) continue;
      ++covered;
      ++votes[bi];
    }
    // The face's distance: that of the imported face covering most of it (its counterpart),
    // the largest along the part it covers; a neighbour reaching over an end does not count.
    double worst = 0.0;
    if (covered > 0) {
      const std::size_t main0 =
          static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d p = t.a + d * (L * (k + 0.5) / n);
        const double dist = coverDistance(p, d, imported[main0], cos_max);
        if (dist >= 0.0 && dist <= options.max_distance) worst = std::max(worst, dist);
      }
    }
    if (static_cast<double>(covered) < options.coverage * n) {
      r.missed.push_back(ti);
      r.face_distance.push_back(-1.0);
      continue;
    }
    r.face_distance.push_back(worst);
    ++r.recovered;
    if (is_long) ++r.recovered_long;
    dists.push_back(worst);
    if (worst > 0.02) ++r.beyond_2cm;
    const std::size_t main =
        static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    const Eigen::Vector2d md = (imported[main].b - imported[main].a).normalized();
    r.max_angle = std::max(r.max_angle, std::acos(std::min(1.0, std::abs(md.dot(d)))));
  }
  if (!dists.empty()) {
    std::sort(dists.begin(), dists.end());
    r.max_distance = dists.back();
    r.median_distance = dists.size() % 2
                            ? dists[dists.size() / 2]
                            : 0.5 * (dists[dists.size() / 2 - 1] + dists[dists.size() / 2]);
  }
  // Spurious: an imported face less than half of which lies on some true face.
  for (std::size_t ii = 0; ii < imported.size(); ++ii) {
    const MapWall& w = imported[ii];
    const double L = (w.b - w.a).norm();
    if (L < 1e-12) continue;
    const Eigen::Vector2d d = (w.b - w.a) / L;
    const int n = std::max(2, static_cast<int>(std::ceil(L / options.step)));
    int on = 0;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = w.a + d * (L * (k + 0.5) / n);
      for (const MapWall& t : truth) {
        const double dist = coverDistance(p, d, t, cos_max);
        if (dist >= 0.0 && dist <= options.max_distance) {
          ++on;
          break;
        }
      }
    }
    if (2 * on < n) {
      ++r.spurious;
      r.spurious_faces.push_back(ii);
    }
  }
  return r;
}

}  // namespace edgeloc
