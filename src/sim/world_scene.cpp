#include "edgeloc/sim/world_scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "edgeloc/core/geometry.h"

namespace edgeloc {
namespace sim {

void WorldSceneOptions::validate() const {
  if (!(texels_per_metre >= 8.0) || texels_per_metre > 512.0)
    throw std::invalid_argument("world_scene: texels_per_metre must be in [8, 512]");
  if (!(max_quad_length > 0.2))
    throw std::invalid_argument("world_scene: max_quad_length must be > 0.2 m");
  if (ambient < 0.0 || ambient > 2.0)
    throw std::invalid_argument("world_scene: ambient must be in [0, 2]");
  if (light_gain < 0.0) throw std::invalid_argument("world_scene: light_gain must be >= 0");
  if (!(light_spacing > 0.05))
    throw std::invalid_argument("world_scene: light_spacing must be > 0.05 m");
  if (!(exposure > 0.0)) throw std::invalid_argument("world_scene: exposure must be > 0");
}

double surfaceGray(const Surface& s) {
  return std::max(0.0, std::min(1.0, 0.299 * s.rgb.x() + 0.587 * s.rgb.y() + 0.114 * s.rgb.z()));
}

namespace {

Pattern patternOf(const std::string& t) {
  if (t == "wood" || t == "dark_wood" || t == "laminate" || t == "cork") return Pattern::Wood;
  if (t == "concrete" || t == "brick" || t == "marble") return Pattern::Concrete;
  if (t == "tiles") return Pattern::Tiles;
  if (t == "carpet" || t == "fabric") return Pattern::Carpet;
  return Pattern::Plaster;  // plaster, paint, metal, glass, paper, plain colour
}

class Builder {
 public:
  Builder(const World& w, const WorldSceneOptions& o) : w_(w), o_(o) {}

  Scene build() {
    makeLights();
    for (size_t i = 0; i < w_.walls.size(); ++i) addWall(i);
    addFloorAndCeiling();
    for (const Box& b : w_.objects) addObject(b);
    if (o_.include_unmapped)
      for (const Box& b : w_.unmapped) addObject(b);
    for (TexturedQuad& q : s_.quads) shadeTexture(q, s_.lights, o_.ambient, o_.exposure);
    for (TexturedQuad& q : lights_quads_) s_.quads.push_back(q);  // fixtures: bright, unshaded
    s_.background = 0.05;
    return s_;
  }

 private:
  const World& w_;
  const WorldSceneOptions& o_;
  Scene s_;
  uint64_t seed_counter_ = 0;

  uint64_t nextSeed() { return o_.seed * 1000003ull + (++seed_counter_) * 7919ull; }

  // Brick and marble with their own patterns (world materials); their joints and veins are a
  // few millimetres, so they get kMaterialTexelScale times the texel density.
  static constexpr double kMaterialTexelScale = 4.0;
  bool distinct(const Surface& s) const {
    return (s.texture == "brick" && w_.materials.brick_enabled) ||
           (s.texture == "marble" && w_.materials.marble_enabled);
  }
  // The texture of `surf` on quad q: the world's brick or marble pattern (continuous over the
  // pieces of a face: it follows the quad's surface coordinates, one pattern seed per site),
  // else the legacy noise pattern of its name.
  cv::Mat surfaceTexture(const Surface& surf, const TexturedQuad& q, int tw, int th, double ppm,
                         double gray, uint64_t seed) const {
    if (surf.texture == "brick" && w_.materials.brick_enabled)
      return makeBrickTexture(tw, th, texelFrameOf(q, tw, th), gray, w_.materials.brick,
                              o_.seed * 31 + 1);
    if (surf.texture == "marble" && w_.materials.marble_enabled)
      return makeMarbleTexture(tw, th, texelFrameOf(q, tw, th), gray, w_.materials.marble,
                               o_.seed * 31 + 2);
    return makeTexture(patternOf(surf.texture), tw, th, ppm, gray, seed);
  }

