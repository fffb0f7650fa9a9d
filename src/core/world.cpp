// World description loader and validation (maps/<site>/world.yaml).
#include "edgeloc/core/world.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {

namespace {

const std::vector<std::pair<std::string, Eigen::Vector3d>>& texturePalette() {
  static const std::vector<std::pair<std::string, Eigen::Vector3d>> p = {
      {"plaster", {0.86, 0.85, 0.80}},  {"paint", {0.80, 0.82, 0.78}},
      {"wood", {0.62, 0.45, 0.28}},     {"dark_wood", {0.36, 0.24, 0.15}},
      {"concrete", {0.60, 0.60, 0.58}}, {"tiles", {0.75, 0.74, 0.70}},
      {"carpet", {0.35, 0.36, 0.42}},   {"metal", {0.55, 0.57, 0.60}},
      {"glass", {0.70, 0.80, 0.85}},    {"cork", {0.72, 0.56, 0.38}},
      {"brick", {0.62, 0.32, 0.24}},    {"laminate", {0.78, 0.70, 0.58}},
      {"marble", {0.88, 0.87, 0.85}},   {"fabric", {0.30, 0.38, 0.55}},
      {"paper", {0.95, 0.95, 0.92}},
  };
  return p;
}

// Reads one YAML mapping with key tracking: every key read is remembered, and finish() refuses
// keys that were not read (typos). All errors name the file and the full key path.
class Reader {
 public:
  Reader(const YAML::Node& node, std::string path, const std::string* file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node_.IsMap()) fail(path_.empty() ? "the document" : path_, "must be a mapping");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(*file_ + ": " + key + ": " + what);
  }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  YAML::Node at(const std::string& k) const {
    const YAML::Node& c = node_;
    return c[k];
  }
  bool has(const std::string& k) {
    seen_.insert(k);
    const YAML::Node n = at(k);
    return n.IsDefined() && !n.IsNull();
  }
  YAML::Node get(const std::string& k) {
    if (!has(k)) fail(key(k), "missing (required)");
    return at(k);
  }

