#include "edgeloc/sim/renderer.h"

#include <mrpt/img/CImage.h>
#include <mrpt/img/TCamera.h>
#include <mrpt/math/CMatrixDynamic.h>
#include <mrpt/opengl/CBox.h>
#include <mrpt/opengl/CFBORender.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CSetOfTexturedTriangles.h>
#include <mrpt/opengl/CSetOfTriangles.h>
#include <mrpt/poses/CPose3D.h>

#include <dlfcn.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "edgeloc/core/geometry.h"

namespace edgeloc {
namespace sim {

namespace {

mrpt::poses::CPose3D toMrpt(const Eigen::Isometry3d& T) {
  mrpt::math::CMatrixDouble44 M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = T.matrix()(r, c);
  return mrpt::poses::CPose3D(M);
}

/// MRPT's directional light, applied on the CPU (see the boxes in the constructor).
struct Shading {
  Eigen::Vector3d to_light = Eigen::Vector3d::UnitZ();
  double ambient = 0.45, diffuse = 0.6;
  uint8_t grey(double albedo, const Eigen::Vector3d& n) const {
    const double v =
        std::max(0.0, std::min(1.0, albedo)) * (ambient + diffuse * std::max(0.0, n.dot(to_light)));
    return static_cast<uint8_t>(std::round(255.0 * std::min(1.0, v)));
  }
};

/// A part's surface in the map frame as triangles, shaded per vertex by the light on the vertex
/// normal: a cylinder of 16 slices with both bases, a sphere of 16 slices x 12 stacks (the
/// tessellation of the MRPT primitives used before).
void appendPart(const Part& p, const Shading& sh, std::vector<mrpt::opengl::TTriangle>& out) {
  using V = mrpt::opengl::TTriangle::Vertex;
  const Eigen::Matrix3d R = p.pose.linear();
  auto vtx = [&](const Eigen::Vector3d& local, const Eigen::Vector3d& n_local) {
    V v;
    const Eigen::Vector3d w = p.pose * local, n = (R * n_local).normalized();
    v.xyzrgba.pt = mrpt::math::TPoint3Df(static_cast<float>(w.x()), static_cast<float>(w.y()),
                                         static_cast<float>(w.z()));
    const uint8_t g = sh.grey(p.gray, n);
    v.xyzrgba.r = v.xyzrgba.g = v.xyzrgba.b = g;
    v.xyzrgba.a = 255;
    v.normal = mrpt::math::TVector3Df(static_cast<float>(n.x()), static_cast<float>(n.y()),
                                      static_cast<float>(n.z()));
    return v;
  };
  auto tri = [&](const V& a, const V& b, const V& c) {
    mrpt::opengl::TTriangle t;
    t.vertices[0] = a;
    t.vertices[1] = b;
    t.vertices[2] = c;
    out.push_back(t);
  };
  constexpr int kSlices = 16;
  if (p.kind == Part::Kind::Sphere) {
    constexpr int kStacks = 12;
    auto dir = [](double th, double ph) {
      return Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                             std::cos(th));
    };
    for (int i = 0; i < kStacks; ++i)
      for (int j = 0; j < kSlices; ++j) {
        const double th0 = kPi * i / kStacks, th1 = kPi * (i + 1) / kStacks;
        const double ph0 = 2 * kPi * j / kSlices, ph1 = 2 * kPi * (j + 1) / kSlices;
        const Eigen::Vector3d a = dir(th0, ph0), b = dir(th1, ph0), c = dir(th1, ph1),
                              d = dir(th0, ph1);
        const V va = vtx(p.r0 * a, a), vb = vtx(p.r0 * b, b), vc = vtx(p.r0 * c, c),
                vd = vtx(p.r0 * d, d);
        if (i + 1 < kStacks) tri(va, vb, vc);
        if (i > 0) tri(va, vc, vd);
      }
    return;
  }
  const double L = p.length, slope = L != 0.0 ? (p.r0 - p.r1) / L : 0.0;
  const Eigen::Vector3d down(0, 0, -1), up(0, 0, 1);
  const V bottom = vtx(Eigen::Vector3d::Zero(), down), top = vtx(Eigen::Vector3d(0, 0, L), up);
  for (int j = 0; j < kSlices; ++j) {
    const double ph0 = 2 * kPi * j / kSlices, ph1 = 2 * kPi * (j + 1) / kSlices;
    const Eigen::Vector3d e0(std::cos(ph0), std::sin(ph0), 0), e1(std::cos(ph1), std::sin(ph1), 0);
    const Eigen::Vector3d n0 = e0 + slope * up, n1 = e1 + slope * up;  // normals of the cone
    const V a = vtx(p.r0 * e0, n0), b = vtx(p.r0 * e1, n1), c = vtx(p.r1 * e1 + L * up, n1),
            d = vtx(p.r1 * e0 + L * up, n0);
    tri(a, b, c);
    tri(a, c, d);
    tri(bottom, vtx(p.r0 * e1, down), vtx(p.r0 * e0, down));
    tri(top, vtx(p.r1 * e0 + L * up, up), vtx(p.r1 * e1 + L * up, up));
  }
}

/// Replaces the triangles of `set` by the parts' (hidden when there are none).
void setParts(mrpt::opengl::CSetOfTriangles& set, const std::vector<Part>& parts,
              const Shading& sh) {
  std::vector<mrpt::opengl::TTriangle> tris;
  tris.reserve(parts.size() * 400);
  for (const Part& p : parts) appendPart(p, sh, tris);
  set.clearTriangles();
  set.insertTriangles(tris.begin(), tris.end());
  set.setVisibility(!tris.empty());
}

/// One page of the texture atlas: the textures of several quads side by side, each with a
/// one-texel border replicated from its edge (linear filtering never mixes in a neighbour).
struct AtlasPage {
  struct Tile {
    const TexturedQuad* quad;
    int x, y, w, h;  ///< the texture's texels in the page (border excluded)
  };
  cv::Mat image;  ///< CV_8UC1
  std::vector<Tile> tiles;
};

constexpr int kAtlasPageSize = 2048;  ///< texels; well under GL_MAX_TEXTURE_SIZE of llvmpipe

/// Shelf packing, tallest first, into pages of at most kAtlasPageSize^2 texels; a texture larger
/// than a page is resized to fit. The last page is cropped to the rows it uses.
std::vector<AtlasPage> packAtlas(const std::vector<const TexturedQuad*>& quads) {
  std::vector<size_t> order(quads.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return quads[a]->texture.rows > quads[b]->texture.rows;
  });
  std::vector<AtlasPage> pages;
  int x = 0, y = 0, shelf = 0;
  const int S = kAtlasPageSize;
  for (size_t i : order) {
    cv::Mat tex = quads[i]->texture;
    if (tex.type() != CV_8UC1) cv::cvtColor(tex, tex, cv::COLOR_BGR2GRAY);
    if (tex.cols + 2 > S || tex.rows + 2 > S) {
      const double k =
          std::min(static_cast<double>(S - 2) / tex.cols, static_cast<double>(S - 2) / tex.rows);
      cv::Mat small;
      cv::resize(tex, small,
                 cv::Size(std::max(1, static_cast<int>(tex.cols * k)),
                          std::max(1, static_cast<int>(tex.rows * k))),
                 0, 0, cv::INTER_AREA);
      tex = small;
    }
    const int w = tex.cols + 2, h = tex.rows + 2;
    if (x + w > S) {  // next shelf
      x = 0;
      y += shelf;
      shelf = 0;
    }
    if (pages.empty() || y + h > S) {  // next page
      pages.emplace_back();
      pages.back().image = cv::Mat(S, S, CV_8UC1, cv::Scalar(0));
      x = y = shelf = 0;
    }
    AtlasPage& p = pages.back();
    cv::Mat padded;
    cv::copyMakeBorder(tex, padded, 1, 1, 1, 1, cv::BORDER_REPLICATE);
    padded.copyTo(p.image(cv::Rect(x, y, w, h)));
    p.tiles.push_back(AtlasPage::Tile{quads[i], x + 1, y + 1, tex.cols, tex.rows});
    x += w;
    shelf = std::max(shelf, h);
  }
  if (!pages.empty()) {
    AtlasPage& last = pages.back();
    const int used = std::max(1, y + shelf);
    last.image = last.image.rowRange(0, used).clone();
  }
  return pages;
}

/// The GL calls the renderer makes itself, from the libraries MRPT has loaded (this
/// library links MRPT's opengl module only).
void* glEntry(const char* name) {
  void* f = dlsym(RTLD_DEFAULT, name);
  if (!f) throw std::runtime_error(std::string("render: no GL entry point ") + name);
  return f;
}

/// MRPT's viewport enables blending (source alpha) for every draw. Every fragment here is opaque
/// (alpha exactly 1: RGB textures, colours with alpha 255), for which blending returns the source
/// colour unchanged, yet Mesa's software rasteriser reads and blends the destination for each
/// fragment. These sets switch it off before drawing (MRPT enables it again at the next render).
void disableBlending() {
  static const auto gl_disable = reinterpret_cast<void (*)(unsigned)>(glEntry("glDisable"));
  gl_disable(0x0BE2);  // GL_BLEND
}
class OpaqueTexturedTriangles : public mrpt::opengl::CSetOfTexturedTriangles {
 public:
  void render(const RenderContext& rc) const override {
    disableBlending();
    CSetOfTexturedTriangles::render(rc);
  }
};
class OpaqueTriangles : public mrpt::opengl::CSetOfTriangles {
 public:
  void render(const RenderContext& rc) const override {
    disableBlending();
    CSetOfTriangles::render(rc);
  }
};

/// A framebuffer of one 8-bit channel (and MRPT's depth format) that the viewport renders into
/// directly: every pixel of an opaque scene without panes is grey (r = g = b), so the red
/// channel is the image; a quarter of the colour bytes to clear, write and read back, and no
/// BGR-to-grey conversion.
struct GreyTarget {
  void (*genFramebuffers)(int, unsigned*);
  void (*bindFramebuffer)(unsigned, unsigned);
  void (*genRenderbuffers)(int, unsigned*);
  void (*bindRenderbuffer)(unsigned, unsigned);
  void (*renderbufferStorage)(unsigned, unsigned, int, int);
  void (*framebufferRenderbuffer)(unsigned, unsigned, unsigned, unsigned);
  unsigned (*checkFramebufferStatus)(unsigned);
  void (*getIntegerv)(unsigned, int*);
  void (*viewport)(int, int, int, int);
  void (*pixelStorei)(unsigned, int);
  void (*readPixels)(int, int, int, int, unsigned, unsigned, void*);
  void (*deleteFramebuffers)(int, const unsigned*) = nullptr;
  void (*deleteRenderbuffers)(int, const unsigned*) = nullptr;
  unsigned fb = 0, color = 0, depth = 0;
  int w = 0, h = 0;
  GreyTarget() = default;
  GreyTarget(const GreyTarget&) = delete;
  GreyTarget& operator=(const GreyTarget&) = delete;
  /// Before the CFBORender (whose context is current) goes.
  ~GreyTarget() {
    if (deleteFramebuffers && fb) deleteFramebuffers(1, &fb);
    const unsigned rb[2] = {color, depth};
    if (deleteRenderbuffers && color) deleteRenderbuffers(2, rb);
  }
  static constexpr unsigned kFramebuffer = 0x8D40, kRenderbuffer = 0x8D41, kR8 = 0x8229,
                            kDepth24Stencil8 = 0x88F0, kColor0 = 0x8CE0,
                            kDepthStencilAttachment = 0x821A, kComplete = 0x8CD5,
                            kFramebufferBinding = 0x8CA6, kRed = 0x1903, kUnsignedByte = 0x1401,
                            kPackAlignment = 0x0D05;
  template <class F>
  static void load(F& f, const char* name) {
    f = reinterpret_cast<F>(glEntry(name));
  }
  /// In the current context; false when the framebuffer is incomplete.
  bool create(int width, int height) {
    load(genFramebuffers, "glGenFramebuffers");
    load(bindFramebuffer, "glBindFramebuffer");
    load(genRenderbuffers, "glGenRenderbuffers");
    load(bindRenderbuffer, "glBindRenderbuffer");
    load(renderbufferStorage, "glRenderbufferStorage");
    load(framebufferRenderbuffer, "glFramebufferRenderbuffer");
    load(checkFramebufferStatus, "glCheckFramebufferStatus");
    load(getIntegerv, "glGetIntegerv");
    load(viewport, "glViewport");
    load(pixelStorei, "glPixelStorei");
    load(readPixels, "glReadPixels");
    load(deleteFramebuffers, "glDeleteFramebuffers");
    load(deleteRenderbuffers, "glDeleteRenderbuffers");
    w = width;
    h = height;
    int old = 0;
    getIntegerv(kFramebufferBinding, &old);
    genFramebuffers(1, &fb);
    bindFramebuffer(kFramebuffer, fb);
    genRenderbuffers(1, &color);
    bindRenderbuffer(kRenderbuffer, color);
    renderbufferStorage(kRenderbuffer, kR8, w, h);
    framebufferRenderbuffer(kFramebuffer, kColor0, kRenderbuffer, color);
    genRenderbuffers(1, &depth);
    bindRenderbuffer(kRenderbuffer, depth);
    renderbufferStorage(kRenderbuffer, kDepth24Stencil8, w, h);
    framebufferRenderbuffer(kFramebuffer, kDepthStencilAttachment, kRenderbuffer, depth);
    const bool ok = checkFramebufferStatus(kFramebuffer) == kComplete;
    bindFramebuffer(kFramebuffer, static_cast<unsigned>(old));
    return ok;
  }
  /// Renders the scene's viewport into the framebuffer and reads it into `out` (CV_8UC1, row 0
  /// the bottom row, as GL reads).
  void render(const mrpt::opengl::COpenGLScene& scene, const mrpt::opengl::CCamera& cam,
              cv::Mat& out) {
    int old = 0;
    getIntegerv(kFramebufferBinding, &old);
    bindFramebuffer(kFramebuffer, fb);
    viewport(0, 0, w, h);
    for (const auto& vp : scene.viewports()) vp->render(w, h, 0, 0, &cam);
    out.create(h, w, CV_8UC1);
    pixelStorei(kPackAlignment, 1);
    readPixels(0, 0, w, h, kRed, kUnsignedByte, out.data);
    bindFramebuffer(kFramebuffer, static_cast<unsigned>(old));
  }
};

mrpt::opengl::CSetOfTriangles::Ptr makeTriangles(const RenderOptions& opt) {
  if (opt.opaque_no_blend) return std::make_shared<OpaqueTriangles>();
  return mrpt::opengl::CSetOfTriangles::Create();
}

}  // namespace

