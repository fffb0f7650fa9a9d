// Offscreen stereo rendering of a Scene with MRPT's CFBORender (software EGL, no display) and a
// sensor model (exposure, blur, noise, optional lens distortion from camera_info). ROS-free.
// Camera poses are REP-103 optical frames in the map frame (x right, y down, z forward).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/sim/scene.h"
#include "edgeloc/sim/sensor.h"

namespace edgeloc {
namespace sim {

struct RenderOptions {
  int width = 640, height = 480;  ///< [px]; the calibration is scaled when it differs
  double clip_near = 0.05;        ///< [m]
  double clip_far = 60.0;         ///< [m]
  /// Samples per pixel along each axis: the scene is rendered at supersample x the size and
  /// box-filtered down (INTER_AREA), as a real sensor integrates light over each pixel's area.
  /// An edge's column is then quantised to 1/supersample px (std 0.29 px / supersample; at 1,
  /// 1.95 cm of stereo range std at 2 m on the B21 head). Render time grows with its square.
  int supersample = 2;
  /// Speed (issue 14 item 4). Back faces are not drawn: those of the boxes and parts (closed
  /// solids, so a back face is always behind a front face of the same solid) and, in a scene
  /// marked Scene::one_sided (buildWorldScene's), those of the textured quads.
  bool cull_back_faces = true;
  /// Speed: blending is off (MRPT's viewport turns it on for every draw). Every fragment of
  /// the scene is opaque, alpha exactly 1, for which blending returns the source unchanged; the
  /// software rasteriser still reads and blends the destination of each fragment.
  bool opaque_no_blend = true;
  /// Speed: with opaque_no_blend and no see-through panes, the scene is rendered into a one-
  /// channel (8-bit) framebuffer and read back as grey, not into MRPT's RGB one (the same values:
  /// every pixel of such a scene has r = g = b). Not used when render() is asked for depth.
  bool grey_target = true;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Renders grey images of one scene from any camera pose.
class Renderer {
 public:
  /// `camera` gives the pinhole of the rendered (rectified) image: P's fx, fy, cx, cy.
  Renderer(const Scene& scene, const CameraInfo& camera,
           const RenderOptions& opt = RenderOptions());
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Replaces the dynamic primitives (people). Parts are matched by index; the count may change.
  void setDynamicParts(const std::vector<Part>& parts);
  /// Renders the clean image (CV_8UC1) from map_T_optical; when depth is given it receives the
  /// z-depth [m] per pixel (CV_32FC1, 0 where nothing was hit; with supersampling the sample
  /// nearest the pixel centre).
  cv::Mat render(const Eigen::Isometry3d& map_T_optical, cv::Mat* depth = nullptr);
  int width() const;
  int height() const;
  /// Texture objects of the static scene: the quads' textures are packed into atlas pages of at
  /// most 2048 x 2048 texels, each one texture (one of the GL implementation's texture units, 192
  /// under Mesa's software renderer) and one draw call.
  int textureCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Scales a camera_info to another resolution (K, P rows 0 and 1; P(0,3) scales with fx).
CameraInfo scaleCameraInfo(const CameraInfo& info, int width, int height);

}  // namespace sim
}  // namespace edgeloc
