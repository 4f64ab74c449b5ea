// libFuzzer target: the JSON scene loader. Any input must load or throw plc::Error; a crash,
// a sanitizer report or any other exception is a bug.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_util.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plc;
  static bool init = [] {
    fuzz::put("mesh.obj", "mtllib mesh.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n");
    fuzz::put("mesh.mtl", "newmtl white\nKd 0.5 0.5 0.5\n");
    return true;
  }();
  (void)init;
  std::string path = fuzz::put("scene.json", std::string(reinterpret_cast<const char*>(data), size));
  fuzz::loadOrError(path);
  return 0;
}