void RenderOptions::validate() const {
  if (width < 16 || width > 8192)
    throw std::invalid_argument("render: width must be in [16, 8192]");
  if (height < 16 || height > 8192)
    throw std::invalid_argument("render: height must be in [16, 8192]");
  if (!(clip_near > 0.0) || !(clip_far > clip_near))
    throw std::invalid_argument("render: need 0 < clip_near < clip_far");
  if (supersample < 1 || supersample > 4)
    throw std::invalid_argument("render: supersample must be in [1, 4] samples per pixel axis");
  if (width * supersample > 8192 || height * supersample > 8192)
    throw std::invalid_argument("render: width and height times supersample must be <= 8192");
}

CameraInfo scaleCameraInfo(const CameraInfo& in, int width, int height) {
  CameraInfo out = in;
  if (width == in.width && height == in.height) return out;
  const double sx = static_cast<double>(width) / in.width,
               sy = static_cast<double>(height) / in.height;
  out.width = width;
  out.height = height;
  // Pixel centres: u' + 0.5 = sx (u + 0.5).
  for (auto* M : {&out.K}) {
    (*M)(0, 0) *= sx;
    (*M)(0, 2) = sx * ((*M)(0, 2) + 0.5) - 0.5;
    (*M)(1, 1) *= sy;
    (*M)(1, 2) = sy * ((*M)(1, 2) + 0.5) - 0.5;
  }
  out.P(0, 0) *= sx;
  out.P(0, 2) = sx * (out.P(0, 2) + 0.5) - 0.5;
  out.P(0, 3) *= sx;
  out.P(1, 1) *= sy;
  out.P(1, 2) = sy * (out.P(1, 2) + 0.5) - 0.5;
  out.P(1, 3) *= sy;
  return out;
}

