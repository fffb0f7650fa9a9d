#include "edgeloc/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/yaml_strict.h"

namespace edgeloc {
namespace sim {

void Scenario::validate() const {
  if (!(camera_rate > 0.0) || camera_rate > 100.0)
    throw std::invalid_argument("camera_rate must be in (0, 100] Hz");
  if (!(odom_rate > 0.0) || odom_rate > 200.0)
    throw std::invalid_argument("odom_rate must be in (0, 200] Hz");
  motion.validate();
  odometry.validate();
  sensor.validate();
  calibration_error.validate();
  for (size_t i = 0; i < people.size(); ++i)
    people[i].validate("people[" + std::to_string(i) + "]");
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    const std::string k = "segments[" + std::to_string(i) + "]";
    if (s.kind == Segment::Kind::Wait && !(s.duration > 0.0))
      throw std::invalid_argument(k + ".wait must be > 0 s");
    if (s.speed < 0.0 || s.speed > 3.0)
      throw std::invalid_argument(k + ".speed must be in [0, 3] m/s");
  }
  if (segments.empty())
    throw std::invalid_argument("segments: a scenario needs at least one segment");
  if (kidnap.enabled && kidnap.time < 0.0) throw std::invalid_argument("kidnap.time must be >= 0");
}

bool CalibrationError::any() const {
  return baseline_rel != 0.0 || focal_rel != 0.0 || cx_px != 0.0 || cy_px != 0.0 ||
         head_roll != 0.0 || head_pitch != 0.0 || head_yaw != 0.0 || !head_offset.isZero();
}

void CalibrationError::validate() const {
  auto check = [](double v, double lim, const char* name) {
    if (!std::isfinite(v) || std::abs(v) > lim)
      throw std::invalid_argument(std::string("calibration_error.") + name + " must be within +-" +
                                  std::to_string(lim));
  };
  check(baseline_rel, 0.5, "baseline_rel");
  check(focal_rel, 0.5, "focal_rel");
  check(cx_px, 200.0, "cx_px");
  check(cy_px, 200.0, "cy_px");
  check(head_roll * 180.0 / kPi, 30.0, "head_roll_deg");
  check(head_pitch * 180.0 / kPi, 30.0, "head_pitch_deg");
  check(head_yaw * 180.0 / kPi, 30.0, "head_yaw_deg");
  check(head_offset.x(), 0.5, "head_x");
  check(head_offset.y(), 0.5, "head_y");
  check(head_offset.z(), 0.5, "head_z");
}

HeadGeometry CalibrationError::perturbHead(const HeadGeometry& head) const {
  HeadGeometry h = head;
  h.baseline *= 1.0 + baseline_rel;
  // Rotated about the left camera's own centre, angles about the tilt link's axes (x forward,
  // y left, z up): roll about the viewing direction, pitch up/down, yaw left/right.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(head_yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(head_pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(head_roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  h.tilt_to_left_optical.linear() = R * head.tilt_to_left_optical.linear();
  h.tilt_to_left_optical.translation() += head_offset;
  return h;
}

CameraInfo CalibrationError::perturbCamera(const CameraInfo& info) const {
  CameraInfo c = info;
  for (auto* M : {&c.K}) {
    (*M)(0, 0) *= 1.0 + focal_rel;
    (*M)(1, 1) *= 1.0 + focal_rel;
    (*M)(0, 2) += cx_px;
    (*M)(1, 2) += cy_px;
  }
  c.P(0, 0) *= 1.0 + focal_rel;
  c.P(1, 1) *= 1.0 + focal_rel;
  c.P(0, 3) *= 1.0 + focal_rel;
  c.P(0, 2) += cx_px;
  c.P(1, 2) += cy_px;
  return c;
}

void applyRealisticProfile(Scenario* sc) {
  const std::vector<LightEvent> lights = sc->sensor.light_events;
  sc->sensor = SensorOptions::realistic();
  sc->sensor.light_events = lights;
  if (!sc->calibration_error.any()) {
    sc->calibration_error.baseline_rel = 0.005;
    sc->calibration_error.head_yaw = 0.3 * kPi / 180;
  }
  OdometryErrorOptions& o = sc->odometry;
  if (o.wheel_radius_error == 0.0) o.wheel_radius_error = 0.001;
  if (o.bumps.empty())
    for (double t = 20.0; t < 3600.0; t += 40.0) o.bumps.push_back({t, 0.01, kPi / 180});
}

namespace {

class Reader {
 public:
  explicit Reader(std::string src) : src_(std::move(src)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(src_ + ": " + key + ": " + what);
  }
  void allowOnly(const YAML::Node& n, const std::string& key,
                 const std::set<std::string>& keys) const {
    if (!n.IsMap()) fail(key.empty() ? "<root>" : key, "must be a mapping");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!keys.count(k)) {
        std::string list;
        for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
        fail(key.empty() ? k : key + "." + k, "unknown key (expected one of: " + list + ")");
      }
    }
  }
  double num(const YAML::Node& n, const std::string& key) const {
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(key, "must be a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(key, "must be a number");
    }
  }
  void opt(const YAML::Node& parent, const std::string& pk, const char* k, double* out,
           double scale = 1.0) const {
    if (parent[k]) *out = scale * num(parent[k], join(pk, k));
  }
  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "must be true or false");
    }
  }
  std::string str(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a string");
    return n.as<std::string>();
  }
  Eigen::Vector2d point(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(key, "must be a point [x, y] in metres");
    return Eigen::Vector2d(num(n[0], key + "[0]"), num(n[1], key + "[1]"));
  }
  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

 private:
  std::string src_;
};

