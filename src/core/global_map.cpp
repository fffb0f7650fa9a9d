// The 2D global map: geometry queries, map.yaml I/O, derivation from a world and survey
// perturbation.
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/geometry.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
// Boost.Geometry instantiates code that GCC 12 flags as maybe-uninitialized (a false positive
// inside rescale_policy.hpp); silence it for this translation unit only.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/world.h"
#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {

// ------------------------------------------------------------------------------------------------
// Queries.

Eigen::Vector4d GlobalMap::bounds() const {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d b(inf, inf, -inf, -inf);
  auto add = [&b](const Eigen::Vector2d& p) {
    b[0] = std::min(b[0], p.x());
    b[1] = std::min(b[1], p.y());
    b[2] = std::max(b[2], p.x());
    b[3] = std::max(b[3], p.y());
  };
  for (const MapEdge& e : edges) add(e.p);
  for (const MapWall& w : walls) {
    add(w.a);
    add(w.b);
  }
  if (!(b[0] <= b[2])) b.setZero();
  return b;
}

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// True when segments p1-p2 and q1-q2 share at least one point (touching counts).
bool segmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                       const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
  const double eps = 1e-12;
  const Eigen::Vector2d r = p2 - p1, s = q2 - q1;
  const double d1 = cross2(r, q1 - p1), d2 = cross2(r, q2 - p1);
  const double d3 = cross2(s, p1 - q1), d4 = cross2(s, p2 - q1);
  auto sgn = [eps](double v) { return v > eps ? 1 : (v < -eps ? -1 : 0); };
  const int s1 = sgn(d1), s2 = sgn(d2), s3 = sgn(d3), s4 = sgn(d4);
  if (s1 * s2 < 0 && s3 * s4 < 0) return true;
  auto onSeg = [eps](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
    return std::min(a.x(), b.x()) - eps <= p.x() && p.x() <= std::max(a.x(), b.x()) + eps &&
           std::min(a.y(), b.y()) - eps <= p.y() && p.y() <= std::max(a.y(), b.y()) + eps;
  };
  if (s1 == 0 && onSeg(p1, p2, q1)) return true;
  if (s2 == 0 && onSeg(p1, p2, q2)) return true;
  if (s3 == 0 && onSeg(q1, q2, p1)) return true;
  if (s4 == 0 && onSeg(q1, q2, p2)) return true;
  return false;
}

}  // namespace

void checkBuildingSize(const std::vector<NamedPoint>& points, double max_size,
                       const std::string& where, const std::string& how_to_raise) {
  if (points.empty() || !(max_size < std::numeric_limits<double>::infinity())) return;
  double x0 = points[0].p.x(), x1 = x0, y0 = points[0].p.y(), y1 = y0;
  for (const NamedPoint& q : points) {
    if (!q.p.allFinite()) throw std::runtime_error(where + ": " + q.key + " is not finite");
    x0 = std::min(x0, q.p.x());
    x1 = std::max(x1, q.p.x());
    y0 = std::min(y0, q.p.y());
    y1 = std::max(y1, q.p.y());
  }
  if (x1 - x0 <= max_size && y1 - y0 <= max_size) return;
  // The stray coordinate: the one farthest (in x or y) from the median of all of them.
  std::vector<double> xs, ys;
  for (const NamedPoint& q : points) {
    xs.push_back(q.p.x());
    ys.push_back(q.p.y());
  }
  std::nth_element(xs.begin(), xs.begin() + static_cast<long>(xs.size() / 2), xs.end());
  std::nth_element(ys.begin(), ys.begin() + static_cast<long>(ys.size() / 2), ys.end());
  const Eigen::Vector2d med(xs[xs.size() / 2], ys[ys.size() / 2]);
  std::size_t worst = 0;
  double worst_d = -1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i].p - med).cwiseAbs().maxCoeff();
    if (d > worst_d) {
      worst_d = d;
      worst = i;
    }
  }
  std::ostringstream os;
  os << std::setprecision(10) << where << ": " << points[worst].key << " = (" << points[worst].p.x()
     << ", " << points[worst].p.y() << ") is " << worst_d
     << " m from the middle of the building: it would span " << (x1 - x0) << " m x " << (y1 - y0)
     << " m, more than the largest building accepted (" << max_size
     << " m; a typo or a unit error? a bigger building needs " << how_to_raise << ")";
  throw std::runtime_error(os.str());
}

