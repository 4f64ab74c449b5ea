#include "render/checkpoint.h"

#include <cstring>

#include "core/error.h"
#include "core/file_io.h"
#include "scene/camera.h"

namespace plc {
namespace {

constexpr char kMagic[8] = {'P', 'L', 'C', 'C', 'K', 'P', 'T', '1'};

template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

struct Reader {
  const std::string& path;
  const std::string& data;
  size_t pos = 0;

  template <typename T>
  T get() {
    if (data.size() - pos < sizeof(T)) throw fileError(path, "truncated checkpoint");
    T v;
    std::memcpy(&v, data.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  std::string bytes(size_t n) {
    if (data.size() - pos < n) throw fileError(path, "truncated checkpoint");
    std::string s = data.substr(pos, n);
    pos += n;
    return s;
  }
};

}  // namespace

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  std::string out(kMagic, sizeof kMagic);
  std::string header = nlohmann::json{{"scene", c.scenePath}, {"scene_hash", c.sceneHash}, {"options", c.options}}.dump();
  put(out, uint64_t(header.size()));
  out += header;
  put(out, int32_t(c.passes));
  put(out, int32_t(c.width));
  put(out, int32_t(c.height));
  put(out, uint8_t(c.cutSums.empty() ? 0 : 1));
  out.append(reinterpret_cast<const char*>(c.sums.data()), c.sums.size() * sizeof(double));
  out.append(reinterpret_cast<const char*>(c.cutSums.data()), c.cutSums.size() * sizeof(double));
  writeFileAtomic(path, out);
}

Checkpoint readCheckpoint(const std::string& path) {
  std::string data = readWholeFile(path);
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw fileError(path, "not a plc checkpoint");
  Reader r{path, data, sizeof kMagic};
  uint64_t headerSize = r.get<uint64_t>();
  if (headerSize > (1u << 20)) throw fileError(path, "corrupt checkpoint header");
  Checkpoint c;
  try {
    nlohmann::json h = nlohmann::json::parse(r.bytes(size_t(headerSize)));
    c.scenePath = h.at("scene").get<std::string>();
    c.sceneHash = h.at("scene_hash").get<uint64_t>();
    c.options = h.at("options");
  } catch (const nlohmann::json::exception&) {
    throw fileError(path, "corrupt checkpoint header");
  }
  c.passes = r.get<int32_t>();
  c.width = r.get<int32_t>();
  c.height = r.get<int32_t>();
  bool hasCut = r.get<uint8_t>() != 0;
  if (c.passes < 1 || c.width < 1 || c.height < 1 || c.width > kMaxResolution || c.height > kMaxResolution)
    throw fileError(path, "corrupt checkpoint (pass count or resolution)");
  size_t n = size_t(c.width) * size_t(c.height) * 3;
  size_t expected = r.pos + n * sizeof(double) * (hasCut ? 2 : 1);
  if (data.size() != expected) throw fileError(path, "truncated checkpoint");
  c.sums.resize(n);
  std::memcpy(c.sums.data(), data.data() + r.pos, n * sizeof(double));
  if (hasCut) {
    c.cutSums.resize(n);
    std::memcpy(c.cutSums.data(), data.data() + r.pos + n * sizeof(double), n * sizeof(double));
  }
  return c;
}

uint64_t hashFiles(const std::vector<std::string>& files) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const char* p, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      h ^= uint8_t(p[i]);
      h *= 1099511628211ull;
    }
  };
  for (const std::string& f : files) {
    std::string bytes = readWholeFile(f);
    uint64_t size = bytes.size();
    mix(reinterpret_cast<const char*>(&size), sizeof size);
    mix(bytes.data(), bytes.size());
  }
  return h;
}

}  // namespace plc