Scenario parse(const YAML::Node& root, const Reader& r) {
  Scenario sc;
  r.allowOnly(root, "",
              {"name",
               "description",
               "site",
               "seed",
               "start",
               "start_known",
               "ptu",
               "speed",
               "accel",
               "angular_speed_deg",
               "angular_accel_deg",
               "ptu_rate_deg",
               "camera_rate",
               "odom_rate",
               "segments",
               "people",
               "odometry",
               "sensor",
               "calibration_error",
               "kidnap",
               "include_unmapped"});
  if (root["name"]) sc.name = r.str(root["name"], "name");
  if (root["description"]) sc.description = r.str(root["description"], "description");
  if (root["site"]) sc.site = r.str(root["site"], "site");
  if (root["seed"]) {
    const double s = r.num(root["seed"], "seed");
    // Up to 2^53: every such integer is exact in a double and fits uint64_t (a larger one made
    // the cast undefined: the scenario fuzzer's seed 2e49).
    if (s < 0 || s != std::floor(s) || s > 9007199254740992.0)
      r.fail("seed", "must be an integer from 0 to 2^53 (9007199254740992)");
    sc.seed = static_cast<uint64_t>(s);
  }
  if (!root["start"]) r.fail("start", "missing (the true start pose {x, y, theta_deg})");
  {
    const YAML::Node s = root["start"];
    r.allowOnly(s, "start", {"x", "y", "theta_deg"});
    if (!s["x"] || !s["y"]) r.fail("start", "needs x and y [m]");
    sc.start.x = r.num(s["x"], "start.x");
    sc.start.y = r.num(s["y"], "start.y");
    if (s["theta_deg"])
      sc.start.theta = wrapAngle(deg2rad(r.num(s["theta_deg"], "start.theta_deg")));
  }
  if (root["start_known"]) sc.start_known = r.boolean(root["start_known"], "start_known");
  if (root["include_unmapped"])
    sc.include_unmapped = r.boolean(root["include_unmapped"], "include_unmapped");
  if (root["ptu"]) {
    r.allowOnly(root["ptu"], "ptu", {"pan_deg", "tilt_deg"});
    r.opt(root["ptu"], "ptu", "pan_deg", &sc.start_pan, kPi / 180);
    r.opt(root["ptu"], "ptu", "tilt_deg", &sc.start_tilt, kPi / 180);
  }
  r.opt(root, "", "speed", &sc.motion.speed);
  r.opt(root, "", "accel", &sc.motion.accel);
  r.opt(root, "", "angular_speed_deg", &sc.motion.angular_speed, kPi / 180);
  r.opt(root, "", "angular_accel_deg", &sc.motion.angular_accel, kPi / 180);
  r.opt(root, "", "ptu_rate_deg", &sc.motion.ptu_rate, kPi / 180);
  r.opt(root, "", "camera_rate", &sc.camera_rate);
  r.opt(root, "", "odom_rate", &sc.odom_rate);

  if (!root["segments"] || !root["segments"].IsSequence())
    r.fail("segments", "missing or not a list of {straight | turn_deg | goto | wait | ptu}");
  for (size_t i = 0; i < root["segments"].size(); ++i) {
    const YAML::Node n = root["segments"][i];
    const std::string k = "segments[" + std::to_string(i) + "]";
    r.allowOnly(n, k, {"straight", "turn_deg", "goto", "wait", "ptu", "speed"});
    Segment s;
    int kinds = 0;
    if (n["straight"]) {
      s.kind = Segment::Kind::Straight;
      s.distance = r.num(n["straight"], k + ".straight");
      ++kinds;
    }
    if (n["turn_deg"]) {
      s.kind = Segment::Kind::Turn;
      s.angle = deg2rad(r.num(n["turn_deg"], k + ".turn_deg"));
      ++kinds;
    }
    if (n["goto"]) {
      s.kind = Segment::Kind::Goto;
      s.target = r.point(n["goto"], k + ".goto");
      ++kinds;
    }
    if (n["wait"]) {
      s.kind = Segment::Kind::Wait;
      s.duration = r.num(n["wait"], k + ".wait");
      if (!(s.duration > 0.0)) r.fail(k + ".wait", "must be > 0 s");
      ++kinds;
    }
    if (n["ptu"]) {
      s.kind = Segment::Kind::Ptu;
      const YAML::Node p = n["ptu"];
      r.allowOnly(p, k + ".ptu", {"pan_deg", "tilt_deg", "wait"});
      if (!p["pan_deg"] && !p["tilt_deg"]) r.fail(k + ".ptu", "needs pan_deg and/or tilt_deg");
      // An omitted joint keeps its previous command.
      double pan = std::nan(""), tilt = std::nan("");
      r.opt(p, k + ".ptu", "pan_deg", &pan, kPi / 180);
      r.opt(p, k + ".ptu", "tilt_deg", &tilt, kPi / 180);
      double last_pan = sc.start_pan, last_tilt = sc.start_tilt;
      for (const Segment& q : sc.segments)
        if (q.kind == Segment::Kind::Ptu) {
          last_pan = q.pan;
          last_tilt = q.tilt;
        }
      s.pan = std::isnan(pan) ? last_pan : pan;
      s.tilt = std::isnan(tilt) ? last_tilt : tilt;
      if (p["wait"]) s.ptu_wait = r.boolean(p["wait"], k + ".ptu.wait");
      ++kinds;
    }
    if (kinds != 1)
      r.fail(k, "needs exactly one of straight, turn_deg, goto, wait, ptu (found " +
                    std::to_string(kinds) + ")");
    if (n["speed"]) {
      s.speed = r.num(n["speed"], k + ".speed");
      if (!(s.speed > 0.0)) r.fail(k + ".speed", "must be > 0 m/s");
    }
    sc.segments.push_back(s);
  }

  if (root["people"]) {
    if (!root["people"].IsSequence()) r.fail("people", "must be a list");
    for (size_t i = 0; i < root["people"].size(); ++i) {
      const YAML::Node n = root["people"][i];
      const std::string k = "people[" + std::to_string(i) + "]";
      r.allowOnly(n, k,
                  {"path", "speed", "start_time", "loop", "mode", "leave", "height", "shirt",
                   "trousers", "skin"});
      PersonSpec p;
      if (!n["path"] || !n["path"].IsSequence())
        r.fail(k + ".path", "missing or not a list of [x, y]");
      for (size_t j = 0; j < n["path"].size(); ++j)
        p.path.push_back(r.point(n["path"][j], k + ".path[" + std::to_string(j) + "]"));
      r.opt(n, k, "speed", &p.speed);
      r.opt(n, k, "start_time", &p.start_time);
      r.opt(n, k, "height", &p.height);
      r.opt(n, k, "shirt", &p.shirt);
      r.opt(n, k, "trousers", &p.trousers);
      r.opt(n, k, "skin", &p.skin);
      if (n["loop"]) p.loop = r.boolean(n["loop"], k + ".loop");
      if (n["mode"]) {
        try {
          p.mode = personModeFromString(r.str(n["mode"], k + ".mode"));
        } catch (const std::invalid_argument& e) {
          r.fail(k + ".mode", e.what());
        }
      }
      if (n["leave"]) p.leave = r.boolean(n["leave"], k + ".leave");
      try {
        p.validate(k);
      } catch (const std::invalid_argument& e) {
        r.fail(k, e.what());
      }
      sc.people.push_back(p);
    }
  }

  if (root["odometry"]) {
    const YAML::Node n = root["odometry"];
    const std::string k = "odometry";
    r.allowOnly(n, k,
                {"scale_error", "turn_scale_error", "heading_bias", "trans_noise", "rot_noise",
                 "rot_noise_turn", "slip_rate", "slip_max", "slip_yaw_max_deg", "cov_xy_per_m",
                 "cov_yaw_per_m", "perfect", "wheel_radius_error", "track_width", "bumps"});
    if (n["perfect"] && r.boolean(n["perfect"], k + ".perfect"))
      sc.odometry = OdometryErrorOptions::perfect();
    OdometryErrorOptions& o = sc.odometry;
    r.opt(n, k, "scale_error", &o.scale_error);
    r.opt(n, k, "turn_scale_error", &o.turn_scale_error);
    r.opt(n, k, "heading_bias", &o.heading_bias);
    r.opt(n, k, "trans_noise", &o.trans_noise);
    r.opt(n, k, "rot_noise", &o.rot_noise);
    r.opt(n, k, "rot_noise_turn", &o.rot_noise_turn);
    r.opt(n, k, "slip_rate", &o.slip_rate);
    r.opt(n, k, "slip_max", &o.slip_max);
    r.opt(n, k, "slip_yaw_max_deg", &o.slip_yaw_max, kPi / 180);
    r.opt(n, k, "cov_xy_per_m", &o.cov_xy_per_m);
    r.opt(n, k, "cov_yaw_per_m", &o.cov_yaw_per_m);
    r.opt(n, k, "wheel_radius_error", &o.wheel_radius_error);
    r.opt(n, k, "track_width", &o.track_width);
    if (n["bumps"]) {
      if (!n["bumps"].IsSequence())
        r.fail(k + ".bumps", "must be a list of {time, forward, yaw_deg}");
      for (size_t i = 0; i < n["bumps"].size(); ++i) {
        const YAML::Node b = n["bumps"][i];
        const std::string bk = k + ".bumps[" + std::to_string(i) + "]";
        r.allowOnly(b, bk, {"time", "forward", "yaw_deg"});
        if (!b["time"]) r.fail(bk + ".time", "missing (when the bump happens [s])");
        OdometryBump bump;
        bump.time = r.num(b["time"], bk + ".time");
        r.opt(b, bk, "forward", &bump.forward);
        r.opt(b, bk, "yaw_deg", &bump.yaw, kPi / 180);
        o.bumps.push_back(bump);
      }
    }
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      r.fail(k, e.what());
    }
  }
  if (root["sensor"]) {
    const YAML::Node n = root["sensor"];
    const std::string k = "sensor";
    r.allowOnly(n, k,
                {"preset",
                 "noise_sigma",
                 "blur_sigma",
                 "exposure_jitter",
                 "exposure_min",
                 "exposure_max",
                 "gain",
                 "apply_distortion",
                 "electrons_per_dn",
                 "read_noise_e",
                 "auto_exposure",
                 "ae_target",
                 "ae_rate",
                 "exposure_ref",
                 "exposure_time",
                 "exposure_time_min",
                 "exposure_time_max",
                 "gain_max",
                 "motion_blur",
                 "vignetting",
                 "right_gain_offset",
                 "sync_jitter",
                 "drop_rate",
                 "light_events"});
    if (n["preset"]) {
      const std::string preset = r.str(n["preset"], k + ".preset");
      if (preset == "realistic")
        sc.sensor = SensorOptions::realistic();
      else if (preset == "original")
        sc.sensor = SensorOptions();
      else
        r.fail(k + ".preset", "unknown preset '" + preset + "' (expected realistic or original)");
    }
    SensorOptions& o = sc.sensor;
    r.opt(n, k, "noise_sigma", &o.noise_sigma);
    r.opt(n, k, "blur_sigma", &o.blur_sigma);
    r.opt(n, k, "exposure_jitter", &o.exposure_jitter);
    r.opt(n, k, "exposure_min", &o.exposure_min);
    r.opt(n, k, "exposure_max", &o.exposure_max);
    r.opt(n, k, "gain", &o.gain);
    if (n["apply_distortion"])
      o.apply_distortion = r.boolean(n["apply_distortion"], k + ".apply_distortion");
    r.opt(n, k, "electrons_per_dn", &o.electrons_per_dn);
    r.opt(n, k, "read_noise_e", &o.read_noise_e);
    if (n["auto_exposure"]) o.auto_exposure = r.boolean(n["auto_exposure"], k + ".auto_exposure");
    r.opt(n, k, "ae_target", &o.ae_target);
    r.opt(n, k, "ae_rate", &o.ae_rate);
    r.opt(n, k, "exposure_ref", &o.exposure_ref);
    r.opt(n, k, "exposure_time", &o.exposure_time);
    r.opt(n, k, "exposure_time_min", &o.exposure_time_min);
    r.opt(n, k, "exposure_time_max", &o.exposure_time_max);
    r.opt(n, k, "gain_max", &o.gain_max);
    if (n["motion_blur"]) o.motion_blur = r.boolean(n["motion_blur"], k + ".motion_blur");
    r.opt(n, k, "vignetting", &o.vignetting);
    r.opt(n, k, "right_gain_offset", &o.right_gain_offset);
    r.opt(n, k, "sync_jitter", &o.sync_jitter);
    r.opt(n, k, "drop_rate", &o.drop_rate);
    if (n["light_events"]) {
      if (!n["light_events"].IsSequence())
        r.fail(k + ".light_events", "must be a list of {time, factor}");
      o.light_events.clear();
      for (size_t i = 0; i < n["light_events"].size(); ++i) {
        const YAML::Node e = n["light_events"][i];
        const std::string ek = k + ".light_events[" + std::to_string(i) + "]";
        r.allowOnly(e, ek, {"time", "factor"});
        if (!e["time"] || !e["factor"]) r.fail(ek, "needs time [s] and factor");
        o.light_events.push_back(
            LightEvent{r.num(e["time"], ek + ".time"), r.num(e["factor"], ek + ".factor")});
      }
    }
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      r.fail(k, e.what());
    }
  }
  if (root["calibration_error"]) {
    const YAML::Node n = root["calibration_error"];
    const std::string k = "calibration_error";
    r.allowOnly(n, k,
                {"baseline_rel", "focal_rel", "cx_px", "cy_px", "head_roll_deg", "head_pitch_deg",
                 "head_yaw_deg", "head_x", "head_y", "head_z"});
    CalibrationError& c = sc.calibration_error;
    r.opt(n, k, "baseline_rel", &c.baseline_rel);
    r.opt(n, k, "focal_rel", &c.focal_rel);
    r.opt(n, k, "cx_px", &c.cx_px);
    r.opt(n, k, "cy_px", &c.cy_px);
    r.opt(n, k, "head_roll_deg", &c.head_roll, kPi / 180);
    r.opt(n, k, "head_pitch_deg", &c.head_pitch, kPi / 180);
    r.opt(n, k, "head_yaw_deg", &c.head_yaw, kPi / 180);
    r.opt(n, k, "head_x", &c.head_offset.x());
    r.opt(n, k, "head_y", &c.head_offset.y());
    r.opt(n, k, "head_z", &c.head_offset.z());
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      r.fail(k, e.what());
    }
  }
  if (root["kidnap"]) {
    const YAML::Node n = root["kidnap"];
    r.allowOnly(n, "kidnap", {"time", "dx", "dy", "dtheta_deg"});
    if (!n["time"]) r.fail("kidnap.time", "missing (when the robot is carried [s])");
    sc.kidnap.enabled = true;
    sc.kidnap.time = r.num(n["time"], "kidnap.time");
    r.opt(n, "kidnap", "dx", &sc.kidnap.displacement.x);
    r.opt(n, "kidnap", "dy", &sc.kidnap.displacement.y);
    r.opt(n, "kidnap", "dtheta_deg", &sc.kidnap.displacement.theta, kPi / 180);
  }
  try {
    sc.validate();
  } catch (const std::invalid_argument& e) {
    r.fail("scenario", e.what());
  }
  return sc;
}

}  // namespace

Scenario parseScenarioYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source + ": not valid YAML: " + e.what());
  }
  rejectDuplicateKeys(root, source);
  try {
    Scenario sc = parse(root, Reader(source));
    // The path itself (segment times, the kidnap within the run), checked here so that the
    // refusal names the file (found by scenario_fuzzer: "kidnap: time must lie within the run").
    try {
      const PathFollower path(sc.start, sc.start_pan, sc.start_tilt, sc.segments, sc.motion,
                              sc.kidnap);
      (void)path;
    } catch (const std::exception& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
    return sc;
  } catch (const YAML::Exception& e) {
    // A value of the wrong shape that a check above missed (found by scenario_fuzzer).
    throw std::runtime_error(source + ": " + e.what());
  }
}

Scenario loadScenarioYaml(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot read scenario file (check the path)");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseScenarioYaml(ss.str(), path);
}

}  // namespace sim
}  // namespace edgeloc