void checkBuildingSize(const GlobalMap& map, double max_size, const std::string& how_to_raise) {
  std::vector<NamedPoint> pts;
  pts.reserve(map.edges.size() + 2 * map.walls.size());
  for (std::size_t i = 0; i < map.edges.size(); ++i)
    pts.push_back({"edges[" + std::to_string(i) + "].p", map.edges[i].p});
  for (std::size_t i = 0; i < map.walls.size(); ++i) {
    pts.push_back({"walls[" + std::to_string(i) + "].a", map.walls[i].a});
    pts.push_back({"walls[" + std::to_string(i) + "].b", map.walls[i].b});
  }
  checkBuildingSize(pts, max_size,
                    map.source_path.empty() ? "global map '" + map.name + "'" : map.source_path,
                    how_to_raise);
}

bool GlobalMap::crossesWall(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  for (const MapWall& w : walls)
    if (segmentsIntersect(a, b, w.a, w.b)) return true;
  return false;
}

// ------------------------------------------------------------------------------------------------
// map.yaml I/O.

namespace {

[[noreturn]] void mapFail(const std::string& file, const std::string& key,
                          const std::string& what) {
  throw std::runtime_error(file + ": " + key + ": " + what);
}

void checkKeys(const std::string& file, const std::string& path, const YAML::Node& n,
               const std::set<std::string>& allowed) {
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k))
      mapFail(file, path.empty() ? k : path + "." + k,
              "unknown key (allowed here: " +
                  std::accumulate(
                      std::next(allowed.begin()), allowed.end(), *allowed.begin(),
                      [](const std::string& a, const std::string& b) { return a + ", " + b; }) +
                  ")");
  }
}

Eigen::Vector2d readPoint(const std::string& file, const std::string& key, const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) mapFail(file, key, "missing (required), expected [x, y]");
  if (!n.IsSequence() || n.size() != 2) mapFail(file, key, "must be a list [x, y] of two numbers");
  Eigen::Vector2d p;
  for (int i = 0; i < 2; ++i) {
    const std::string ki = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsScalar()) mapFail(file, ki, "must be a number");
    try {
      p[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      mapFail(file, ki, "must be a number, got '" + n[i].Scalar() + "'");
    }
    if (!std::isfinite(p[i])) mapFail(file, ki, "must be finite, got '" + n[i].Scalar() + "'");
  }
  return p;
}

}  // namespace

GlobalMap loadGlobalMapYaml(const std::string& path, double max_building_size) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path +
                             ": cannot open the global map (check the path; maps/<site>/map.yaml, "
                             "made with `rosrun edgeloc make_map`)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseGlobalMapYaml(ss.str(), path, max_building_size);
}

namespace {
GlobalMap parseMapImpl(const std::string& text, const std::string& path, double max_building_size);
}  // namespace

GlobalMap parseGlobalMapYaml(const std::string& text, const std::string& path,
                             double max_building_size) {
  try {
    return parseMapImpl(text, path, max_building_size);
  } catch (const YAML::Exception& e) {
    // A value of the wrong shape that a check missed: still named after the file.
    throw std::runtime_error(path + ": " + e.what());
  }
}

