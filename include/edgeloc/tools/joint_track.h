// Pan and tilt joint states of a recorded bag, interpolated at an image stamp, and a JSON number
// with a fixed precision: shared by the perception tools that replay bags (eval_perception,
// bench_perception). ROS-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace edgeloc {
namespace tools {

/// Linear interpolation of the pan and tilt joints [rad] over their stamps [s] (sorted).
struct JointTrack {
  std::vector<double> t, pan, tilt;
  /// The joints at `s`; false outside the track or across a gap of more than 0.5 s.
  bool at(double s, double* p, double* q) const {
    if (t.empty() || s < t.front() - 1e-6 || s > t.back() + 1e-6) return false;
    const size_t k = std::lower_bound(t.begin(), t.end(), s) - t.begin();
    if (k == t.size()) {  // within 1e-6 after the last stamp
      *p = pan.back();
      *q = tilt.back();
      return true;
    }
    if (k == 0 || t[k] == s) {
      *p = pan[k];
      *q = tilt[k];
      return true;
    }
    if (t[k] - t[k - 1] > 0.5) return false;
    const double w = (s - t[k - 1]) / (t[k] - t[k - 1]);
    *p = pan[k - 1] + w * (pan[k] - pan[k - 1]);
    *q = tilt[k - 1] + w * (tilt[k] - tilt[k - 1]);
    return true;
  }
};

/// `v` with `prec` decimals, "null" when not finite.
inline std::string jnum(double v, int prec = 4) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

}  // namespace tools
}  // namespace edgeloc
