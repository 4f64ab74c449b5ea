// libFuzzer target: the OBJ and MTL path. The input is an OBJ, then optionally "\n@@MTL@@\n"
// and an MTL; the OBJ should say `mtllib mesh.mtl`. Any input must load or throw plc::Error.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_util.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plc;
  std::string in(reinterpret_cast<const char*>(data), size);
  const std::string sep = "\n@@MTL@@\n";
  size_t cut = in.find(sep);
  std::string obj = in.substr(0, cut), mtl = cut == std::string::npos ? "" : in.substr(cut + sep.size());
  std::string objPath = fuzz::put("mesh.obj", obj);
  fuzz::put("mesh.mtl", mtl);
  try {
    Scene scene;
    appendObj(scene, objPath);
    scene.finalize();
  } catch (const Error&) {
  }
  return 0;
}