namespace {
GlobalMap parseMapImpl(const std::string& text, const std::string& path, double max_building_size) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML (line " + std::to_string(e.mark.line + 1) +
                             ", column " + std::to_string(e.mark.column + 1) + "): " + e.msg);
  }
  rejectDuplicateKeys(root, path);
  if (!root.IsMap()) mapFail(path, "the document", "must be a mapping with name, edges, walls");
  const YAML::Node& r = root;
  checkKeys(path, "", r, {"name", "frame_id", "edges", "walls"});
  GlobalMap m;
  if (!r["name"].IsDefined() || !r["name"].IsScalar()) mapFail(path, "name", "missing (required)");
  m.name = r["name"].Scalar();
  if (r["frame_id"].IsDefined() && (!r["frame_id"].IsScalar() || r["frame_id"].Scalar() != "map"))
    mapFail(path, "frame_id", "must be 'map' (the global map is in the map frame)");
  for (const char* list : {"edges", "walls"}) {
    if (!r[list].IsDefined()) mapFail(path, list, "missing (required; may be an empty list [])");
    if (!r[list].IsNull() && !r[list].IsSequence()) mapFail(path, list, "must be a list");
  }
  const YAML::Node edges = r["edges"];
  for (std::size_t i = 0; edges.IsSequence() && i < edges.size(); ++i) {
    const std::string k = "edges[" + std::to_string(i) + "]";
    const YAML::Node& e = edges[i];
    MapEdge me;
    if (e.IsSequence()) {
      me.p = readPoint(path, k, e);
    } else if (e.IsMap()) {
      checkKeys(path, k, e, {"p", "source"});
      me.p = readPoint(path, k + ".p", e["p"]);
      if (e["source"].IsDefined()) {
        if (!e["source"].IsScalar()) mapFail(path, k + ".source", "must be a string");
        me.source = e["source"].Scalar();
      }
    } else {
      mapFail(path, k, "must be {p: [x, y], source: ...} or [x, y]");
    }
    m.edges.push_back(me);
  }
  const YAML::Node walls = r["walls"];
  for (std::size_t i = 0; walls.IsSequence() && i < walls.size(); ++i) {
    const std::string k = "walls[" + std::to_string(i) + "]";
    const YAML::Node& w = walls[i];
    if (!w.IsMap()) mapFail(path, k, "must be {a: [x, y], b: [x, y]}");
    checkKeys(path, k, w, {"a", "b"});
    MapWall mw;
    mw.a = readPoint(path, k + ".a", w["a"]);
    mw.b = readPoint(path, k + ".b", w["b"]);
    if ((mw.a - mw.b).norm() < 1e-6) mapFail(path, k + ".b", "the wall has zero length (a == b)");
    m.walls.push_back(mw);
  }
  m.source_path = path;
  checkBuildingSize(m, max_building_size, "a larger max_building_size");
  return m;
}
}  // namespace