  double number(const std::string& k, const YAML::Node& n) const {
    if (!n.IsScalar()) fail(k, "must be a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(k, "must be a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(k, "must be a finite number, got '" + n.Scalar() + "'");
    return v;
  }
  double num(const std::string& k) { return number(key(k), get(k)); }
  double num(const std::string& k, double def) { return has(k) ? num(k) : def; }
  double positive(const std::string& k, double def, bool allow_zero = false) {
    const double v = num(k, def);
    if (v < 0.0 || (!allow_zero && v == 0.0))
      fail(key(k), "must be " + std::string(allow_zero ? ">= 0" : "> 0") + ", got " + fmt(v));
    return v;
  }
  double positiveReq(const std::string& k) {
    const double v = num(k);
    if (v <= 0.0) fail(key(k), "must be > 0, got " + fmt(v));
    return v;
  }
  Eigen::Vector2d vec2(const std::string& k) {
    const YAML::Node n = get(k);
    if (!n.IsSequence() || n.size() != 2) fail(key(k), "must be a list [x, y] of two numbers");
    return Eigen::Vector2d(number(key(k) + "[0]", n[0]), number(key(k) + "[1]", n[1]));
  }
  Eigen::Vector2d vec2(const std::string& k, const Eigen::Vector2d& def) {
    return has(k) ? vec2(k) : def;
  }
  std::string str(const std::string& k) {
    const YAML::Node n = get(k);
    if (!n.IsScalar()) fail(key(k), "must be a string");
    return n.Scalar();
  }
  std::string str(const std::string& k, const std::string& def) { return has(k) ? str(k) : def; }
  bool boolean(const std::string& k, bool def) {
    if (!has(k)) return def;
    const YAML::Node n = at(k);
    try {
      if (n.IsScalar()) return n.as<bool>();
    } catch (const YAML::Exception&) {
    }
    fail(key(k), "must be true or false, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }

  Eigen::Vector3d color(const std::string& k, const YAML::Node& n) const {
    if (!n.IsSequence() || n.size() != 3) fail(k, "must be a colour [r, g, b] in [0, 1]");
    Eigen::Vector3d c;
    for (int i = 0; i < 3; ++i) {
      const std::string ki = k + "[" + std::to_string(i) + "]";
      c[i] = number(ki, n[i]);
      if (c[i] < 0.0 || c[i] > 1.0)
        fail(ki, "colour component must be in [0, 1], got " + fmt(c[i]));
    }
    return c;
  }
  std::string textureName(const std::string& k, const YAML::Node& n) const {
    if (!n.IsScalar()) fail(k, "must be a texture name");
    const std::string name = n.Scalar();
    for (const auto& t : texturePalette())
      if (t.first == name) return name;
    std::string known;
    for (const auto& t : texturePalette()) known += (known.empty() ? "" : ", ") + t.first;
    fail(k, "unknown texture '" + name + "' (known: " + known + ")");
  }

  /// A surface: a texture name, a colour [r, g, b], or {texture: name, color: [r, g, b]}.
  Surface surface(const std::string& k, const Surface& def) {
    if (!has(k)) return def;
    const YAML::Node n = at(k);
    const std::string kk = key(k);
    Surface s;
    if (n.IsScalar()) {
      s.texture = textureName(kk, n);
      s.rgb = textureBaseColor(s.texture);
    } else if (n.IsSequence()) {
      s.rgb = color(kk, n);
    } else {
      Reader r(n, kk, file_);
      if (r.has("texture")) {
        s.texture = textureName(r.key("texture"), r.at("texture"));
        s.rgb = textureBaseColor(s.texture);
      }
      if (r.has("color")) s.rgb = color(r.key("color"), r.at("color"));
      if (!r.has("texture") && !r.has("color")) r.fail(kk, "needs 'texture' or 'color'");
      r.finish();
    }
    return s;
  }

  /// A list under k (absent = empty); returns the nodes and their key paths.
  std::vector<std::pair<YAML::Node, std::string>> list(const std::string& k, bool required) {
    std::vector<std::pair<YAML::Node, std::string>> out;
    if (!has(k)) {
      if (required) fail(key(k), "missing (required)");
      return out;
    }
    const YAML::Node n = at(k);
    if (!n.IsSequence()) fail(key(k), "must be a list");
    for (std::size_t i = 0; i < n.size(); ++i)
      out.emplace_back(n[i], key(k) + "[" + std::to_string(i) + "]");
    return out;
  }

  void finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!seen_.count(k)) fail(key(k), "unknown key (check the spelling; see maps/README.md)");
    }
  }

  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* file_;
  std::set<std::string> seen_;
};

BoxKind parseKind(Reader& r, const std::string& k, bool mapped) {
  static const std::map<std::string, BoxKind> kinds = {
      {"pillar", BoxKind::kPillar},       {"shelf", BoxKind::kShelf},
      {"cabinet", BoxKind::kCabinet},     {"notice_board", BoxKind::kNoticeBoard},
      {"bookshelf", BoxKind::kBookshelf}, {"chair", BoxKind::kChair},
      {"table", BoxKind::kTable},         {"box", BoxKind::kBox}};
  const std::string s = r.str(k);
  const auto it = kinds.find(s);
  if (it == kinds.end())
    r.fail(r.key(k), "unknown kind '" + s +
                         "' (known: pillar, shelf, cabinet, notice_board, bookshelf, chair, "
                         "table, box)");
  (void)mapped;
  return it->second;
}

Box parseBox(const YAML::Node& n, const std::string& path, const std::string* file, bool mapped) {
  Reader r(n, path, file);
  Box b;
  b.kind = parseKind(r, "kind", mapped);
  b.center = r.vec2("center");
  b.size = r.vec2("size");
  if (b.size.x() <= 0.0)
    r.fail(r.key("size") + "[0]", "must be > 0, got " + Reader::fmt(b.size.x()));
  if (b.size.y() <= 0.0)
    r.fail(r.key("size") + "[1]", "must be > 0, got " + Reader::fmt(b.size.y()));
  if (r.has("yaw") && r.has("yaw_deg")) r.fail(r.key("yaw_deg"), "give either yaw or yaw_deg");
  b.yaw = r.has("yaw_deg") ? deg2rad(r.num("yaw_deg")) : r.num("yaw", 0.0);
  b.z = r.positive("z", 0.0, true);
  b.height = r.positiveReq("height");
  Surface def;
  def.texture = b.kind == BoxKind::kPillar        ? "concrete"
                : b.kind == BoxKind::kNoticeBoard ? "cork"
                : b.kind == BoxKind::kCabinet     ? "metal"
                                                  : "wood";
  def.rgb = textureBaseColor(def.texture);
  b.surface = r.surface("surface", def);
  r.finish();
  return b;
}

