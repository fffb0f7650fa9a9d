#include "edgeloc/sim/simulator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace edgeloc {
namespace sim {

void SimulatorOptions::validate() const {
  render.validate();
  scene.validate();
  if (!(integration_dt > 0.0) || integration_dt > 0.1)
    throw std::invalid_argument("simulator: integration_dt must be in (0, 0.1] s");
}

namespace {

double distPointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      std::max(0.0, std::min(1.0, (p - a).dot(ab) / std::max(1e-12, ab.squaredNorm())));
  return (a + t * ab - p).norm();
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// True when segments p1-p2 and q1-q2 cross or touch (p1 == p2: never).
bool segmentsCross(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                   const Eigen::Vector2d& q2) {
  const Eigen::Vector2d r = p2 - p1, s = q2 - q1;
  if (r.squaredNorm() < 1e-18) return false;
  const double d1 = cross2(r, q1 - p1), d2 = cross2(r, q2 - p1);
  const double d3 = cross2(s, p1 - q1), d4 = cross2(s, p2 - q1);
  return ((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) &&
         ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0)) && !(d1 == 0 && d2 == 0);
}

}  // namespace

std::string checkPathAgainstWalls(const World& world, const PathFollower& path, double clearance) {
  // Obstacles as floor segments with a half-width: the solid parts of each wall (openings are
  // passable) and the footprint edges of every object, mapped or not.
  struct Seg {
    Eigen::Vector2d a, b;
    double half;
    std::string what;
  };
  std::vector<Seg> segs;
  for (size_t i = 0; i < world.walls.size(); ++i) {
    const Wall& w = world.walls[i];
    const Eigen::Vector2d d = w.direction();
    double s = 0.0;
    auto add = [&](double s0, double s1) {
      if (s1 - s0 > 1e-6)
        segs.push_back({w.from + d * s0, w.from + d * s1, 0.5 * w.thickness,
                        "walls[" + std::to_string(i) + "]"});
    };
    for (const WallOpening& op : w.openings) {
      add(s, op.at);
      if (op.door) add(op.at, op.at + op.width);  // a closed door is a wall
      s = op.at + op.width;
    }
    add(s, w.length());
  }
  auto addBoxes = [&](const std::vector<Box>& boxes, const std::string& key) {
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (boxes[i].z > 0.5) continue;  // hangs above the robot's base (notice board)
      const auto c = boxes[i].corners();
      for (size_t k = 0; k < c.size(); ++k)
        segs.push_back({c[k], c[(k + 1) % c.size()], 0.0, key + "[" + std::to_string(i) + "]"});
    }
  };
  addBoxes(world.objects, "objects");
  addBoxes(world.unmapped, "unmapped");
  const double dt = 0.02;  // [s]: under 1 cm at the thesis speed, 4 cm at 2 m/s
  // First the crossings: a step that crosses an obstacle's centre line, or a sample inside its
  // thickness, goes through it, and is reported as such even where the robot came within the
  // clearance before (issue 13: a path straight through a wall was "passes 0.2485 m from" it).
  Eigen::Vector2d prev = path.stateAt(0.0).pose.translation();
  for (double t = 0.0; t <= path.duration() + 1e-9; t += dt) {
    const Eigen::Vector2d p = path.stateAt(t).pose.translation();
    // A kidnap carries the robot: the step across it is no motion through what lies between.
    const bool carried =
        path.kidnap().enabled && t - dt < path.kidnap().time && t >= path.kidnap().time;
    for (const Seg& sg : segs)
      if (distPointSegment(p, sg.a, sg.b) - sg.half <= 0.0 ||
          (!carried && segmentsCross(prev, p, sg.a, sg.b))) {
        std::ostringstream os;
        os << "the robot's path crosses " << sg.what << " at t = " << t << " s, near (" << p.x()
           << ", " << p.y() << ")";
        return os.str();
      }
    prev = p;
  }
  for (double t = 0.0; t <= path.duration() + 1e-9; t += dt) {
    const Eigen::Vector2d p = path.stateAt(t).pose.translation();
    for (const Seg& sg : segs) {
      const double d = distPointSegment(p, sg.a, sg.b) - sg.half;
      if (d < clearance) {
        std::ostringstream os;
        os << "the robot passes " << d << " m from " << sg.what << " (clearance " << clearance
           << " m) at t = " << t << " s, at (" << p.x() << ", " << p.y() << ")";
        return os.str();
      }
    }
  }
  return "";
}

