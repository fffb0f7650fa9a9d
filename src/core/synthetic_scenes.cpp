// Synthetic scenes for tests and benchmarks (see synthetic_scenes.h).
#include "edgeloc/core/synthetic_scenes.h"

#include <algorithm>
#include <cmath>

#include "edgeloc/core/registration.h"
#include "edgeloc/core/score_grid.h"

namespace edgeloc {
namespace synthetic {

namespace {
void addWall(GlobalMap& g, Eigen::Vector2d a, Eigen::Vector2d b) {
  MapWall w;
  w.a = a;
  w.b = b;
  g.walls.push_back(w);
}
void addEdge(GlobalMap& g, Eigen::Vector2d p, const char* src) {
  MapEdge e;
  e.p = p;
  e.source = src;
  g.edges.push_back(e);
}
// A wall from a to b (axis-aligned) with door gaps; edges at each wall piece end.
void wallWithDoors(GlobalMap& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                   std::mt19937& rng, double door_prob_per_m) {
  const double len = (b - a).norm();
  const Eigen::Vector2d u = (b - a) / len;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double s = 0.0, piece_start = 0.0;
  while (s + 1.5 < len) {
    s += 0.5 + 2.0 * U(rng);
    if (s + 1.4 > len) break;
    if (U(rng) < door_prob_per_m * 2.5) {
      addWall(g, a + u * piece_start, a + u * s);
      addEdge(g, a + u * s, "door_frame");
      addEdge(g, a + u * (s + 0.9), "door_frame");
      piece_start = s + 0.9;
      s += 0.9;
    }
  }
  addWall(g, a + u * piece_start, b);
}
}  // namespace

GlobalMap corridor(double length, double width, unsigned seed, bool point_symmetric) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  GlobalMap g;
  g.name = point_symmetric ? "synthetic_symmetric_corridor" : "synthetic_corridor";
  addWall(g, {0, 0}, {length, 0});
  addWall(g, {0, width}, {length, width});
  addWall(g, {0, 0}, {0, width});
  addWall(g, {length, 0}, {length, width});
  addEdge(g, {0, 0}, "corner");
  addEdge(g, {0, width}, "corner");
  addEdge(g, {length, 0}, "corner");
  addEdge(g, {length, width}, "corner");
  std::vector<Eigen::Vector2d> pts;
  for (int side = 0; side < 2; ++side) {
    double x = 0.3 + 1.5 * U(rng);
    const double lim = point_symmetric ? length / 2.0 : length - 1.2;
    while (x + 0.9 < lim) {
      const double y = side == 0 ? 0.0 : width;
      pts.push_back({x, y});
      pts.push_back({x + 0.9, y});
      x += 0.9 + 0.5 + 2.0 * U(rng);
    }
  }
  // Pillars and cabinets standing proud of the walls (two visible corners each).
  const int extras = static_cast<int>(length / 3.0);
  for (int i = 0; i < extras; ++i) {
    const double x = 0.3 + ((point_symmetric ? length / 2.0 : length) - 0.9) * U(rng);
    const bool south = U(rng) < 0.5;
    const double y = south ? 0.2 : width - 0.2;
    pts.push_back({x, y});
    pts.push_back({x + 0.3 + 0.5 * U(rng), y});
  }
  for (const auto& p : pts) {
    addEdge(g, p, "door_frame");
    if (point_symmetric) addEdge(g, Eigen::Vector2d(length, width) - p, "door_frame");
  }
  return g;
}

GlobalMap manhattan(double width, double height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  GlobalMap g;
  g.name = "synthetic_manhattan";
  const double block = 8.0, corr = 2.0, pitch = block + corr;
  addWall(g, {0, 0}, {width, 0});
  addWall(g, {0, height}, {width, height});
  addWall(g, {0, 0}, {0, height});
  addWall(g, {width, 0}, {width, height});
  for (double bx = corr; bx + block <= width - corr + 1e-9; bx += pitch)
    for (double by = corr; by + block <= height - corr + 1e-9; by += pitch) {
      const Eigen::Vector2d c00(bx, by), c10(bx + block, by), c11(bx + block, by + block),
          c01(bx, by + block);
      for (const auto& c : {c00, c10, c11, c01}) addEdge(g, c, "corner");
      wallWithDoors(g, c00, c10, rng, 0.3);
      wallWithDoors(g, c10, c11, rng, 0.3);
      wallWithDoors(g, c11, c01, rng, 0.3);
      wallWithDoors(g, c01, c00, rng, 0.3);
    }
  // Pillars in the corridors.
  const int pillars = static_cast<int>(width * height / 40.0);
  for (int i = 0; i < pillars; ++i) {
    const double x = width * U(rng), y = height * U(rng);
    const double fx = std::fmod(x, pitch), fy = std::fmod(y, pitch);
    if (fx < corr || fy < corr) addEdge(g, {x, y}, "pillar");
  }
  return g;
}

ViewCone viewCone(const ViewOptions& opt) {
  ViewCone c;
  c.half_fov = opt.fov / 2;
  c.min_depth = opt.min_range;
  c.max_depth = opt.max_range * std::cos(opt.fov / 2);
  return c;
}

ViewOptions wideView() {
  ViewOptions vo;
  vo.fov = deg2rad(100);
  vo.max_range = 5.0;
  return vo;
}

void addHeading(MatureMap& m, const Pose2& map_T_base, double bias, double std) {
  m.heading.valid = true;
  m.heading.stamp = m.stamp;
  m.heading.heading = wrapToManhattan(map_T_base.theta + bias);
  m.heading.variance = std * std;
}

MatureMap matureView(const GlobalMap& map, const Pose2& map_T_base, const ViewOptions& opt,
                     std::mt19937& rng, double stamp) {
  MatureMap m;
  m.stamp = stamp;
  m.points = view(map, map_T_base, opt, rng);
  m.maps_merged = 3;
  m.views.assign(2, viewCone(opt));
  return m;
}

std::vector<FloorPoint> view(const GlobalMap& map, const Pose2& T, const ViewOptions& opt,
                             std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, opt.noise);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<FloorPoint> out;
  const Pose2 inv = T.inverse();
  auto make = [&](const Eigen::Vector2d& pb, double s) {
    FloorPoint fp;
    fp.p = pb + Eigen::Vector2d(N(rng), N(rng));
    fp.cov = Eigen::Matrix2d::Identity() * std::max(opt.noise * opt.noise, 1e-6);
    fp.score = static_cast<float>(s);
    fp.observations = 3;
    return fp;
  };
  for (const auto& e : map.edges) {
    const Eigen::Vector2d pb = inv * e.p;
    const double r = pb.norm();
    if (r < opt.min_range || r > opt.max_range) continue;
    if (std::abs(std::atan2(pb.y(), pb.x())) > opt.fov / 2) continue;
    const Eigen::Vector2d a = T.translation();
    const Eigen::Vector2d d = e.p - a;
    if (segmentCrossesWalls(map.walls, a, a + d * ((d.norm() - 0.05) / d.norm()))) continue;
    if (U(rng) < opt.dropout) continue;
    out.push_back(make(pb, opt.score_min + (opt.score_max - opt.score_min) * U(rng)));
  }
  for (int i = 0; i < opt.clutter; ++i) {
    const double r = opt.min_range + (opt.max_range - opt.min_range) * U(rng);
    const double b = (U(rng) - 0.5) * opt.fov;
    out.push_back(make(Eigen::Vector2d(r * std::cos(b), r * std::sin(b)),
                       opt.score_min + (opt.score_max - opt.score_min) * U(rng) * 0.5));
  }
  std::shuffle(out.begin(), out.end(), rng);
  return out;
}

bool randomPose(const GlobalMap& map, const ViewOptions& opt, std::mt19937& rng, int min_points,
                Pose2* pose, int tries, const std::function<bool(const Eigen::Vector2d&)>& inside) {
  const Eigen::Vector4d b = mapExtent(map);
  std::uniform_real_distribution<double> X(b[0] + 0.3, b[2] - 0.3), Y(b[1] + 0.3, b[3] - 0.3),
      A(-kPi, kPi);
  ViewOptions clean = opt;
  clean.dropout = 0.0;
  clean.clutter = 0;
  clean.noise = 0.0;
  for (int t = 0; t < tries; ++t) {
    const Pose2 p(X(rng), Y(rng), A(rng));
    bool near_wall = false;
    for (const auto& w : map.walls) {
      const Eigen::Vector2d ab = w.b - w.a;
      const double s = std::clamp((p.translation() - w.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((w.a + s * ab - p.translation()).norm() < 0.3) {
        near_wall = true;
        break;
      }
    }
    if (near_wall || (inside && !inside(p.translation()))) continue;
    if (static_cast<int>(view(map, p, clean, rng).size()) >= min_points) {
      *pose = p;
      return true;
    }
  }
  return false;
}

}  // namespace synthetic
}  // namespace edgeloc
