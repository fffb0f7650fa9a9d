// A renderer-neutral 3D scene for the simulator: textured rectangles (walls, floor, ceiling, door
// leaves, lights), solid boxes (furniture, pillars, baseboards) and primitives (Part). Lighting is
// baked into textures (shadeTexture) so the shading varies along the corridor at no render cost.
// ROS-free; MRPT stays in src/sim.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "edgeloc/core/world.h"
#include "edgeloc/sim/people.h"

namespace edgeloc {
namespace sim {

/// A rectangle origin + a*u + b*v, a in [0, width], b in [0, height] (u, v orthonormal).
/// texture: CV_8UC1, row 0 at b = height (top), column 0 at a = 0.
struct TexturedQuad {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitZ();
  double width = 1.0, height = 1.0;  ///< [m]
  cv::Mat texture;
  /// A see-through pane when >= 0 (issue 14): the renderer shows what is behind it scaled by
  /// `transmission`, plus `reflection` x the pane's own (lit) texture. < 0: opaque.
  double transmission = -1.0;
  double reflection = 0.0;
  bool seeThrough() const { return transmission >= 0.0; }
};

/// An axis-aligned (in its own pose) solid box of the given size centred at pose, uniform albedo,
/// lit by the renderer's directional lights.
struct SolidBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  ///< [m]
  double gray = 0.5;                               ///< albedo 0..1
};

/// A point light of the ceiling, used to bake shading.
struct SceneLight {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< [m]
  double intensity = 1.0;                       ///< relative
};

struct Scene {
  std::vector<TexturedQuad> quads;
  std::vector<SolidBox> boxes;
  std::vector<Part> parts;  ///< static primitives (e.g. round pillars)
  std::vector<SceneLight> lights;
  double background = 0.0;  ///< grey of the void [0..1]
  /// Whether a quad is never seen from behind where nothing else is in front of it: every wall
  /// face has a quad on each side, floor and ceiling face the rooms (buildWorldScene's scenes).
  /// Then RenderOptions::cull_back_faces may skip the quads' back faces without changing a pixel.
  bool one_sided = false;
};

/// Procedural textures (deterministic for a seed), grey levels 0..255.
enum class Pattern { Plaster, Concrete, Wood, Tiles, Carpet, Ceiling };
/// A texture of `px_w` x `px_h` texels showing the pattern around mean albedo `albedo` (0..1) with
/// feature scale given in texels per metre `ppm`.
cv::Mat makeTexture(Pattern pattern, int px_w, int px_h, double ppm, double albedo, uint64_t seed);

/// Where a quad's texels lie on its surface: texel (column c, row r) is at surface coordinates
/// s = s0 + (c + 0.5) ds, t = t0 - (r + 0.5) dt [m]. A quad's (s, t) are the dot products of the
/// texel's point with u and v, so the pieces of one face continue each other's pattern; on a wall
/// face (v = +z) t is the height above the floor.
struct TexelFrame {
  double s0 = 0.0, ds = 1.0 / 64, t0 = 0.0, dt = 1.0 / 64;
};
/// The texel frame of a quad with a px_w x px_h texture.
TexelFrame texelFrameOf(const TexturedQuad& q, int px_w, int px_h);

/// Brick in stretcher bond (issue 14): bed joints every brick_height + joint in t (the first at
/// t = 0), head joints every brick_length + joint in s, offset by half of that in odd courses;
/// mortar in the mortar colour's grey, the bricks around `albedo` with a shade per brick and a
/// fine grain. Joints are area-sampled (a texel's mortar fraction), so joints narrower than a
/// texel keep their mean darkness. Deterministic for a seed.
cv::Mat makeBrickTexture(int px_w, int px_h, const TexelFrame& f, double albedo,
                         const BrickMaterial& m, uint64_t seed);
/// Marble (issue 14): a light, faintly clouded ground around `albedo` with thin dark veins along
/// the zero lines of sin(pi (s cos a + t sin a) / vein_spacing + pi turbulence n(s, t)), n a
/// fractal value noise of the surface coordinates (so the veins meander and continue across
/// pieces). A vein's darkening is vein_depth exp(-(d / w)^2) at distance d from its centre line,
/// w = vein_width / 2, prefiltered to the texel size (w = sqrt(w^2 + texel^2 / 4), the depth
/// scaled to keep its area). `a` and the noise derive from the seed.
cv::Mat makeMarbleTexture(int px_w, int px_h, const TexelFrame& f, double albedo,
                          const MarbleMaterial& m, uint64_t seed);

/// Multiplies each texel of quad.texture by the irradiance from `lights` plus `ambient`, times
/// `exposure` (at most 1.6). Each light is a ceiling fixture whose radiant intensity towards a
/// direction at angle t from straight down is intensity (0.3 + 0.7 cos t) / 0.65 (below its
/// plane; the constant part only above it): the flux of an isotropic lamp of that intensity into
/// the lower half-space, concentrated under the fixture. Inverse-square falloff and Lambert's
/// cosine on the quad's normal u x v. A texel 1 m straight under a light of intensity 1, facing
/// it, gets 1 / 0.65 + ambient.
void shadeTexture(TexturedQuad& quad, const std::vector<SceneLight>& lights, double ambient,
                  double exposure = 1.0);

/// Convenience builders.
/// A vertical rectangle from floor point a to b, between heights z0 and z1, facing the left of
/// a->b.
TexturedQuad wallQuad(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z0, double z1);
/// A horizontal rectangle [x0, x1] x [y0, y1] at height z, facing up (floor) or down (ceiling).
TexturedQuad horizontalQuad(double x0, double y0, double x1, double y1, double z, bool facing_up);

}  // namespace sim
}  // namespace edgeloc