  void texturedQuad(TexturedQuad q, const Surface& surf, double gray_scale = 1.0) {
    if (q.width <= 1e-4 || q.height <= 1e-4) return;
    const int n = std::max(1, static_cast<int>(std::ceil(q.width / o_.max_quad_length)));
    const double piece = q.width / n;
    for (int i = 0; i < n; ++i) {
      TexturedQuad p = q;
      p.origin = q.origin + q.u * (piece * i);
      p.width = piece;
      const uint64_t seed = nextSeed();
      const double ppm = o_.texels_per_metre * (distinct(surf) ? kMaterialTexelScale : 1.0);
      const int tw = std::max(4, static_cast<int>(std::ceil(piece * ppm)));
      const int th = std::max(4, static_cast<int>(std::ceil(q.height * ppm)));
      p.texture = surfaceTexture(surf, p, tw, th, ppm, surfaceGray(surf) * gray_scale, seed);
      s_.quads.push_back(p);
    }
  }

  void box(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw, double gray) {
    SolidBox b;
    b.pose = Eigen::Translation3d(center) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    b.size = size;
    b.gray = std::max(0.0, std::min(1.0, gray));
    s_.boxes.push_back(b);
  }

  void makeLights() {
    for (const LightStrip& l : w_.lights) {
      // A strip hangs under the ceiling over its midpoint (ceiling.height without regions).
      const double zc = w_.ceilingHeightAt(0.5 * (l.from + l.to));
      const Eigen::Vector2d d = l.to - l.from;
      const double len = d.norm();
      const int n = std::max(1, static_cast<int>(std::round(len / o_.light_spacing)));
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d p = l.from + d * ((i + 0.5) / n);
        SceneLight sl;
        sl.p = Eigen::Vector3d(p.x(), p.y(), zc - 0.05);
        sl.intensity = o_.light_gain * l.intensity * (len / n);
        s_.lights.push_back(sl);
      }
      // The fixture itself: a bright panel just under the ceiling (drawn unshaded).
      TexturedQuad q;
      const Eigen::Vector2d u = len > 1e-9 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
      const Eigen::Vector2d nrm(-u.y(), u.x());
      const Eigen::Vector2d o2 = l.from - nrm * (0.5 * l.width);
      q.u = Eigen::Vector3d(u.x(), u.y(), 0.0);
      q.v = -Eigen::Vector3d(nrm.x(), nrm.y(), 0.0);  // u x v = -z: faces down
      q.origin = Eigen::Vector3d(o2.x(), o2.y(), zc - 0.01) +
                 Eigen::Vector3d(nrm.x(), nrm.y(), 0) * l.width;
      q.width = len;
      q.height = l.width;
      const int v = static_cast<int>(std::round(180 + 75 * std::min(1.0, l.intensity)));
      q.texture = cv::Mat(std::max(4, static_cast<int>(l.width * 32)),
                          std::max(4, static_cast<int>(len * 32)), CV_8U, cv::Scalar(v));
      lights_quads_.push_back(q);
    }
  }
  std::vector<TexturedQuad> lights_quads_;

  // Extension of a wall end that touches another wall [m].
  double endExtension(size_t wi, const Eigen::Vector2d& p) const {
    double ext = 0.0;
    for (size_t j = 0; j < w_.walls.size(); ++j) {
      if (j == wi) continue;
      const Wall& o = w_.walls[j];
      const Eigen::Vector2d ab = o.to - o.from;
      const double t =
          std::max(0.0, std::min(1.0, (p - o.from).dot(ab) / std::max(1e-12, ab.squaredNorm())));
      if ((o.from + t * ab - p).norm() < 1e-3) ext = std::max(ext, 0.5 * o.thickness);
    }
    return ext;
  }