WallSide parseSide(Reader& r, const std::string& k) {
  const std::string s = r.str(k, "both");
  if (s == "both") return WallSide::kBoth;
  if (s == "left") return WallSide::kLeft;
  if (s == "right") return WallSide::kRight;
  if (s == "none") return WallSide::kNone;
  r.fail(r.key(k), "must be one of both, left, right, none; got '" + s + "'");
}

}  // namespace

const std::vector<std::string>& knownTextureNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& t : texturePalette()) n.push_back(t.first);
    return n;
  }();
  return names;
}

Eigen::Vector3d textureBaseColor(const std::string& name) {
  for (const auto& t : texturePalette())
    if (t.first == name) return t.second;
  throw std::invalid_argument("textureBaseColor: unknown texture '" + name + "'");
}

const char* toString(BoxKind k) {
  switch (k) {
    case BoxKind::kPillar:
      return "pillar";
    case BoxKind::kShelf:
      return "shelf";
    case BoxKind::kCabinet:
      return "cabinet";
    case BoxKind::kNoticeBoard:
      return "notice_board";
    case BoxKind::kBookshelf:
      return "bookshelf";
    case BoxKind::kChair:
      return "chair";
    case BoxKind::kTable:
      return "table";
    case BoxKind::kBox:
      return "box";
  }
  return "box";
}

std::vector<Eigen::Vector2d> Box::corners() const {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  const Eigen::Vector2d h = size / 2.0;
  return {center + R * Eigen::Vector2d(-h.x(), -h.y()), center + R * Eigen::Vector2d(h.x(), -h.y()),
          center + R * Eigen::Vector2d(h.x(), h.y()), center + R * Eigen::Vector2d(-h.x(), h.y())};
}

Eigen::Vector4d World::bounds() const {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d b(inf, inf, -inf, -inf);
  auto add = [&b](const Eigen::Vector2d& p, double pad) {
    b[0] = std::min(b[0], p.x() - pad);
    b[1] = std::min(b[1], p.y() - pad);
    b[2] = std::max(b[2], p.x() + pad);
    b[3] = std::max(b[3], p.y() + pad);
  };
  for (const Wall& w : walls) {
    add(w.from, w.thickness / 2.0);
    add(w.to, w.thickness / 2.0);
  }
  for (const auto* v : {&objects, &unmapped})
    for (const Box& o : *v)
      for (const auto& c : o.corners()) add(c, 0.0);
  if (!(b[0] <= b[2])) b.setZero();
  return b;
}

double World::ceilingHeightAt(const Eigen::Vector2d& p) const {
  for (auto it = ceiling_regions.rbegin(); it != ceiling_regions.rend(); ++it)
    if (it->contains(p)) return it->height;
  return ceiling.height;
}

double World::defaultWallHeight(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                double thickness) const {
  if (ceiling_regions.empty()) return ceiling.height;
  const Eigen::Vector2d d = to - from;
  const double L = d.norm();
  const Eigen::Vector2d n =
      L > 1e-9 ? Eigen::Vector2d(-d.y() / L, d.x() / L) : Eigen::Vector2d(0, 1);
  const int steps = std::max(1, static_cast<int>(std::ceil(L / 0.05)));
  double h = 0.0;
  for (int i = 0; i <= steps; ++i)
    for (double off : {-0.5 * thickness, 0.0, 0.5 * thickness})
      h = std::max(h, ceilingHeightAt(from + d * (static_cast<double>(i) / steps) + n * off));
  return h;
}

