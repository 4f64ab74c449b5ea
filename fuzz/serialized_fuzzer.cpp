// libFuzzer target: Mitsuba serialized meshes (scene/serialized_mesh.cpp) through a Mitsuba
// scene that uses mesh 0 and mesh 1 of the file. The first byte chooses how the rest becomes
// the file: bit 0 set, as it is; else as the decompressed payload of a version 3 or 4 (bit 1)
// mesh that the harness compresses and gives a table of one mesh, so that mutations reach the
// parser behind zlib. Any input must load or throw plc::Error.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz_util.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plc;
  if (size == 0) return 0;
  static const std::string scene = [] {
    return fuzz::put("scene.xml",
                     "<scene version=\"0.6.0\"><shape type=\"serialized\"><string name=\"filename\" value=\"m.serialized\"/></shape>"
                     "<shape type=\"serialized\"><string name=\"filename\" value=\"m.serialized\"/>"
                     "<integer name=\"shapeIndex\" value=\"1\"/><boolean name=\"faceNormals\" value=\"true\"/></shape>"
                     "<emitter type=\"point\"><point name=\"position\" x=\"0\" y=\"0\" z=\"1\"/></emitter></scene>");
  }();
  std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string file;
  if (data[0] & 1) {
    file = body;
  } else {
    const uint16_t version = data[0] & 2 ? 4 : 3;
    file.append("\x1c\x04", 2);
    file.append(reinterpret_cast<const char*>(&version), 2);
    uLongf n = compressBound(uLong(body.size()));
    std::string z(n, '\0');
    if (compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(body.data()), uLong(body.size())) != Z_OK)
      return 0;
    file.append(z.data(), n);
    const uint64_t start = 0;
    const uint32_t count = 1;
    file.append(reinterpret_cast<const char*>(&start), version == 4 ? 8 : 4);
    file.append(reinterpret_cast<const char*>(&count), 4);
  }
  fuzz::put("m.serialized", file);
  fuzz::loadOrError(scene);
  return 0;
}