  void addWall(size_t wi) {
    const Wall& wl = w_.walls[wi];
    const double L = wl.length();
    if (L < 1e-6) return;
    const Eigen::Vector2d d = wl.direction(), n = wl.leftNormal();
    const double e0 = endExtension(wi, wl.from), e1 = endExtension(wi, wl.to);
    const double half = 0.5 * wl.thickness, H = wl.height;
    // Solid intervals along the wall [s0, s1] (s from `from`), extended at joined ends.
    std::vector<std::pair<double, double>> solid;
    double s = -e0;
    for (const WallOpening& op : wl.openings) {
      solid.emplace_back(s, op.at);
      s = op.at + op.width;
    }
    solid.emplace_back(s, L + e1);
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      if (left ? !wl.leftVisible() : !wl.rightVisible()) continue;
      const double off = left ? half : -half;
      const Eigen::Vector2d sn = left ? n : Eigen::Vector2d(-n);
      auto at = [&](double sp) -> Eigen::Vector2d { return wl.from + d * sp + n * off; };
      // Face pieces: a left face runs a->b along d, a right face from b->a (facing outwards).
      auto face = [&](double s0, double s1, double z0, double z1, const Surface& surf) {
        if (s1 - s0 < 1e-5 || z1 - z0 < 1e-5) return;
        TexturedQuad q = left ? wallQuad(at(s0), at(s1), z0, z1) : wallQuad(at(s1), at(s0), z0, z1);
        texturedQuad(q, surf);
      };
      for (const auto& iv : solid) face(iv.first, iv.second, 0.0, H, wl.surface);
      for (const WallOpening& op : wl.openings) {
        face(op.at, op.at + op.width, op.height, H, wl.surface);  // lintel
        // Frame trim proud of the face.
        if (op.frame_width > 0.0) {
          const double g = surfaceGray(op.frame_surface);
          const double fd = std::max(0.005, op.frame_depth);
          const double zt = op.height + op.frame_width;
          for (double c : {op.at - 0.5 * op.frame_width, op.at + op.width + 0.5 * op.frame_width}) {
            const Eigen::Vector2d p = wl.from + d * c + sn * (half + 0.5 * fd);
            box(Eigen::Vector3d(p.x(), p.y(), 0.5 * zt), Eigen::Vector3d(op.frame_width, fd, zt),
                std::atan2(d.y(), d.x()), g);
          }
          const Eigen::Vector2d p = wl.from + d * (op.at + 0.5 * op.width) + sn * (half + 0.5 * fd);
          box(Eigen::Vector3d(p.x(), p.y(), op.height + 0.5 * op.frame_width),
              Eigen::Vector3d(op.width, fd, op.frame_width), std::atan2(d.y(), d.x()), g);
        }
        if (op.door) {
          // Panel recessed behind this face.
          const double rec = std::min(std::max(0.0, op.door_recess), wl.thickness);
          const Eigen::Vector2d a = wl.from + d * op.at + sn * (half - rec);
          const Eigen::Vector2d b = wl.from + d * (op.at + op.width) + sn * (half - rec);
          TexturedQuad q = left ? wallQuad(a, b, 0.0, op.height) : wallQuad(b, a, 0.0, op.height);
          if (op.glass) {
            q.transmission = op.glass_transmission;
            q.reflection = op.glass_reflection;
          }
          texturedQuad(q, op.door_surface);
          // Handle: a small dark box near the latch side.
          const Eigen::Vector2d hp =
              wl.from + d * (op.at + op.width - 0.08) + sn * (half - rec + 0.03);
          box(Eigen::Vector3d(hp.x(), hp.y(), 1.0), Eigen::Vector3d(0.12, 0.04, 0.03),
              std::atan2(d.y(), d.x()), 0.15);
        }
      }
      // Baseboard on the solid parts of this face (between frames).
      if (wl.baseboard && w_.baseboard.height > 0.0) {
        const double bh = w_.baseboard.height, bd = std::max(0.004, w_.baseboard.depth);
        double b0 = -e0;
        std::vector<std::pair<double, double>> runs;
        for (const WallOpening& op : wl.openings) {
          runs.emplace_back(b0, op.frameStart());
          b0 = op.frameEnd();
        }
        runs.emplace_back(b0, L + e1);
        for (const auto& r : runs) {
          const double len = r.second - r.first;
          if (len < 0.01) continue;
          const Eigen::Vector2d p =
              wl.from + d * (0.5 * (r.first + r.second)) + sn * (half + 0.5 * bd);
          box(Eigen::Vector3d(p.x(), p.y(), 0.5 * bh), Eigen::Vector3d(len, bd, bh),
              std::atan2(d.y(), d.x()), surfaceGray(w_.baseboard.surface));
        }
      }
    }
    // Reveals (the slab's section) at each opening and at free ends: perpendicular quads.
    auto reveal = [&](double sp, bool facing_forward, double z0, double z1) {
      const Eigen::Vector2d a = wl.from + d * sp + n * half, b = wl.from + d * sp - n * half;
      // wallQuad(a, b) faces the left of a->b, which is +d.
      TexturedQuad q = facing_forward ? wallQuad(a, b, z0, z1) : wallQuad(b, a, z0, z1);
      texturedQuad(q, wl.surface, 0.9);
    };
    if (e0 == 0.0) reveal(0.0, false, 0.0, H);
    if (e1 == 0.0) reveal(L, true, 0.0, H);
    for (const WallOpening& op : wl.openings) {
      reveal(op.at, true, 0.0, op.height);
      reveal(op.at + op.width, false, 0.0, op.height);
      // Underside of the lintel.
      TexturedQuad q;
      const Eigen::Vector2d o2 = wl.from + d * op.at - n * half;
      q.origin = Eigen::Vector3d(o2.x(), o2.y(), op.height);
      q.u = Eigen::Vector3d(d.x(), d.y(), 0);
      q.v = Eigen::Vector3d(n.x(), n.y(), 0);
      if (q.u.cross(q.v).z() > 0) {  // must face down
        q.origin += q.v * wl.thickness;
        q.v = -q.v;
      }
      q.width = op.width;
      q.height = wl.thickness;
      texturedQuad(q, wl.surface, 0.8);
    }
  }