void saveGlobalMapYaml(const std::string& path, const GlobalMap& map) {
  for (std::size_t i = 0; i < map.edges.size(); ++i)
    if (!map.edges[i].p.allFinite())
      throw std::invalid_argument("saveGlobalMapYaml: edges[" + std::to_string(i) +
                                  "] is not finite");
  for (std::size_t i = 0; i < map.walls.size(); ++i)
    if (!map.walls[i].a.allFinite() || !map.walls[i].b.allFinite())
      throw std::invalid_argument("saveGlobalMapYaml: walls[" + std::to_string(i) +
                                  "] is not finite");
  std::ostringstream os;
  os << std::setprecision(12);
  auto pt = [&os](const Eigen::Vector2d& p) { os << "[" << p.x() << ", " << p.y() << "]"; };
  os << "# edgeloc global map (thesis section 6): vertical edges as floor points and wall faces "
        "as\n"
        "# segments, in the map frame [m]. Format: maps/README.md.\n";
  YAML::Emitter name_out;
  name_out << map.name;
  os << "name: " << name_out.c_str() << "\nframe_id: map\n";
  os << "edges:" << (map.edges.empty() ? " []" : "") << "\n";
  for (const MapEdge& e : map.edges) {
    os << "  - {p: ";
    pt(e.p);
    if (!e.source.empty()) {
      YAML::Emitter s;
      s << e.source;
      os << ", source: " << s.c_str();
    }
    os << "}\n";
  }
  os << "walls:" << (map.walls.empty() ? " []" : "") << "\n";
  for (const MapWall& w : map.walls) {
    os << "  - {a: ";
    pt(w.a);
    os << ", b: ";
    pt(w.b);
    os << "}\n";
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the global map (check the directory)");
  out << os.str();
  if (!out) throw std::runtime_error(path + ": write failed");
}

// ------------------------------------------------------------------------------------------------
// Derivation from a world.

namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>;  // clockwise, closed
using BMulti = bg::model::multi_polygon<BPolygon>;

constexpr double kTol = 1e-6;  // [m] geometric coincidence
// [m] The shortest wall piece kept: on walls off the axes the union's round-off puts solid
// corners up to about 1e-5 m beside a segment's end, and the piece between them would be saved
// (rounded to 1e-5 m, snap()) as a wall of zero length, which the map loader refuses.
constexpr double kMinPiece = 1e-4;

// Rounds to 1e-5 m: hides the union's round-off (about 1e-6 m) in the saved map.
Eigen::Vector2d snap(const Eigen::Vector2d& p) {
  return Eigen::Vector2d(std::round(p.x() * 1e5) / 1e5 + 0.0, std::round(p.y() * 1e5) / 1e5 + 0.0);
}

struct Solid {
  BPolygon poly;
  std::vector<Eigen::Vector2d> corners;
  std::string source;
  int priority;  // higher wins when labelling an edge
};

BPolygon makePolygon(const std::vector<Eigen::Vector2d>& pts) {
  BPolygon p;
  for (const auto& q : pts) bg::append(p.outer(), BPoint(q.x(), q.y()));
  bg::append(p.outer(), BPoint(pts[0].x(), pts[0].y()));
  bg::correct(p);
  return p;
}

// A rectangle in a wall's frame: along [s0, s1] from `from`, across [o0, o1] along the left normal.
std::vector<Eigen::Vector2d> wallRect(const Wall& w, double s0, double s1, double o0, double o1) {
  const Eigen::Vector2d d = w.direction(), n = w.leftNormal();
  return {w.from + s0 * d + o0 * n, w.from + s1 * d + o0 * n, w.from + s1 * d + o1 * n,
          w.from + s0 * d + o1 * n};
}

// Extension of each wall end [m]: half the thickness of the thickest other wall it touches.
std::vector<std::pair<double, double>> wallExtensions(const World& world) {
  std::vector<std::pair<double, double>> ext(world.walls.size(), {0.0, 0.0});
  for (std::size_t i = 0; i < world.walls.size(); ++i)
    for (std::size_t j = 0; j < world.walls.size(); ++j) {
      if (i == j) continue;
      const Wall& o = world.walls[j];
      if (pointSegmentDistance(world.walls[i].from, o.from, o.to) < 1e-3)
        ext[i].first = std::max(ext[i].first, o.thickness / 2.0);
      if (pointSegmentDistance(world.walls[i].to, o.from, o.to) < 1e-3)
        ext[i].second = std::max(ext[i].second, o.thickness / 2.0);
    }
  return ext;
}

// Visibility of a point on the united outline: false when it lies on a face (or jamb, or end) of
// a wall whose side there is not visible.
bool pointVisible(const World& world, const std::vector<std::pair<double, double>>& ext,
                  const Eigen::Vector2d& p) {
  for (std::size_t i = 0; i < world.walls.size(); ++i) {
    const Wall& w = world.walls[i];
    const double h = w.thickness / 2.0;
    const Eigen::Vector2d q = p - w.from;
    const double s = q.dot(w.direction()), o = q.dot(w.leftNormal());
    if (s < -ext[i].first - kTol || s > w.length() + ext[i].second + kTol) continue;
    if (std::abs(o) > h + kTol) continue;
    bool left;
    if (std::abs(o - h) <= kTol) {
      left = true;
    } else if (std::abs(o + h) <= kTol) {
      left = false;
    } else {
      // Inside the slab: a jamb, a wall end or the door panel face.
      const WallOpening* op = nullptr;
      for (const WallOpening& x : w.openings)
        if (s >= x.at - kTol && s <= x.at + x.width + kTol) op = &x;
      if (op && op->door) {
        const Eigen::Vector2d po = w.doorPanelOffsets(*op);
        left = o > 0.5 * (po[0] + po[1]);
      } else {
        if (w.visible == WallSide::kNone) return false;
        continue;
      }
    }
    if (left && !w.leftVisible()) return false;
    if (!left && !w.rightVisible()) return false;
  }
  return true;
}

std::vector<Solid> worldSolids(const World& world,
                               const std::vector<std::pair<double, double>>& ext) {
  std::vector<Solid> solids;
  const double overlap = 1e-3;  // trims and panels reach 1 mm into the wall so the union closes
  auto add = [&solids](std::vector<Eigen::Vector2d> c, const std::string& src, int prio) {
    Solid s;
    s.poly = makePolygon(c);
    s.corners = std::move(c);
    s.source = src;
    s.priority = prio;
    solids.push_back(std::move(s));
  };
  for (std::size_t i = 0; i < world.walls.size(); ++i) {
    const Wall& w = world.walls[i];
    const double h = w.thickness / 2.0;
    double s0 = -ext[i].first;
    for (const WallOpening& o : w.openings) {
      if (o.at > s0 + kTol) add(wallRect(w, s0, o.at, -h, h), "wall_corner", 1);
      s0 = o.at + o.width;
      if (o.door) {
        const Eigen::Vector2d po = w.doorPanelOffsets(o);
        add(wallRect(w, o.at - overlap, o.at + o.width + overlap, po[0], po[1]), "door", 2);
      }
      if (o.frame_width > 0.0 && o.frame_depth > 0.0)
        for (int side : {1, -1}) {
          if (side > 0 && !w.leftVisible()) continue;
          if (side < 0 && !w.rightVisible()) continue;
          const double a = side * (h - overlap), b = side * (h + o.frame_depth);
          add(wallRect(w, o.frameStart(), o.at, std::min(a, b), std::max(a, b)), "door_frame", 4);
          add(wallRect(w, o.at + o.width, o.frameEnd(), std::min(a, b), std::max(a, b)),
              "door_frame", 4);
        }
    }
    const double s1 = w.length() + ext[i].second;
    if (s1 > s0 + kTol) add(wallRect(w, s0, s1, -h, h), "wall_corner", 1);
  }
  for (const Box& b : world.objects) add(b.corners(), toString(b.kind), 3);
  return solids;
}

struct Corner {
  Eigen::Vector2d p;
  bool convex;
};

}  // namespace

