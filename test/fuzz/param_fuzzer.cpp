// libFuzzer: the parameter files (launch/params/*.yaml) as localize_bag reads them: ParamReader
// and the three option loaders (each validates its options), on the same input.
#include <ros/console.h>

#include "edgeloc/ros/options.h"
#include "edgeloc/ros/param_reader.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string& path = edgeloc_fuzz::writeInput(data, size);
  // Options are refused with the file named after the component ("x parameters in <file>: ...")
  // or as "<file>/<key> ..."; both contain the path.
  auto run = [&](const char* component, auto load) {
    try {
      edgeloc::ParamReader p(path, component);
      load(p);
    } catch (const std::exception& e) {
      if (std::string(e.what()).find(path) == std::string::npos)
        edgeloc_fuzz::finding(std::string("refusal without the file name: ") + e.what());
    } catch (...) {
      edgeloc_fuzz::finding("a non-std exception escaped a parameter loader");
    }
  };
  run("edge_stereo", [](edgeloc::ParamReader& p) { edgeloc::loadEdgeStereoOptions(p); });
  run("map_fusion", [](edgeloc::ParamReader& p) { edgeloc::loadMapFuserOptions(p); });
  run("localization", [](edgeloc::ParamReader& p) { edgeloc::loadLocalizerOptions(p); });
  return 0;
}