  // Cell boundaries along one axis: every `step` from lo (the quads of old), plus the ceiling
  // regions' sides inside (lo, hi) when there are regions.
  std::vector<double> cellBreaks(double lo, double hi, double step, int axis) const {
    std::vector<double> v;
    for (double x = lo; x < hi - 1e-6; x += step) v.push_back(x);
    if (!w_.ceiling_regions.empty()) {
      for (const CeilingRegion& r : w_.ceiling_regions)
        for (double e : {r.min[axis], r.max[axis]})
          if (e > lo + 1e-6 && e < hi - 1e-6) v.push_back(e);
      std::sort(v.begin(), v.end());
      std::vector<double> u;
      for (double x : v)
        if (u.empty() || x - u.back() > 1e-6) u.push_back(x);
      v.swap(u);
    }
    return v;
  }

  // A floor surface's texture. The `tiles` pattern has its own axis-aligned 0.3 m grid; under a
  // rotated or rectangular tiling (whose grout is drawn over it) that grid would cross the
  // tiles, so there a `tiles` surface is the plain fine-grained ground (the plaster pattern).
  cv::Mat floorTexture(const Surface& surf, const TexturedQuad& q, int tw, int th, double ppm,
                       double gray, uint64_t seed) const {
    const bool custom = w_.floor.angle != 0.0 || w_.floor.tile_size_y > 0.0;
    if (custom && w_.floor.tile_size > 0.0 && patternOf(surf.texture) == Pattern::Tiles)
      return makeTexture(Pattern::Plaster, tw, th, ppm, gray, seed);
    return surfaceTexture(surf, q, tw, th, ppm, gray, seed);
  }