GlobalMap deriveGlobalMap(const World& world, const GlobalMapOptions& options) {
  options.validate();
  const auto ext = wallExtensions(world);
  const std::vector<Solid> solids = worldSolids(world, ext);

  BMulti united;
  for (const Solid& s : solids) {
    BMulti next;
    bg::union_(united, s.poly, next);
    united.swap(next);
  }

  GlobalMap map;
  map.name = world.name;
  std::vector<Corner> corners;

  auto processRing = [&](const bg::model::ring<BPoint>& ring) {
    // Clean the ring: drop duplicate and collinear vertices (solid is to the right).
    std::vector<Eigen::Vector2d> v;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
      const Eigen::Vector2d p(ring[i].x(), ring[i].y());
      if (v.empty() || (p - v.back()).norm() > kTol) v.push_back(p);
    }
    while (v.size() > 1 && (v.front() - v.back()).norm() <= kTol) v.pop_back();
    bool changed = true;
    while (changed && v.size() >= 3) {
      changed = false;
      for (std::size_t i = 0; i < v.size() && v.size() >= 3; ++i) {
        const Eigen::Vector2d& a = v[(i + v.size() - 1) % v.size()];
        const Eigen::Vector2d& b = v[i];
        const Eigen::Vector2d& c = v[(i + 1) % v.size()];
        // b within 1e-5 m of the line a-c and between them: collinear (Boost leaves some, with
        // round-off of about 1e-6 m).
        const double lac = (c - a).norm();
        if (lac > kTol && std::abs(cross2(c - a, b - a)) / lac < 1e-5 && (b - a).dot(c - b) > 0) {
          v.erase(v.begin() + static_cast<long>(i));
          changed = true;
        }
      }
    }
    const std::size_t n = v.size();
    if (n < 3) return;
    // Visible pieces of each segment, split where the visibility may change (the corners of
    // every solid that lie on the segment).
    std::vector<bool> seg_first_visible(n), seg_last_visible(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d a = v[i], b = v[(i + 1) % n];
      const double L = (b - a).norm();
      std::vector<double> ts = {0.0, 1.0};
      for (const Solid& s : solids)
        for (const auto& c : s.corners)
          if (pointSegmentDistance(c, a, b) < kTol) ts.push_back((c - a).dot(b - a) / (L * L));
      std::sort(ts.begin(), ts.end());
      std::vector<std::pair<double, double>> vis;
      bool first = true;
      for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
        if ((ts[k + 1] - ts[k]) * L < kMinPiece) continue;
        const bool visible = pointVisible(world, ext, a + 0.5 * (ts[k] + ts[k + 1]) * (b - a));
        if (first) seg_first_visible[i] = visible;
        first = false;
        seg_last_visible[i] = visible;
        if (!visible) continue;
        if (!vis.empty() && std::abs(vis.back().second - ts[k]) * L < kMinPiece)
          vis.back().second = ts[k + 1];
        else
          vis.emplace_back(ts[k], ts[k + 1]);
      }
      for (const auto& [t0, t1] : vis) {
        MapWall w;
        w.a = snap(a + t0 * (b - a));
        w.b = snap(b - (1.0 - t1) * (b - a));
        if ((w.b - w.a).norm() >= kMinPiece) map.walls.push_back(w);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t prev = (i + n - 1) % n;
      const Eigen::Vector2d din = (v[i] - v[prev]).normalized();
      const Eigen::Vector2d dout = (v[(i + 1) % n] - v[i]).normalized();
      const double turn = std::atan2(cross2(din, dout), din.dot(dout));
      if (std::abs(turn) < options.min_corner_angle) continue;
      if (!seg_last_visible[prev] && !seg_first_visible[i]) continue;
      corners.push_back({v[i], turn < 0.0});  // right turn = convex (solid on the right)
    }
  };
  for (const BPolygon& poly : united) {
    processRing(poly.outer());
    for (const auto& inner : poly.inners()) processRing(inner);
  }

  // Merge corners closer than merge_distance (single linkage); convex corners win.
  const std::size_t m = corners.size();
  std::vector<std::size_t> parent(m);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<std::size_t(std::size_t)> root = [&](std::size_t i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      if ((corners[i].p - corners[j].p).norm() < options.merge_distance) parent[root(i)] = root(j);
  std::map<std::size_t, std::vector<std::size_t>> clusters;
  for (std::size_t i = 0; i < m; ++i) clusters[root(i)].push_back(i);
  for (const auto& [r, members] : clusters) {
    (void)r;
    bool any_convex = false;
    for (std::size_t i : members) any_convex = any_convex || corners[i].convex;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (std::size_t i : members)
      if (corners[i].convex || !any_convex) {
        sum += corners[i].p;
        ++count;
      }
    MapEdge e;
    e.p = snap(sum / count);
    // Label: the highest-priority solid with a corner at (or an outline through) the members.
    int best = -1;
    for (const Solid& s : solids)
      for (std::size_t i : members) {
        bool on = false;
        for (std::size_t k = 0; k < s.corners.size() && !on; ++k)
          on = pointSegmentDistance(corners[i].p, s.corners[k],
                                    s.corners[(k + 1) % s.corners.size()]) < 1e-4;
        if (on && s.priority > best) {
          best = s.priority;
          e.source = s.source;
        }
      }
    if (e.source.empty()) e.source = "wall_corner";
    map.edges.push_back(e);
  }
  // Deterministic order: by x, then y.
  std::sort(map.edges.begin(), map.edges.end(), [](const MapEdge& a, const MapEdge& b) {
    return a.p.x() != b.p.x() ? a.p.x() < b.p.x() : a.p.y() < b.p.y();
  });
  return map;
}

