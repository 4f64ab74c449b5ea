// libFuzzer target: the glTF loader (.gltf text; embedded buffers and images). Any input must
// load or throw plc::Error; a crash, a sanitizer report or any other exception is a bug.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_util.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plc;
  std::string path = fuzz::put("scene.gltf", std::string(reinterpret_cast<const char*>(data), size));
  fuzz::loadOrError(path);
  return 0;
}