  void addFloorAndCeiling() {
    Eigen::Vector4d b = w_.bounds();
    b += Eigen::Vector4d(-0.5, -0.5, 0.5, 0.5);
    const double step = o_.max_quad_length;
    const double ppm = o_.texels_per_metre;
    const bool regions = !w_.ceiling_regions.empty();
    const std::vector<double> xs = cellBreaks(b(0), b(2), step, 0),
                              ys = cellBreaks(b(1), b(3), step, 1);
    // Without regions a cell ends at min(end, start + step), bit for bit the old quads.
    auto cellEnd = [&](const std::vector<double>& v, size_t i, double hi) {
      return regions ? (i + 1 < v.size() ? v[i + 1] : hi) : std::min(hi, v[i] + step);
    };
    std::vector<std::vector<double>> heights(xs.size(), std::vector<double>(ys.size()));
    const double cos_a = std::cos(w_.floor.angle), sin_a = std::sin(w_.floor.angle);
    for (size_t i = 0; i < xs.size(); ++i)
      for (size_t j = 0; j < ys.size(); ++j) {
        const double x = xs[i], y = ys[j];
        const double x1 = cellEnd(xs, i, b(2)), y1 = cellEnd(ys, j, b(3));
        // Floor: checkerboard of the two surfaces, aligned to the world's tile origin.
        TexturedQuad f = horizontalQuad(x, y, x1, y1, 0.0, true);
        const int tw = std::max(4, static_cast<int>(std::ceil((x1 - x) * ppm)));
        const int th = std::max(4, static_cast<int>(std::ceil((y1 - y) * ppm)));
        const double ga = surfaceGray(w_.floor.a), gb = surfaceGray(w_.floor.b);
        cv::Mat ta = floorTexture(w_.floor.a, f, tw, th, ppm, ga, nextSeed());
        cv::Mat tex = ta.clone();
        if (w_.floor.tile_size > 0.0) {
          cv::Mat tb = floorTexture(w_.floor.b, f, tw, th, ppm, gb, nextSeed());
          const double ts = w_.floor.tile_size, ts_y = w_.floor.tileSizeY();
          const int grout = std::max(1, static_cast<int>(std::round(0.005 * ppm)));
          for (int r = 0; r < th; ++r)
            for (int c = 0; c < tw; ++c) {
              // Texture row 0 is the top (y1 for a floor quad facing up, v = +y).
              const double px = x + (c + 0.5) / ppm - w_.floor.origin.x();
              const double py = y1 - (r + 0.5) / ppm - w_.floor.origin.y();
              // In the tiling's frame (rotated by floor.angle; the identity at angle 0).
              const double wx = cos_a * px + sin_a * py, wy = cos_a * py - sin_a * px;
              const long ix = static_cast<long>(std::floor(wx / ts)),
                         iy = static_cast<long>(std::floor(wy / ts_y));
              if (((ix + iy) & 1L) != 0) tex.at<uint8_t>(r, c) = tb.at<uint8_t>(r, c);
              const double fx = wx / ts - ix, fy = wy / ts_y - iy;
              if (fx * ts * ppm < grout || fy * ts_y * ppm < grout)
                tex.at<uint8_t>(r, c) = static_cast<uint8_t>(tex.at<uint8_t>(r, c) * 0.7);
            }
        }
        f.texture = tex;
        s_.quads.push_back(f);
        const double zc = regions
                              ? w_.ceilingHeightAt(Eigen::Vector2d(0.5 * (x + x1), 0.5 * (y + y1)))
                              : w_.ceiling.height;
        heights[i][j] = zc;
        TexturedQuad c = horizontalQuad(x, y, x1, y1, zc, false);
        c.texture = makeTexture(Pattern::Ceiling, tw / 2 + 2, th / 2 + 2, ppm / 2,
                                surfaceGray(w_.ceiling.surface), nextSeed());
        s_.quads.push_back(c);
      }
    if (!regions) return;
    // Where the ceiling steps between two cells, a vertical face (a bulkhead) closes the gap from
    // the lower ceiling up to the higher one, facing the higher cell (it is seen from under it).
    const double gray = surfaceGray(w_.ceiling.surface);
    auto bulkhead = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& e, double z0, double z1) {
      TexturedQuad q = wallQuad(a, e, z0, z1);  // faces the left of a->e
      const int tw = std::max(4, static_cast<int>(std::ceil(q.width * ppm)));
      const int th = std::max(4, static_cast<int>(std::ceil(q.height * ppm)));
      q.texture = makeTexture(patternOf(w_.ceiling.surface.texture), tw, th, ppm, gray, nextSeed());
      s_.quads.push_back(q);
    };
    for (size_t i = 0; i < xs.size(); ++i)
      for (size_t j = 0; j < ys.size(); ++j) {
        const double x1 = cellEnd(xs, i, b(2)), y1 = cellEnd(ys, j, b(3));
        const double h = heights[i][j];
        if (i + 1 < xs.size() && heights[i + 1][j] != h) {  // the face at x = x1
          const double h2 = heights[i + 1][j];
          const Eigen::Vector2d lo(x1, ys[j]), hi(x1, y1);
          if (h2 > h)  // the higher cell is at +x: face +x, the left of hi -> lo
            bulkhead(hi, lo, h, h2);
          else
            bulkhead(lo, hi, h2, h);
        }
        if (j + 1 < ys.size() && heights[i][j + 1] != h) {  // the face at y = y1
          const double h2 = heights[i][j + 1];
          const Eigen::Vector2d lo(xs[i], y1), hi(x1, y1);
          if (h2 > h)  // the higher cell is at +y: face +y, the left of lo -> hi
            bulkhead(lo, hi, h, h2);
          else
            bulkhead(hi, lo, h2, h);
        }
      }
  }