struct Renderer::Impl {
  RenderOptions opt;
  mrpt::opengl::COpenGLScene scene;
  std::unique_ptr<mrpt::opengl::CFBORender> fbo;
  mrpt::opengl::CCamera camera;
  Shading shading;
  mrpt::opengl::CSetOfTriangles::Ptr dynamic;  ///< the people, replaced every frame
  mrpt::img::CImage rgb;
  mrpt::math::CMatrixFloat depth;
  cv::Mat gray_hi;   ///< grey render at the supersampled size
  int textures = 0;  ///< texture objects (atlas pages) in the scene
  std::vector<mrpt::opengl::CSetOfTexturedTriangles::Ptr> glass;  ///< see-through panes' pages
  mrpt::img::CImage rgb_behind;                                   ///< the pass without panes
  std::unique_ptr<GreyTarget> grey;  ///< RenderOptions::grey_target, when usable (after fbo:
                                     ///< destroyed first, in fbo's context)
  cv::Mat grey_flipped;              ///< its read-back (bottom row first)
};

Renderer::Renderer(const Scene& scene, const CameraInfo& camera, const RenderOptions& opt)
    : impl_(std::make_unique<Impl>()) {
  opt.validate();
  camera.validate();
  impl_->opt = opt;
  const int rw = opt.width * opt.supersample, rh = opt.height * opt.supersample;
  const CameraInfo cam = scaleCameraInfo(camera, rw, rh);
  auto vp = impl_->scene.getViewport();
  vp->setViewportClipDistances(static_cast<float>(opt.clip_near), static_cast<float>(opt.clip_far));
  const float bg = static_cast<float>(scene.background);
  vp->setCustomBackgroundColor(mrpt::img::TColorf(bg, bg, bg, 1.0f));
  auto& lp = vp->lightParameters();
  lp.direction = mrpt::math::TVector3Df(0.25f, 0.35f, -0.90f);
  lp.direction *= 1.0f / lp.direction.norm();
  lp.ambient = mrpt::img::TColorf(0.45f, 0.45f, 0.45f, 1.0f);
  lp.diffuse = mrpt::img::TColorf(0.6f, 0.6f, 0.6f, 1.0f);
  lp.specular = mrpt::img::TColorf(0.0f, 0.0f, 0.0f, 1.0f);
  impl_->shading.to_light =
      -Eigen::Vector3d(lp.direction.x, lp.direction.y, lp.direction.z).normalized();
  impl_->shading.ambient = lp.ambient.R;
  impl_->shading.diffuse = lp.diffuse.R;

  // Textured quads: packed into atlas pages (one texture and one draw call per page) instead of one
  // CTexturedPlane each: MRPT reserves one of the GL implementation's texture units per texture
  // for its lifetime (192 under Mesa's software renderer), and a large site has more quads.
  // See-through panes (issue 14) get pages of their own, drawn only in a second pass (render()).
  for (int glass = 0; glass < 2; ++glass) {
    std::vector<const TexturedQuad*> quads;
    for (const TexturedQuad& q : scene.quads)
      if (!q.texture.empty() && q.width > 0 && q.height > 0 && q.seeThrough() == (glass == 1))
        quads.push_back(&q);
    if (glass == 1 && quads.empty()) break;
    const std::vector<AtlasPage> atlas = packAtlas(quads);
    impl_->textures += static_cast<int>(atlas.size());
    for (const AtlasPage& page : atlas) {
      mrpt::opengl::CSetOfTexturedTriangles::Ptr tris;
      if (opt.opaque_no_blend)
        tris = std::make_shared<OpaqueTexturedTriangles>();
      else
        tris = mrpt::opengl::CSetOfTexturedTriangles::Create();
      tris->enableLight(false);  // lighting is baked into the textures
      tris->enableTextureLinearInterpolation(true);
      const double W = page.image.cols, H = page.image.rows;
      for (const AtlasPage::Tile& t : page.tiles) {
        const TexturedQuad& q = *t.quad;
        const Eigen::Vector3d u = q.u.normalized(), v = q.v.normalized();
        // Corner (a, b) of the quad and its texture coordinate: texture row 0 is b = height.
        auto vertex = [&](double fa, double fb) {
          const Eigen::Vector3d p = q.origin + fa * q.width * u + fb * q.height * v;
          mrpt::opengl::CSetOfTexturedTriangles::TVertex vx;
          vx.xyzrgba.pt = mrpt::math::TPoint3Df(
              static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
          vx.xyzrgba.r = vx.xyzrgba.g = vx.xyzrgba.b = vx.xyzrgba.a = 255;
          vx.uv = mrpt::math::TPoint2Df(static_cast<float>((t.x + fa * t.w) / W),
                                        static_cast<float>((t.y + (1.0 - fb) * t.h) / H));
          return vx;
        };
        const auto v00 = vertex(0, 0), v10 = vertex(1, 0), v11 = vertex(1, 1), v01 = vertex(0, 1);
        mrpt::opengl::TTriangle a, b;
        a.vertices[0] = v00;
        a.vertices[1] = v10;
        a.vertices[2] = v11;
        b.vertices[0] = v00;
        b.vertices[1] = v11;
        b.vertices[2] = v01;
        tris->insertTriangle(a);
        tris->insertTriangle(b);
      }
      cv::Mat bgr;
      if (glass == 0) {
        cv::cvtColor(page.image, bgr, cv::COLOR_GRAY2BGR);
      } else {
        // A pane's texel carries what the composite needs: the transmission T in the first
        // channel (round(255 T)), 255 minus that in the third (never equal to the first: 255 is
        // odd, so a pane's pixel is told from the grey ones, whose channels are equal), and
        // reflection x the lit pane in the second.
        cv::Mat t(page.image.size(), CV_8U, cv::Scalar(0)), g;
        page.image.convertTo(g, CV_8U, 1.0, 0.0);
        for (const AtlasPage::Tile& tile : page.tiles) {
          const cv::Rect rc(tile.x - 1, tile.y - 1, tile.w + 2, tile.h + 2);
          t(rc).setTo(cv::Scalar(std::round(255.0 * tile.quad->transmission)));
          cv::Mat gr = g(rc);
          gr.convertTo(gr, CV_8U, tile.quad->reflection, 0.0);
        }
        cv::Mat t_inv = cv::Scalar(255) - t;
        cv::merge(std::vector<cv::Mat>{t, g, t_inv}, bgr);
      }
      if (opt.cull_back_faces && scene.one_sided) tris->cullFaces(mrpt::opengl::TCullFace::BACK);
      tris->assignImage(mrpt::img::CImage(bgr, mrpt::img::DEEP_COPY));
      impl_->scene.insert(tris);
      if (glass == 1) impl_->glass.push_back(tris);
    }
  }
  // All boxes in one triangle set: one draw call instead of one per box. Their shading by the
  // directional light above is computed here per face (Lambert, the same formula as MRPT's
  // triangles-light shader) and drawn unlit: MRPT's lit-triangle vertex shader is GLSL ES with
  // mediump matrices, which Mesa's software renderer evaluates in 16-bit floats, so the depth of
  // lit triangles was quantised (2 cm at 2 m, 4 cm at 3 m, 10 cm at 5 m, 25 cm at 10 m): a box
  // 5 cm behind a wall face showed through it and a casing 2 cm proud of it vanished. The unlit
  // and textured shaders take the projection x model-view product from the CPU (float) and are
  // exact to the depth buffer.
  if (!scene.boxes.empty()) {
    auto tris = makeTriangles(opt);
    tris->enableLight(false);
    if (opt.cull_back_faces) tris->cullFaces(mrpt::opengl::TCullFace::BACK);
    const Shading& sh = impl_->shading;
    tris->reserve(scene.boxes.size() * 12);
    static const int kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const SolidBox& b : scene.boxes) {
      const Eigen::Vector3d h = 0.5 * b.size;
      Eigen::Vector3d c[8];
      for (int i = 0; i < 8; ++i)
        c[i] = b.pose * Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                        (i & 4) ? h.z() : -h.z());
      const Eigen::Vector3d centre = b.pose.translation();
      const double albedo = std::max(0.0, std::min(1.0, b.gray));
      for (const auto& f : kFaces) {
        // Outward normal of this face: from the box centre towards the face centre.
        const Eigen::Vector3d fn =
            ((c[f[0]] + c[f[1]] + c[f[2]] + c[f[3]]) / 4.0 - centre).normalized();
        const uint8_t g = sh.grey(albedo, fn);
        for (int k = 0; k < 2; ++k) {
          Eigen::Vector3d p0 = c[f[0]], p1 = c[f[k + 1]], p2 = c[f[k + 2]];
          const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
          if (n.dot((p0 + p1 + p2) / 3.0 - centre) < 0) std::swap(p1, p2);  // outward winding
          mrpt::opengl::TTriangle t(mrpt::math::TPoint3Df(p0.x(), p0.y(), p0.z()),
                                    mrpt::math::TPoint3Df(p1.x(), p1.y(), p1.z()),
                                    mrpt::math::TPoint3Df(p2.x(), p2.y(), p2.z()));
          for (auto& v : t.vertices) v.setColor(mrpt::img::TColor(g, g, g, 255));
          tris->insertTriangle(t);
        }
      }
    }
    impl_->scene.insert(tris);
  }
  // Static and dynamic parts (round pillars, people): CPU-shaded unlit triangles too, for their
  // depth (MRPT's CSphere and CCylinder use the lit shader).
  if (!scene.parts.empty()) {
    auto parts = makeTriangles(opt);
    parts->enableLight(false);
    if (opt.cull_back_faces) parts->cullFaces(mrpt::opengl::TCullFace::BACK);
    setParts(*parts, scene.parts, impl_->shading);
    impl_->scene.insert(parts);
  }
  impl_->dynamic = makeTriangles(opt);
  impl_->dynamic->enableLight(false);
  if (opt.cull_back_faces) impl_->dynamic->cullFaces(mrpt::opengl::TCullFace::BACK);
  impl_->dynamic->setVisibility(false);
  impl_->scene.insert(impl_->dynamic);

  mrpt::img::TCamera tc;
  tc.ncols = static_cast<uint32_t>(rw);
  tc.nrows = static_cast<uint32_t>(rh);
  tc.setIntrinsicParamsFromValues(cam.P(0, 0), cam.P(1, 1), cam.P(0, 2), cam.P(1, 2));
  impl_->camera.setProjectiveFromPinhole(tc);
  impl_->camera.set6DOFMode(true);
  mrpt::opengl::CFBORender::Parameters fp(static_cast<unsigned>(rw), static_cast<unsigned>(rh));
  impl_->fbo = std::make_unique<mrpt::opengl::CFBORender>(fp);
  if (opt.grey_target && opt.opaque_no_blend && impl_->glass.empty()) {
    auto g = std::make_unique<GreyTarget>();
    if (g->create(rw, rh)) impl_->grey = std::move(g);
  }
}