// ------------------------------------------------------------------------------------------------
// Survey perturbation.

GlobalMap perturbGlobalMap(const GlobalMap& map, const SurveyPerturbation& p) {
  p.validate();
  std::mt19937 rng(p.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto jitter = [&]() {
    return Eigen::Vector2d(p.noise_sigma * noise(rng), p.noise_sigma * noise(rng));
  };
  GlobalMap out;
  out.name = map.name;
  const std::size_t n = map.edges.size();
  // Missing edges: a random subset of exactly round(missing_fraction * n).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const std::size_t n_missing = std::min<std::size_t>(
      n, static_cast<std::size_t>(std::lround(p.missing_fraction * static_cast<double>(n))));
  std::vector<bool> keep(n, true);
  for (std::size_t k = 0; k < n_missing; ++k) keep[order[k]] = false;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) {
      MapEdge e = map.edges[i];
      e.p += jitter();
      out.edges.push_back(e);
    }
  // Wall ends: one noise draw per distinct end point, so joined walls stay joined.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> moved;  // original -> offset
  auto moveEnd = [&](const Eigen::Vector2d& q) {
    for (const auto& [o, d] : moved)
      if ((o - q).norm() < 1e-6) return Eigen::Vector2d(q + d);
    const Eigen::Vector2d d = jitter();
    moved.emplace_back(q, d);
    return Eigen::Vector2d(q + d);
  };
  for (const MapWall& w : map.walls) out.walls.push_back({moveEnd(w.a), moveEnd(w.b)});
  // Extra edges on random wall faces (length-weighted), with the same survey noise.
  const std::size_t n_extra =
      static_cast<std::size_t>(std::lround(p.extra_fraction * static_cast<double>(n)));
  if (n_extra > 0 && !map.walls.empty()) {
    std::vector<double> lengths;
    for (const MapWall& w : map.walls) lengths.push_back((w.b - w.a).norm());
    std::discrete_distribution<std::size_t> pick(lengths.begin(), lengths.end());
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t k = 0; k < n_extra; ++k) {
      const MapWall& w = map.walls[pick(rng)];
      MapEdge e;
      e.p = w.a + u(rng) * (w.b - w.a) + jitter();
      e.source = "extra";
      out.edges.push_back(e);
    }
  }
  return out;
}

}  // namespace edgeloc
