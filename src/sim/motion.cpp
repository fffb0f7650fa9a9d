#include "edgeloc/sim/motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace edgeloc {
namespace sim {

void MotionLimits::validate() const {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("motion: ") + name + " must be > 0");
  };
  pos(speed, "speed");
  pos(accel, "accel");
  pos(angular_speed, "angular_speed");
  pos(angular_accel, "angular_accel");
  pos(ptu_rate, "ptu_rate");
  pos(pan_limit, "pan_limit");
  if (speed > 3.0) throw std::invalid_argument("motion: speed above 3 m/s is not a B21");
  if (!(tilt_min < tilt_max)) throw std::invalid_argument("motion: tilt_min must be < tilt_max");
}

double profileDuration(double total, double vmax, double amax) {
  const double d = std::abs(total);
  if (d <= 0.0) return 0.0;
  const double d_ramp = vmax * vmax / amax;  // accelerate + decelerate
  if (d <= d_ramp) return 2.0 * std::sqrt(d / amax);
  return 2.0 * vmax / amax + (d - d_ramp) / vmax;
}

void profileAt(double total, double vmax, double amax, double t, double* pos, double* vel) {
  const double d = std::abs(total), sgn = total < 0 ? -1.0 : 1.0;
  const double T = profileDuration(total, vmax, amax);
  double p = 0.0, v = 0.0;
  if (d > 0.0) {
    t = std::max(0.0, std::min(T, t));
    const double d_ramp = vmax * vmax / amax;
    const double vpeak = d <= d_ramp ? std::sqrt(d * amax) : vmax;
    const double ta = vpeak / amax;  // ramp time
    if (t < ta) {
      p = 0.5 * amax * t * t;
      v = amax * t;
    } else if (t <= T - ta) {
      p = 0.5 * amax * ta * ta + vpeak * (t - ta);
      v = vpeak;
    } else {
      const double r = T - t;
      p = d - 0.5 * amax * r * r;
      v = amax * r;
    }
  }
  *pos = sgn * p;
  *vel = sgn * v;
}

PathFollower::PathFollower(const Pose2& start, double start_pan, double start_tilt,
                           const std::vector<Segment>& segments, const MotionLimits& limits,
                           const Kidnap& kidnap)
    : start_pan_(start_pan), start_tilt_(start_tilt), lim_(limits), kidnap_(kidnap) {
  lim_.validate();
  Pose2 cur = start;
  double t = 0.0;
  double pan = start_pan, tilt = start_tilt;
  auto addPiece = [&](double dist, double angle, double vmax, double amax, double wait) {
    Piece p;
    p.t0 = t;
    p.start = cur;
    p.dist = dist;
    p.angle = angle;
    p.vmax = vmax;
    p.amax = amax;
    const double dur = wait > 0 ? wait : profileDuration(dist != 0 ? dist : angle, vmax, amax);
    p.t1 = t + dur;
    if (dur <= 0.0) return;
    pieces_.push_back(p);
    t = p.t1;
    cur = cur * Pose2(dist, 0.0, angle);
    length_ += std::abs(dist);
  };
  for (const Segment& s : segments) {
    const double v = s.speed > 0 ? s.speed : lim_.speed;
    switch (s.kind) {
      case Segment::Kind::Straight:
        addPiece(s.distance, 0.0, v, lim_.accel, 0.0);
        break;
      case Segment::Kind::Turn:
        addPiece(0.0, s.angle, lim_.angular_speed, lim_.angular_accel, 0.0);
        break;
      case Segment::Kind::Goto: {
        const Eigen::Vector2d d = s.target - cur.translation();
        if (d.norm() < 1e-9) break;
        addPiece(0.0, angleDiff(std::atan2(d.y(), d.x()), cur.theta), lim_.angular_speed,
                 lim_.angular_accel, 0.0);
        addPiece(d.norm(), 0.0, v, lim_.accel, 0.0);
        break;
      }
      case Segment::Kind::Wait:
        addPiece(0.0, 0.0, 1.0, 1.0, s.duration);
        break;
      case Segment::Kind::Ptu: {
        HeadMove h;
        // Where the head is when this command arrives (a previous move may still be running).
        const RobotState now = [&] {
          RobotState st;
          st.pan = pan;
          st.tilt = tilt;
          if (!head_.empty()) {
            const HeadMove& b = head_.back();
            const double ap = std::min(1.0, b.tp > 0 ? (t - b.t0) / b.tp : 1.0);
            const double at = std::min(1.0, b.tt > 0 ? (t - b.t0) / b.tt : 1.0);
            st.pan = b.pan0 + (b.pan1 - b.pan0) * std::max(0.0, ap);
            st.tilt = b.tilt0 + (b.tilt1 - b.tilt0) * std::max(0.0, at);
          }
          return st;
        }();
        h.t0 = t;
        h.pan0 = now.pan;
        h.tilt0 = now.tilt;
        h.pan1 = std::max(-lim_.pan_limit, std::min(lim_.pan_limit, s.pan));
        h.tilt1 = std::max(lim_.tilt_min, std::min(lim_.tilt_max, s.tilt));
        h.tp = std::abs(h.pan1 - h.pan0) / lim_.ptu_rate;
        h.tt = std::abs(h.tilt1 - h.tilt0) / lim_.ptu_rate;
        head_.push_back(h);
        pan = h.pan1;
        tilt = h.tilt1;
        if (s.ptu_wait) addPiece(0.0, 0.0, 1.0, 1.0, std::max(h.tp, h.tt));
        break;
      }
    }
  }
  duration_ = t;
  if (kidnap_.enabled) {
    if (kidnap_.time < 0.0 || kidnap_.time > duration_)
      throw std::invalid_argument("kidnap: time must lie within the run [0, " +
                                  std::to_string(duration_) + "] s");
    Kidnap off = kidnap_;
    kidnap_.enabled = false;  // evaluate the path pose without the transform
    const Pose2 P = stateAt(kidnap_.time).path_pose;
    kidnap_ = off;
    kidnap_transform_ = (P * kidnap_.displacement) * P.inverse();
  }
}

