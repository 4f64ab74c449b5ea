// libFuzzer target: Mitsuba serialized meshes (scene/serialized_mesh.cpp) through a Mitsuba
// scene that uses mesh 0 and mesh 1 of the file. The first byte chooses how the rest becomes
// the file: bit 0 set, as it is; else the rest, split at the second byte's share, is the
// decompressed payload of two version 3 or 4 (bit 1) meshes that the harness compresses and
// lists in the file's table, so that mutations reach the parser behind zlib; bit 2 set, the
// last 8 bytes replace mesh 1's table entry. Any input must load or throw plc::Error.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz_util.h"
#include "scene/scene_loader.h"

namespace {

bool appendMesh(std::string& file, uint16_t version, const std::string& payload) {
  file.append("\x1c\x04", 2);
  file.append(reinterpret_cast<const char*>(&version), 2);
  uLongf n = compressBound(uLong(payload.size()));
  std::string z(n, '\0');
  if (compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(payload.data()), uLong(payload.size())) != Z_OK)
    return false;
  file.append(z.data(), n);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plc;
  if (size < 2) return 0;
  static const std::string scene = [] {
    return fuzz::put("scene.xml",
                     "<scene version=\"0.6.0\"><shape type=\"serialized\"><string name=\"filename\" value=\"m.serialized\"/></shape>"
                     "<shape type=\"serialized\"><string name=\"filename\" value=\"m.serialized\"/>"
                     "<integer name=\"shapeIndex\" value=\"1\"/><boolean name=\"faceNormals\" value=\"true\"/></shape>"
                     "<emitter type=\"point\"><point name=\"position\" x=\"0\" y=\"0\" z=\"1\"/></emitter></scene>");
  }();
  std::string body(reinterpret_cast<const char*>(data + 2), size - 2);
  std::string file;
  if (data[0] & 1) {
    file = body;
  } else {
    const uint16_t version = data[0] & 2 ? 4 : 3;
    std::string entry;
    if ((data[0] & 4) && body.size() >= 8) {
      entry = body.substr(body.size() - 8, version == 4 ? 8 : 4);
      body.resize(body.size() - 8);
    }
    const size_t split = body.size() * data[1] / 255;
    if (!appendMesh(file, version, body.substr(0, split))) return 0;
    const uint64_t second = file.size();  // where mesh 1 starts
    if (!appendMesh(file, version, body.substr(split))) return 0;
    const uint64_t zero = 0;
    file.append(reinterpret_cast<const char*>(&zero), version == 4 ? 8 : 4);
    if (entry.empty()) file.append(reinterpret_cast<const char*>(&second), version == 4 ? 8 : 4);
    else file.append(entry);
    const uint32_t count = 2;
    file.append(reinterpret_cast<const char*>(&count), 4);
  }
  fuzz::put("m.serialized", file);
  fuzz::loadOrError(scene);
  return 0;
}
