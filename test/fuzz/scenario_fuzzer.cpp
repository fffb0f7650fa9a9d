// libFuzzer: the scenario loader (maps/<site>/scenarios/*.yaml) and the path it describes.
#include <cmath>

#include "edgeloc/sim/motion.h"
#include "edgeloc/sim/scenario.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string src = "fuzz_scenario.yaml";
  edgeloc_fuzz::expectNamedRefusal(src, [&] {
    const edgeloc::sim::Scenario s =
        edgeloc::sim::parseScenarioYaml(edgeloc_fuzz::text(data, size), src);
    if (s.segments.size() > 200) return;
    const edgeloc::sim::PathFollower path(s.start, s.start_pan, s.start_tilt, s.segments, s.motion,
                                          s.kidnap);
    const double d = path.duration();
    if (!std::isfinite(d) || d < 0) edgeloc_fuzz::finding("a non-finite path duration");
    for (int k = 0; k <= 8; ++k) {
      const edgeloc::Pose2 p = path.stateAt(d * k / 8.0).pose;
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
        edgeloc_fuzz::finding("a non-finite pose on the path");
    }
  });
  return 0;
}