RobotState PathFollower::stateAt(double t) const {
  RobotState st;
  t = std::max(0.0, std::min(duration_, t));
  st.t = t;
  // Base.
  if (pieces_.empty()) {
    st.path_pose = Pose2();
  } else {
    auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t,
                               [](double tv, const Piece& p) { return tv < p.t0; });
    const Piece& p = *std::prev(it == pieces_.begin() ? std::next(it) : it);
    const double tau = t - p.t0;
    double pos = 0, vel = 0;
    if (p.dist != 0.0) {
      profileAt(p.dist, p.vmax, p.amax, tau, &pos, &vel);
      st.path_pose = p.start * Pose2(pos, 0, 0);
      st.v = vel;
    } else if (p.angle != 0.0) {
      profileAt(p.angle, p.vmax, p.amax, tau, &pos, &vel);
      st.path_pose = p.start * Pose2(0, 0, pos);
      st.w = vel;
    } else {
      st.path_pose = p.start;
    }
  }
  st.path_pose.theta = wrapAngle(st.path_pose.theta);
  st.pose = st.path_pose;
  if (kidnap_.enabled && t >= kidnap_.time) {
    st.pose = kidnap_transform_ * st.path_pose;
    st.pose.theta = wrapAngle(st.pose.theta);
  }
  // Head.
  st.pan = start_pan_;
  st.tilt = start_tilt_;
  for (const HeadMove& h : head_) {
    if (h.t0 > t) break;
    const double tau = t - h.t0;
    const double sp = h.pan1 >= h.pan0 ? 1.0 : -1.0, stt = h.tilt1 >= h.tilt0 ? 1.0 : -1.0;
    if (tau < h.tp) {
      st.pan = h.pan0 + sp * lim_.ptu_rate * tau;
      st.pan_rate = sp * lim_.ptu_rate;
    } else {
      st.pan = h.pan1;
      st.pan_rate = 0.0;
    }
    if (tau < h.tt) {
      st.tilt = h.tilt0 + stt * lim_.ptu_rate * tau;
      st.tilt_rate = stt * lim_.ptu_rate;
    } else {
      st.tilt = h.tilt1;
      st.tilt_rate = 0.0;
    }
  }
  return st;
}

std::vector<Pose2> PathFollower::sampledPoses(double dt) const {
  std::vector<Pose2> out;
  for (double t = 0.0; t < duration_; t += dt) out.push_back(stateAt(t).pose);
  out.push_back(stateAt(duration_).pose);
  return out;
}

}  // namespace sim
}  // namespace edgeloc