  void addObject(const Box& b) {
    const double g = surfaceGray(b.surface);
    const Eigen::Vector2d c = b.center;
    const Eigen::Rotation2Dd R(b.yaw);
    auto local = [&](double lx, double ly, double z, const Eigen::Vector3d& size, double gray) {
      const Eigen::Vector2d p = c + R * Eigen::Vector2d(lx, ly);
      box(Eigen::Vector3d(p.x(), p.y(), b.z + z), size, b.yaw, gray);
    };
    const double sx = b.size.x(), sy = b.size.y(), h = b.height;
    switch (b.kind) {
      case BoxKind::kBookshelf: {
        // The open front faces the local +x: sides, back, top, bottom,
        // back, shelves and rows of books of varying height and shade.
        const double t = 0.02;
        local(0, sy / 2 - t / 2, h / 2, Eigen::Vector3d(sx, t, h), g);
        local(0, -sy / 2 + t / 2, h / 2, Eigen::Vector3d(sx, t, h), g);
        local(-sx / 2 + t / 2, 0, h / 2, Eigen::Vector3d(t, sy, h), g * 0.8);
        const int shelves = std::max(2, static_cast<int>(h / 0.35));
        cv::RNG rng(static_cast<uint64_t>(nextSeed()));
        for (int i = 0; i <= shelves; ++i) {
          const double z = i * (h - t) / shelves + t / 2;
          local(0, 0, z, Eigen::Vector3d(sx, sy - 2 * t, t), g);
          if (i == shelves) break;
          double y = -sy / 2 + t;
          while (y < sy / 2 - t - 0.03) {
            const double bw = rng.uniform(0.02, 0.06), bh = rng.uniform(0.18, 0.30);
            if (y + bw > sy / 2 - t) break;
            local(-0.02, y + bw / 2, z + t / 2 + bh / 2, Eigen::Vector3d(sx * 0.75, bw, bh),
                  rng.uniform(0.1, 0.8));
            y += bw + 0.003;
          }
        }
        break;
      }
      case BoxKind::kChair: {
        const double seat = std::min(0.46, 0.5 * h), leg = 0.035;
        for (double lx : {-sx / 2 + leg, sx / 2 - leg})
          for (double ly : {-sy / 2 + leg, sy / 2 - leg})
            local(lx, ly, seat / 2, Eigen::Vector3d(leg, leg, seat), g * 0.6);
        local(0, 0, seat, Eigen::Vector3d(sx, sy, 0.04), g);
        local(-sx / 2 + 0.03, 0, seat + (h - seat) / 2, Eigen::Vector3d(0.04, sy, h - seat), g);
        break;
      }
      case BoxKind::kTable: {
        const double leg = 0.05;
        for (double lx : {-sx / 2 + leg, sx / 2 - leg})
          for (double ly : {-sy / 2 + leg, sy / 2 - leg})
            local(lx, ly, (h - 0.03) / 2, Eigen::Vector3d(leg, leg, h - 0.03), g * 0.6);
        local(0, 0, h - 0.015, Eigen::Vector3d(sx, sy, 0.03), g);
        break;
      }
      case BoxKind::kShelf:
      case BoxKind::kCabinet: {
        local(0, 0, h / 2, Eigen::Vector3d(sx, sy, h), g);
        // Door gaps / drawer lines: slightly proud dark strips on the front (+x) face.
        local(sx / 2 + 0.002, 0, h / 2, Eigen::Vector3d(0.004, 0.01, h * 0.9), g * 0.4);
        break;
      }
      default:
        local(0, 0, h / 2, Eigen::Vector3d(sx, sy, h), g);
        break;
    }
  }
};

}  // namespace

Scene buildWorldScene(const World& world, const WorldSceneOptions& opt) {
  opt.validate();
  Builder b(world, opt);
  Scene s = b.build();
  s.one_sided = true;  // each wall face a quad facing its room, floors up, ceilings down
  return s;
}

}  // namespace sim
}  // namespace edgeloc