void World::validate() const {
  const std::string file = source_path.empty() ? "<world>" : source_path;
  auto fail = [&file](const std::string& key, const std::string& what) {
    throw std::runtime_error(file + ": " + key + ": " + what);
  };
  auto finite2 = [](const Eigen::Vector2d& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y());
  };
  if (walls.empty()) fail("walls", "a world needs at least one wall");
  if (!(ceiling.height > 0.0)) fail("ceiling.height", "must be > 0");
  if (!(floor.tile_size >= 0.0)) fail("floor.tile_size", "must be >= 0");
  if (!(floor.tile_size_y >= 0.0) || !std::isfinite(floor.tile_size_y))
    fail("floor.tile_size", "the second size must be >= 0");
  if (!std::isfinite(floor.angle)) fail("floor.angle", "must be finite");
  for (std::size_t i = 0; i < ceiling_regions.size(); ++i) {
    const CeilingRegion& c = ceiling_regions[i];
    const std::string ck = "ceiling.regions[" + std::to_string(i) + "]";
    if (!finite2(c.min) || !finite2(c.max) || !(c.max.x() > c.min.x()) || !(c.max.y() > c.min.y()))
      fail(ck, "needs finite min < max");
    if (!(c.height > 0.0) || !std::isfinite(c.height)) fail(ck + ".height", "must be > 0");
  }
  if (!(baseboard.height >= 0.0) || !(baseboard.depth >= 0.0))
    fail("baseboard", "height and depth must be >= 0");
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const Wall& w = walls[i];
    const std::string wk = "walls[" + std::to_string(i) + "]";
    if (!finite2(w.from)) fail(wk + ".from", "must be finite");
    if (!finite2(w.to)) fail(wk + ".to", "must be finite");
    const double L = w.length();
    if (!(L > 1e-3)) fail(wk + ".to", "the wall has zero length (from == to)");
    if (!(w.thickness > 0.0) || !std::isfinite(w.thickness))
      fail(wk + ".thickness", "must be > 0, got " + Reader::fmt(w.thickness));
    if (!(w.height > 0.0) || !std::isfinite(w.height))
      fail(wk + ".height", "must be > 0, got " + Reader::fmt(w.height));
    double prev_end = -std::numeric_limits<double>::infinity();
    std::size_t prev = 0;
    for (std::size_t j = 0; j < w.openings.size(); ++j) {
      const WallOpening& o = w.openings[j];
      const std::string ok = wk + ".openings[" + std::to_string(j) + "]";
      if (!std::isfinite(o.at)) fail(ok + ".at", "must be finite");
      if (!(o.width > 0.0)) fail(ok + ".width", "must be > 0, got " + Reader::fmt(o.width));
      if (!(o.height > 0.0)) fail(ok + ".height", "must be > 0, got " + Reader::fmt(o.height));
      if (o.height > w.height)
        fail(ok + ".height", "opening (" + Reader::fmt(o.height) + " m) is taller than the wall (" +
                                 Reader::fmt(w.height) + " m)");
      if (!(o.frame_width >= 0.0))
        fail(ok + ".frame_width", "must be >= 0, got " + Reader::fmt(o.frame_width));
      if (!(o.frame_depth >= 0.0))
        fail(ok + ".frame_depth", "must be >= 0, got " + Reader::fmt(o.frame_depth));
      if (o.frameStart() < -1e-9)
        fail(ok + ".at", "opening (with its frame) starts before the wall: at - frame_width = " +
                             Reader::fmt(o.frameStart()) + " m < 0");
      if (o.frameEnd() > L + 1e-9)
        fail(ok + ".width", "opening (with its frame) ends at " + Reader::fmt(o.frameEnd()) +
                                " m, past the wall's length " + Reader::fmt(L) + " m");
      if (o.door) {
        if (!(o.door_thickness > 0.0))
          fail(ok + ".door_thickness", "must be > 0, got " + Reader::fmt(o.door_thickness));
        if (!(o.door_recess >= 0.0))
          fail(ok + ".door_recess", "must be >= 0, got " + Reader::fmt(o.door_recess));
        if (w.visible == WallSide::kBoth && 2.0 * o.door_recess >= w.thickness)
          fail(ok + ".door_recess", "2 x door_recess (" + Reader::fmt(2.0 * o.door_recess) +
                                        " m) leaves no door panel in a wall of thickness " +
                                        Reader::fmt(w.thickness) + " m visible on both sides");
        if (w.visible != WallSide::kBoth && o.door_recess + o.door_thickness > w.thickness + 1e-9)
          fail(ok + ".door_recess",
               "door_recess + door_thickness (" + Reader::fmt(o.door_recess + o.door_thickness) +
                   " m) exceeds the wall thickness " + Reader::fmt(w.thickness) + " m");
      }
      if (o.frameStart() < prev_end - 1e-9)
        fail(ok + ".at", "overlaps openings[" + std::to_string(prev) +
                             "] (frames included; openings must be sorted by 'at')");
      prev_end = o.frameEnd();
      prev = j;
    }
  }
  auto checkBoxes = [&](const std::vector<Box>& v, const std::string& name) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Box& b = v[i];
      const std::string bk = name + "[" + std::to_string(i) + "]";
      if (!finite2(b.center)) fail(bk + ".center", "must be finite");
      if (!(b.size.x() > 0.0) || !(b.size.y() > 0.0) || !finite2(b.size))
        fail(bk + ".size", "must be > 0");
      if (!(b.height > 0.0) || !std::isfinite(b.height)) fail(bk + ".height", "must be > 0");
      if (!(b.z >= 0.0) || !std::isfinite(b.z)) fail(bk + ".z", "must be >= 0");
      if (!std::isfinite(b.yaw)) fail(bk + ".yaw", "must be finite");
    }
  };
  checkBoxes(objects, "objects");
  checkBoxes(unmapped, "unmapped");
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const std::string lk = "lights[" + std::to_string(i) + "]";
    if (!finite2(lights[i].from) || !finite2(lights[i].to)) fail(lk, "must be finite");
    if (!((lights[i].to - lights[i].from).norm() > 1e-3)) fail(lk + ".to", "zero length");
    if (!(lights[i].width > 0.0)) fail(lk + ".width", "must be > 0");
  }
}

