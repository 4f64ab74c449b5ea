// libFuzzer target: the Mitsuba XML scene loader (with --strict off and on). Any input must
// load or throw plc::Error; a crash, a sanitizer report or any other exception is a bug.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_util.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plc;
  static bool init = [] {
    fuzz::put("mesh.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
    fuzz::put("part.xml", "<scene version=\"0.6.0\"><shape type=\"cube\"/></scene>");
    return true;
  }();
  (void)init;
  std::string path = fuzz::put("scene.xml", std::string(reinterpret_cast<const char*>(data), size));
  for (bool strict : {false, true}) fuzz::loadOrError(path, strict);
  return 0;
}
