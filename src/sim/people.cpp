#include "edgeloc/sim/people.h"

#include <cmath>
#include <stdexcept>

#include "edgeloc/core/geometry.h"

namespace edgeloc {
namespace sim {

PersonSpec::Mode personModeFromString(const std::string& s) {
  if (s == "back_and_forth") return PersonSpec::Mode::BackAndForth;
  if (s == "once") return PersonSpec::Mode::Once;
  if (s == "stand") return PersonSpec::Mode::Stand;
  throw std::invalid_argument("must be back_and_forth, once or stand (got '" + s + "')");
}

void PersonSpec::validate(const std::string& prefix) const {
  if (mode == Mode::Stand) {
    if (path.empty()) throw std::invalid_argument(prefix + ".path needs at least one point");
  } else {
    if (path.size() < 2) throw std::invalid_argument(prefix + ".path needs at least two points");
    double len = 0.0;
    for (size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
    if (!(len > 0.0)) throw std::invalid_argument(prefix + ".path has zero length");
  }
  if (leave && mode != Mode::Once) throw std::invalid_argument(prefix + ".leave needs mode: once");
  if (!(speed > 0.0) || speed > 5.0)
    throw std::invalid_argument(prefix + ".speed must be in (0, 5] m/s");
  if (!(height > 0.5) || height > 2.5)
    throw std::invalid_argument(prefix + ".height must be in (0.5, 2.5] m");
  if (start_time < 0.0) throw std::invalid_argument(prefix + ".start_time must be >= 0");
  for (double a : {shirt, trousers, skin})
    if (a < 0.0 || a > 1.0) throw std::invalid_argument(prefix + ": albedos must be in [0, 1]");
}

PersonState personStateAt(const PersonSpec& spec, double t) {
  if (spec.mode == PersonSpec::Mode::Stand) {
    PersonState st;
    st.p = spec.path.front();
    if (spec.path.size() > 1) {
      const Eigen::Vector2d d = spec.path[1] - spec.path[0];
      if (d.norm() > 1e-12) st.heading = std::atan2(d.y(), d.x());
    }
    return st;
  }
  std::vector<Eigen::Vector2d> pts = spec.path;
  if (spec.loop) pts.push_back(spec.path.front());
  std::vector<double> cum(1, 0.0);
  for (size_t i = 1; i < pts.size(); ++i) cum.push_back(cum.back() + (pts[i] - pts[i - 1]).norm());
  const double L = cum.back();
  const double walked = std::max(0.0, t - spec.start_time) * spec.speed;
  double s;
  bool reverse = false;
  bool finished = false;
  if (spec.mode == PersonSpec::Mode::Once) {
    finished = walked >= L;
    s = std::min(walked, L);
  } else if (spec.loop) {
    s = std::fmod(walked, L);
  } else {
    const double m = std::fmod(walked, 2.0 * L);
    reverse = m > L;
    s = reverse ? 2.0 * L - m : m;
  }
  size_t i = 1;
  while (i + 1 < pts.size() && cum[i] < s) ++i;
  const Eigen::Vector2d d = pts[i] - pts[i - 1];
  const double seg = std::max(1e-12, cum[i] - cum[i - 1]);
  PersonState st;
  st.p = pts[i - 1] + d * ((s - cum[i - 1]) / seg);
  st.heading = std::atan2(d.y(), d.x()) + (reverse ? kPi : 0.0);
  st.moving = t > spec.start_time && !finished;
  st.visible = !(finished && spec.leave);
  const double stride = 0.75 * spec.height / 1.7;  // one full gait cycle is two steps
  st.phase = st.moving ? 2.0 * kPi * walked / (2.0 * stride) : 0.0;
  return st;
}

std::vector<Part> personParts(const PersonSpec& spec, const PersonState& s) {
  const double k = spec.height / 1.70;
  const double leg = 0.85 * k, torso = 0.55 * k, head_r = 0.11 * k;
  const double swing = s.moving ? 0.45 * std::sin(s.phase) : 0.0;  // [rad]
  const Eigen::Isometry3d body = Eigen::Translation3d(s.p.x(), s.p.y(), 0.0) *
                                 Eigen::AngleAxisd(s.heading, Eigen::Vector3d::UnitZ()) *
                                 Eigen::Isometry3d::Identity();
  std::vector<Part> parts;
  auto limb = [&](double y, double z_top, double len, double angle, double r0, double r1,
                  double gray) {
    // Hangs down from (0, y, z_top), swung about the body's y axis by `angle`.
    Part p;
    p.kind = Part::Kind::Cylinder;
    p.pose = body * Eigen::Translation3d(0.0, y, z_top) *
             Eigen::AngleAxisd(kPi + angle, Eigen::Vector3d::UnitY());
    p.r0 = r0;
    p.r1 = r1;
    p.length = len;
    p.gray = gray;
    parts.push_back(p);
  };
  // Legs (hip at `leg`), thighs taper towards the feet.
  limb(0.10 * k, leg, leg, swing, 0.075 * k, 0.055 * k, spec.trousers);
  limb(-0.10 * k, leg, leg, -swing, 0.075 * k, 0.055 * k, spec.trousers);
  // Torso: a tapered cylinder, wider at the shoulders.
  Part t;
  t.kind = Part::Kind::Cylinder;
  t.pose = body * Eigen::Translation3d(0.0, 0.0, leg - 0.05 * k);
  t.r0 = 0.16 * k;
  t.r1 = 0.21 * k;
  t.length = torso + 0.05 * k;
  t.gray = spec.shirt;
  parts.push_back(t);
  // Arms swing against the legs.
  const double shoulder = leg + torso - 0.03 * k;
  limb(0.26 * k, shoulder, 0.62 * k, -0.7 * swing, 0.05 * k, 0.04 * k, spec.shirt * 0.9);
  limb(-0.26 * k, shoulder, 0.62 * k, 0.7 * swing, 0.05 * k, 0.04 * k, spec.shirt * 0.9);
  // Neck and head.
  Part n;
  n.kind = Part::Kind::Cylinder;
  n.pose = body * Eigen::Translation3d(0.0, 0.0, leg + torso);
  n.r0 = n.r1 = 0.05 * k;
  n.length = 0.08 * k;
  n.gray = spec.skin;
  parts.push_back(n);
  Part h;
  h.kind = Part::Kind::Sphere;
  h.pose = body * Eigen::Translation3d(0.0, 0.0, leg + torso + 0.08 * k + head_r);
  h.r0 = h.r1 = head_r;
  h.gray = spec.skin;
  parts.push_back(h);
  return parts;
}

}  // namespace sim
}  // namespace edgeloc