namespace {
World parseWorldImpl(const std::string& text, const std::string& source_name,
                     double max_building_size);
}  // namespace

World parseWorldYaml(const std::string& text, const std::string& source_name,
                     double max_building_size) {
  try {
    return parseWorldImpl(text, source_name, max_building_size);
  } catch (const YAML::Exception& e) {
    // A value of the wrong shape that a check missed: still named after the file.
    throw std::runtime_error(source_name + ": " + e.what());
  }
}

namespace {
World parseWorldImpl(const std::string& text, const std::string& source_name,
                     double max_building_size) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source_name + ": not valid YAML (line " +
                             std::to_string(e.mark.line + 1) + ", column " +
                             std::to_string(e.mark.column + 1) + "): " + e.msg);
  }
  rejectDuplicateKeys(root, source_name);
  if (!root.IsDefined() || root.IsNull())
    throw std::runtime_error(source_name + ": the file is empty (expected a world description)");
  const std::string* file = &source_name;
  Reader r(root, "", file);
  World w;
  w.source_path = source_name;
  w.name = r.str("name");

  if (r.has("ceiling")) {
    Reader c(r.get("ceiling"), "ceiling", file);
    w.ceiling.height = c.positive("height", w.ceiling.height);
    Surface def;
    def.texture = "plaster";
    def.rgb = textureBaseColor("plaster");
    w.ceiling.surface = c.surface("surface", def);
    for (const auto& [node, path] : c.list("regions", false)) {
      Reader cr(node, path, file);
      CeilingRegion reg;
      reg.min = cr.vec2("min");
      reg.max = cr.vec2("max");
      if (!(reg.max.x() > reg.min.x()))
        cr.fail(cr.key("max") + "[0]", "must be > min[0] (" + Reader::fmt(reg.min.x()) + "), got " +
                                           Reader::fmt(reg.max.x()));
      if (!(reg.max.y() > reg.min.y()))
        cr.fail(cr.key("max") + "[1]", "must be > min[1] (" + Reader::fmt(reg.min.y()) + "), got " +
                                           Reader::fmt(reg.max.y()));
      reg.height = cr.positiveReq("height");
      cr.finish();
      w.ceiling_regions.push_back(reg);
    }
    c.finish();
  } else {
    w.ceiling.surface.texture = "plaster";
    w.ceiling.surface.rgb = textureBaseColor("plaster");
  }
  {
    Surface a, b;
    a.texture = "tiles";
    a.rgb = textureBaseColor("tiles");
    b.rgb = Eigen::Vector3d(0.45, 0.45, 0.43);
    w.floor.a = a;
    w.floor.b = b;
    if (r.has("floor")) {
      Reader f(r.get("floor"), "floor", file);
      if (f.has("tile_size") && f.at("tile_size").IsSequence()) {
        const Eigen::Vector2d ts = f.vec2("tile_size");
        for (int i = 0; i < 2; ++i)
          if (!(ts[i] > 0.0))
            f.fail(f.key("tile_size") + "[" + std::to_string(i) + "]",
                   "must be > 0, got " + Reader::fmt(ts[i]));
        w.floor.tile_size = ts.x();
        w.floor.tile_size_y = ts.y();
      } else {
        w.floor.tile_size = f.positive("tile_size", w.floor.tile_size, true);
      }
      if (f.has("angle") && f.has("angle_deg"))
        f.fail(f.key("angle_deg"), "give either angle or angle_deg");
      w.floor.angle = f.has("angle_deg") ? deg2rad(f.num("angle_deg")) : f.num("angle", 0.0);
      w.floor.origin = f.vec2("origin", w.floor.origin);
      w.floor.a = f.surface("a", a);
      w.floor.b = f.surface("b", b);
      f.finish();
    }
  }
  {
    Surface def;
    def.texture = "dark_wood";
    def.rgb = textureBaseColor("dark_wood");
    w.baseboard.surface = def;
    if (r.has("baseboard")) {
      Reader bb(r.get("baseboard"), "baseboard", file);
      w.baseboard.height = bb.positive("height", w.baseboard.height, true);
      w.baseboard.depth = bb.positive("depth", w.baseboard.depth, true);
      w.baseboard.surface = bb.surface("surface", def);
      bb.finish();
    }
  }

  if (r.has("materials")) {
    Reader m(r.get("materials"), "materials", file);
    if (m.has("brick")) {
      Reader b(m.get("brick"), m.key("brick"), file);
      BrickMaterial& bm = w.materials.brick;
      bm.brick_length = b.positive("length", bm.brick_length);
      bm.brick_height = b.positive("height", bm.brick_height);
      bm.joint = b.positive("joint", bm.joint);
      if (b.has("mortar")) bm.mortar = b.color(b.key("mortar"), b.at("mortar"));
      b.finish();
      w.materials.brick_enabled = true;
    }
    if (m.has("marble")) {
      Reader b(m.get("marble"), m.key("marble"), file);
      MarbleMaterial& mm = w.materials.marble;
      mm.vein_spacing = b.positive("vein_spacing", mm.vein_spacing);
      mm.vein_width = b.positive("vein_width", mm.vein_width);
      if (mm.vein_width * 2.0 > mm.vein_spacing)
        b.fail(b.key("vein_width"), "must be at most half of vein_spacing (" +
                                        Reader::fmt(mm.vein_spacing) + " m), got " +
                                        Reader::fmt(mm.vein_width));
      mm.vein_depth = b.positive("vein_depth", mm.vein_depth);
      if (mm.vein_depth > 1.0)
        b.fail(b.key("vein_depth"), "must be in (0, 1], got " + Reader::fmt(mm.vein_depth));
      mm.turbulence = b.positive("turbulence", mm.turbulence, true);
      b.finish();
      w.materials.marble_enabled = true;
    }
    m.finish();
  }

  Surface wall_def;
  wall_def.texture = "plaster";
  wall_def.rgb = textureBaseColor("plaster");
  for (const auto& [node, path] : r.list("walls", true)) {
    Reader wr(node, path, file);
    Wall wall;
    wall.from = wr.vec2("from");
    wall.to = wr.vec2("to");
    wall.thickness = wr.positive("thickness", wall.thickness);
    // Without ceiling regions the default is ceiling.height itself (bit for bit as before).
    wall.height =
        wr.positive("height", w.ceiling_regions.empty()
                                  ? w.ceiling.height
                                  : w.defaultWallHeight(wall.from, wall.to, wall.thickness));
    wall.visible = parseSide(wr, "visible");
    wall.baseboard = wr.boolean("baseboard", true);
    wall.surface = wr.surface("surface", wall_def);
    for (const auto& [on, opath] : wr.list("openings", false)) {
      Reader o(on, opath, file);
      WallOpening op;
      op.at = o.num("at");
      op.width = o.positiveReq("width");
      op.height = o.positive("height", std::min(op.height, wall.height));
      op.frame_width = o.positive("frame_width", op.frame_width, true);
      op.frame_depth = o.positive("frame_depth", op.frame_depth, true);
      const std::string door = o.str("door", "closed");
      if (door != "closed" && door != "open")
        o.fail(o.key("door"), "must be 'closed' or 'open', got '" + door + "'");
      op.door = door == "closed";
      op.door_thickness = o.positive("door_thickness", op.door_thickness);
      op.door_recess = o.positive("door_recess", op.door_recess, true);
      Surface fdef, ddef;
      fdef.texture = "dark_wood";
      fdef.rgb = textureBaseColor("dark_wood");
      ddef.texture = "wood";
      ddef.rgb = textureBaseColor("wood");
      op.frame_surface = o.surface("frame_surface", fdef);
      op.door_surface = o.surface("door_surface", ddef);
      if (o.has("glass")) {
        if (!op.door)
          o.fail(o.key("glass"), "needs a pane to be see-through: door must be 'closed'");
        Reader g(o.get("glass"), o.key("glass"), file);
        op.glass_transmission = g.positive("transmission", op.glass_transmission, true);
        if (op.glass_transmission > 1.0)
          g.fail(g.key("transmission"),
                 "must be in [0, 1], got " + Reader::fmt(op.glass_transmission));
        op.glass_reflection = g.positive("reflection", op.glass_reflection, true);
        if (op.glass_reflection > 1.0)
          g.fail(g.key("reflection"), "must be in [0, 1], got " + Reader::fmt(op.glass_reflection));
        g.finish();
        op.glass = true;
      }
      o.finish();
      wall.openings.push_back(op);
    }
    wr.finish();
    w.walls.push_back(wall);
  }
  for (const auto& [node, path] : r.list("objects", false))
    w.objects.push_back(parseBox(node, path, file, true));
  for (const auto& [node, path] : r.list("unmapped", false))
    w.unmapped.push_back(parseBox(node, path, file, false));
  for (const auto& [node, path] : r.list("lights", false)) {
    Reader lr(node, path, file);
    LightStrip l;
    l.from = lr.vec2("from");
    l.to = lr.vec2("to");
    l.width = lr.positive("width", l.width);
    l.intensity = lr.positive("intensity", l.intensity, true);
    if (l.intensity > 1.0) lr.fail(lr.key("intensity"), "must be in [0, 1]");
    lr.finish();
    w.lights.push_back(l);
  }
  r.finish();
  w.validate();
  // One stray coordinate (1e7 for 10.0) would make the derived map and every grid span it; the
  // union of the wall solids then loses walls to round-off (issue 13).
  std::vector<NamedPoint> pts;
  for (std::size_t i = 0; i < w.walls.size(); ++i) {
    pts.push_back({"walls[" + std::to_string(i) + "].from", w.walls[i].from});
    pts.push_back({"walls[" + std::to_string(i) + "].to", w.walls[i].to});
  }
  auto boxes = [&pts](const std::vector<Box>& v, const std::string& name) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string k = name + "[" + std::to_string(i) + "]";
      pts.push_back({k + ".center", v[i].center});
      for (const Eigen::Vector2d& c : v[i].corners()) pts.push_back({k + ".size", c});
    }
  };
  boxes(w.objects, "objects");
  boxes(w.unmapped, "unmapped");
  for (std::size_t i = 0; i < w.lights.size(); ++i) {
    pts.push_back({"lights[" + std::to_string(i) + "].from", w.lights[i].from});
    pts.push_back({"lights[" + std::to_string(i) + "].to", w.lights[i].to});
  }
  checkBuildingSize(pts, max_building_size, source_name, "a larger --max-building-size");
  return w;
}
}  // namespace

World loadWorldYaml(const std::string& path, double max_building_size) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path +
                             ": cannot open the world file (check the path; sites are in "
                             "maps/<site>/world.yaml)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseWorldYaml(ss.str(), path, max_building_size);
}

void GlobalMapOptions::validate() const {
  if (!(merge_distance >= 0.0) || !std::isfinite(merge_distance))
    throw std::invalid_argument("GlobalMapOptions.merge_distance must be >= 0");
  if (!(min_corner_angle > 0.0) || !(min_corner_angle < kPi))
    throw std::invalid_argument("GlobalMapOptions.min_corner_angle must be in (0, pi)");
}

void SurveyPerturbation::validate() const {
  if (!(noise_sigma >= 0.0) || !std::isfinite(noise_sigma))
    throw std::invalid_argument("SurveyPerturbation.noise_sigma must be >= 0 [m]");
  if (!(missing_fraction >= 0.0) || !(missing_fraction < 1.0))
    throw std::invalid_argument("SurveyPerturbation.missing_fraction must be in [0, 1)");
  if (!(extra_fraction >= 0.0) || !std::isfinite(extra_fraction))
    throw std::invalid_argument("SurveyPerturbation.extra_fraction must be >= 0");
}

}  // namespace edgeloc