Renderer::~Renderer() = default;

int Renderer::width() const { return impl_->opt.width; }
int Renderer::height() const { return impl_->opt.height; }
int Renderer::textureCount() const { return impl_->textures; }

void Renderer::setDynamicParts(const std::vector<Part>& parts) {
  setParts(*impl_->dynamic, parts, impl_->shading);
}

cv::Mat Renderer::render(const Eigen::Isometry3d& map_T_optical, cv::Mat* depth) {
  Impl& I = *impl_;
  I.camera.setPose(toMrpt(map_T_optical));
  I.fbo->setCamera(I.scene, I.camera);
  if (!I.glass.empty()) {
    // Panes: a pass without them (what is behind), one with them; where a pane is the nearest
    // surface, the pixel is transmission x behind + reflection x the lit pane.
    for (auto& g : I.glass) g->setVisibility(false);
    I.fbo->render_RGB(I.scene, I.rgb_behind);
    for (auto& g : I.glass) g->setVisibility(true);
  }
  if (depth)
    I.fbo->render_RGBD(I.scene, I.rgb, I.depth);
  else if (!I.grey)
    I.fbo->render_RGB(I.scene, I.rgb);
  const int s = I.opt.supersample;
  if (I.grey && !depth) {
    // GL's rows run bottom-up. The s x s block means commute with flipping the rows (the
    // height is a multiple of s), so the small image is flipped.
    I.grey->render(I.scene, I.camera, I.grey_flipped);
    cv::Mat small;
    if (s == 1)
      small = I.grey_flipped;
    else
      cv::resize(I.grey_flipped, small, cv::Size(I.opt.width, I.opt.height), 0, 0, cv::INTER_AREA);
    cv::Mat gray;
    cv::flip(small, gray, 0);
    return gray;
  }
  const cv::Mat& m = I.rgb.asCvMatRef();
  if (m.channels() == 3)
    cv::cvtColor(m, I.gray_hi, cv::COLOR_BGR2GRAY);
  else
    m.copyTo(I.gray_hi);
  if (!I.glass.empty() && m.channels() == 3) {  // panes are coded in the colour channels
    cv::Mat behind;
    const cv::Mat& mb = I.rgb_behind.asCvMatRef();
    if (mb.channels() == 3)
      cv::cvtColor(mb, behind, cv::COLOR_BGR2GRAY);
    else
      mb.copyTo(behind);
    std::vector<cv::Mat> ch;
    cv::split(m, ch);
    const cv::Mat pane = ch[0] != ch[2];  // a pane's texel (grey pixels have equal channels)
    cv::Mat t, b, comp;
    ch[0].convertTo(t, CV_32F, 1.0 / 255.0);
    behind.convertTo(b, CV_32F);
    ch[1].convertTo(comp, CV_32F);
    comp += t.mul(b);
    comp.convertTo(comp, CV_8U);  // rounded, saturated
    comp.copyTo(I.gray_hi, pane);
  }
  cv::Mat gray;
  if (s == 1)
    gray = I.gray_hi.clone();
  else  // integer factor: the mean of each s x s block
    cv::resize(I.gray_hi, gray, cv::Size(I.opt.width, I.opt.height), 0, 0, cv::INTER_AREA);
  if (depth) {
    depth->create(I.opt.height, I.opt.width, CV_32F);
    const int o = s / 2;  // the sample at (or next to) the pixel centre
    for (int r = 0; r < depth->rows; ++r)
      for (int c = 0; c < depth->cols; ++c) depth->at<float>(r, c) = I.depth(r * s + o, c * s + o);
  }
  return gray;
}

}  // namespace sim
}  // namespace edgeloc
