// libFuzzer: the global map loader (maps/<site>/map.yaml) and the Localizer built on the map it
// returns (tiled score grid, registration, branch-and-bound grids), one registration.
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/localizer.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string src = "fuzz_map.yaml";
  edgeloc_fuzz::expectNamedRefusal(src, [&] {
    const edgeloc::GlobalMap m = edgeloc::parseGlobalMapYaml(edgeloc_fuzz::text(data, size), src);
    if (m.edges.empty() || m.edges.size() > 200) return;
    edgeloc::LocalizerOptions o;
    o.global.depth = 4;
    const edgeloc::Localizer loc(m, o);
    std::vector<edgeloc::FloorPoint> pts;
    for (std::size_t i = 0; i < m.edges.size() && i < 8; ++i) {
      edgeloc::FloorPoint p;
      p.p = m.edges[i].p - m.edges[0].p;
      p.score = 8.0f;
      pts.push_back(p);
    }
    const edgeloc::Pose2 at(m.edges[0].p.x() + 0.05, m.edges[0].p.y() - 0.03, 0.01);
    const edgeloc::RegistrationResult r = loc.registrar().register3D(pts, at);
    if (!std::isfinite(r.pose.x) || !std::isfinite(r.pose.y) || !std::isfinite(r.pose.theta) ||
        !std::isfinite(r.score))
      edgeloc_fuzz::finding("a non-finite registration");
  });
  return 0;
}