Simulator::Simulator(const World& world, const Scenario& scenario, const CameraInfo& left,
                     const CameraInfo& right, const HeadGeometry& head, const SimulatorOptions& opt)
    : sc_(scenario),
      head_(scenario.calibration_error.perturbHead(head)),
      left_(scaleCameraInfo(left, opt.render.width, opt.render.height)),
      right_(scaleCameraInfo(right, opt.render.width, opt.render.height)),
      path_(scenario.start, scenario.start_pan, scenario.start_tilt, scenario.segments,
            scenario.motion, scenario.kidnap),
      odom_(scenario.odometry, scenario.seed * 2654435761ull + 1, Pose2()),
      sensor_(scenario.sensor, scenario.seed * 40503ull + 7) {
  opt.validate();
  sc_.validate();
  head_.validate();
  left.validate();
  right.validate();
  if (!sc_.site.empty() && !world.name.empty() && sc_.site != world.name)
    throw std::invalid_argument("scenario site '" + sc_.site + "' does not match the world '" +
                                world.name + "'");
  WorldSceneOptions so = opt.scene;
  so.include_unmapped = sc_.include_unmapped;
  so.seed = opt.scene.seed;
  const Scene scene = buildWorldScene(world, so);
  render_camera_ = sc_.calibration_error.perturbCamera(left_);
  renderer_ = std::make_unique<Renderer>(scene, render_camera_, opt.render);
  last_path_pose_ = path_.stateAt(0.0).path_pose;
  state_ = advance(0.0);
}

Simulator::~Simulator() = default;

SimState Simulator::advance(double t) {
  if (t < t_ - 1e-9) throw std::invalid_argument("Simulator::advance: time went backwards");
  const double dt = 0.01;
  while (t_ < t - 1e-12) {
    const double tn = std::min(t, t_ + dt);
    const RobotState st = path_.stateAt(tn);
    // Body-frame motion of the path pose (the kidnap moves `pose`, not `path_pose`).
    const Pose2 d = last_path_pose_.inverse() * st.path_pose;
    odom_.step(d.x, d.y, d.theta);
    last_path_pose_ = st.path_pose;
    t_ = tn;
    const auto& bumps = sc_.odometry.bumps;
    while (next_bump_ < bumps.size() && bumps[next_bump_].time <= t_ + 1e-12) {
      odom_.bump(bumps[next_bump_].forward, bumps[next_bump_].yaw);
      ++next_bump_;
    }
  }
  SimState s;
  s.t = t;
  s.truth = path_.stateAt(t);
  s.odom = odom_.pose();
  s.odom_v = s.truth.v * (1.0 + sc_.odometry.scale_error);
  s.odom_w = s.truth.w * (1.0 + sc_.odometry.turn_scale_error) +
             odom_.yawDriftPerMetre() * std::abs(s.truth.v);
  s.odom_cov_diag = odom_.covarianceDiagonal();
  state_ = s;
  return s;
}

std::vector<Part> Simulator::peopleParts(double t) const {
  std::vector<Part> parts;
  for (const PersonSpec& p : sc_.people) {
    const PersonState st = personStateAt(p, t);
    if (!st.visible) continue;  // a person who has left
    const auto pp = personParts(p, st);
    parts.insert(parts.end(), pp.begin(), pp.end());
  }
  return parts;
}

Eigen::Isometry3d Simulator::cameraPose(double t, int camera) const {
  const RobotState st = path_.stateAt(std::max(0.0, t));
  const Eigen::Isometry3d map_T_base = st.pose.toIsometry(0.0);
  return map_T_base * (camera == 0 ? head_.baseToLeftOptical(st.pan, st.tilt)
                                   : head_.baseToRightOptical(st.pan, st.tilt));
}

SimFrame Simulator::frame(double t) {
  SimFrame f;
  f.state = advance(t);
  renderer_->setDynamicParts(peopleParts(t));
  sensor_.nextFrame(t);
  f.exposure = sensor_.exposureTime();
  f.gain = sensor_.currentGain();
  f.right_delay = sensor_.rightDelay();
  const double fx = render_camera_.P(0, 0), fy = render_camera_.P(1, 1);
  for (int cam = 0; cam < 2; ++cam) {
    if (sensor_.dropped(cam)) continue;
    const double tc = cam == 1 ? t + f.right_delay : t;
    const Eigen::Isometry3d T = cameraPose(tc, cam);
    cv::Point2d blur(0, 0);
    if (sc_.sensor.motion_blur) {
      const double h = 0.5 * f.exposure;
      blur = imageMotion(cameraPose(tc - h, cam), cameraPose(tc + h, cam), fx, fy);
    }
    (cam == 0 ? f.left : f.right) =
        sensor_.apply(renderer_->render(T), cam == 0 ? left_ : right_, cam, blur);
  }
  return f;
}

}  // namespace sim
}  // namespace edgeloc
