// libFuzzer: the world loader (maps/<site>/world.yaml) and make_map's derivation of the global map.
#include "edgeloc/core/world.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string src = "fuzz_world.yaml";
  edgeloc_fuzz::expectNamedRefusal(src, [&] {
    const edgeloc::World w = edgeloc::parseWorldYaml(edgeloc_fuzz::text(data, size), src);
    if (w.walls.size() > 64) return;  // the Boost union is quadratic; keep runs fast
    try {
      const edgeloc::GlobalMap m = edgeloc::deriveGlobalMap(w);
      for (const auto& e : m.edges)
        if (!e.p.allFinite()) edgeloc_fuzz::finding("a non-finite derived edge");
    } catch (const std::exception& e) {
      edgeloc_fuzz::finding(std::string("deriveGlobalMap threw on a loaded world: ") + e.what());
    }
  });
  return 0;
}
