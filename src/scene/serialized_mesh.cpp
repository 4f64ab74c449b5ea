// Mitsuba's `serialized` meshes (Mitsuba 0.6 and 3 read the same files): per mesh, a header of
// two little-endian uint16 (0x041C, version 3 or 4) and then one zlib stream holding
//   uint32 flags (1: vertex normals, 2: texture coordinates, 8: vertex colours, 0x10: face
//          normals, which Mitsuba ignores, 0x1000: single precision, 0x2000: double precision),
//   (version 4) the mesh's name, a NUL-terminated string,
//   uint64 vertex count, uint64 triangle count,
//   positions (3 floats or doubles per vertex), then normals, texture coordinates (2) and
//   colours where the flags say so, then the triangles' vertex indices (3 uint32 each; uint64
//   where the vertex count passes 2^32).
// A file may hold several meshes one after the other; it ends with a table of where each
// starts (uint64 per mesh in version 4, uint32 in version 3) and a uint32 count of them.
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/file_io.h"
#include "scene/scene_loader.h"

namespace plc {
namespace {

constexpr uint16_t kHeader = 0x041C;
constexpr uint32_t kHasNormals = 0x0001, kHasTexcoords = 0x0002, kHasColors = 0x0008, kDouble = 0x2000;
// More than any mesh a scene file holds; a corrupt count must not allocate at will.
constexpr uint64_t kMaxCount = uint64_t(1) << 30;
// zlib packs repeated bytes up to about 1000 to 1; meshes (floats) about 3 to 1. A mesh that
// would unpack to more than this many times its file is refused before it is read, so that a
// small file cannot make plc allocate gigabytes.
constexpr uint64_t kMaxExpansion = 64;

template <typename T>
T readLittle(const std::string& bytes, size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));  // x86 and ARM hosts are little-endian
  return v;
}

// The decompressed stream, read in order; every shortfall is the file's error.
class Inflater {
 public:
  Inflater(const std::string& file, const std::string& bytes, size_t from) : m_file(file) {
    std::memset(&m_z, 0, sizeof(m_z));
    if (inflateInit(&m_z) != Z_OK) throw fileError(file, "cannot start zlib");
    m_z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + from));
    m_z.avail_in = uInt(std::min<size_t>(bytes.size() - from, 0x7fffffff));
  }
  ~Inflater() { inflateEnd(&m_z); }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  void read(void* out, size_t n) {
    m_z.next_out = static_cast<Bytef*>(out);
    m_z.avail_out = uInt(n);
    while (m_z.avail_out > 0) {
      if (m_ended) throw fileError(m_file, "the serialized mesh's data ends early");
      int r = inflate(&m_z, Z_NO_FLUSH);
      if (r == Z_STREAM_END) {
        m_ended = true;
      } else if (r != Z_OK) {
        throw fileError(m_file, std::string("the serialized mesh's compressed data is corrupt (zlib: ") +
                                    (m_z.msg ? m_z.msg : "error " + std::to_string(r)) + ")");
      } else if (m_z.avail_in == 0 && m_z.avail_out > 0) {
        throw fileError(m_file, "the serialized mesh's data ends early");
      }
    }
  }
  template <typename T>
  T get() {
    T v;
    read(&v, sizeof(T));
    return v;
  }

 private:
  std::string m_file;
  z_stream m_z;
  bool m_ended = false;
};

// n vectors of `dims` floats or doubles, as floats.
std::vector<float> readReals(Inflater& z, uint64_t n, int dims, bool dbl) {
  std::vector<float> out;
  constexpr uint64_t kChunk = 1 << 16;  // grows with what the stream really holds
  for (uint64_t done = 0; done < n;) {
    uint64_t k = std::min(kChunk, n - done) * uint64_t(dims);
    size_t at = out.size();
    out.resize(at + k);
    if (dbl) {
      std::vector<double> tmp(k);
      z.read(tmp.data(), k * sizeof(double));
      for (uint64_t i = 0; i < k; ++i) out[at + i] = float(tmp[i]);
    } else {
      z.read(out.data() + at, k * sizeof(float));
    }
    done += k / uint64_t(dims);
  }
  return out;
}

}  // namespace

void appendSerialized(Scene& s, const std::string& file, int shapeIndex) {
  const std::string bytes = readWholeFile(file);
  if (bytes.size() < 4 || readLittle<uint16_t>(bytes, 0) != kHeader)
    throw fileError(file, "not a Mitsuba serialized mesh (no 0x041C header)");
  const uint16_t version = readLittle<uint16_t>(bytes, 2);
  if (version != 3 && version != 4)
    throw fileError(file, "serialized mesh version " + std::to_string(version) + " is not supported (3 or 4)");
  size_t offset = 0;
  if (shapeIndex < 0) throw fileError(file, "shapeIndex " + std::to_string(shapeIndex) + " is negative");
  if (shapeIndex > 0) {
    // The table at the end: where each mesh starts.
    const size_t entry = version == 4 ? 8 : 4;
    if (bytes.size() < 8) throw fileError(file, "the serialized file has no table of meshes");
    const uint32_t count = readLittle<uint32_t>(bytes, bytes.size() - 4);
    if (uint64_t(shapeIndex) >= count)
      throw fileError(file, "shapeIndex " + std::to_string(shapeIndex) + " but the file holds " + std::to_string(count) +
                                " mesh" + (count == 1 ? "" : "es"));
    if (uint64_t(count) * entry + 4 > bytes.size()) throw fileError(file, "the serialized file's table of meshes is cut off");
    const size_t at = bytes.size() - 4 - size_t(count - uint32_t(shapeIndex)) * entry;
    const uint64_t o = version == 4 ? readLittle<uint64_t>(bytes, at) : readLittle<uint32_t>(bytes, at);
    if (o > bytes.size() - 4 || readLittle<uint16_t>(bytes, size_t(o)) != kHeader ||
        readLittle<uint16_t>(bytes, size_t(o) + 2) != version)
      throw fileError(file, "mesh " + std::to_string(shapeIndex) + " of the serialized file does not start where its table says");
    offset = size_t(o);
  }
  Inflater z(file, bytes, offset + 4);
  const uint32_t flags = z.get<uint32_t>();
  if (version == 4)
    for (int i = 0;; ++i) {  // the name
      if (i > 4096) throw fileError(file, "the serialized mesh's name does not end");
      if (z.get<char>() == '\0') break;
    }
  const uint64_t nv = z.get<uint64_t>(), nt = z.get<uint64_t>();
  if (nv > kMaxCount || nt > kMaxCount)
    throw fileError(file, "absurd serialized mesh size (" + std::to_string(nv) + " vertices, " + std::to_string(nt) +
                              " triangles)");
  const bool dbl = flags & kDouble;
  const uint64_t perVertex = uint64_t(dbl ? 8 : 4) *
                             (3 + (flags & kHasNormals ? 3 : 0) + (flags & kHasTexcoords ? 2 : 0) + (flags & kHasColors ? 3 : 0));
  const uint64_t unpacked = nv * perVertex + nt * 12;
  if (unpacked > kMaxExpansion * uint64_t(bytes.size()) + (uint64_t(1) << 20))
    throw fileError(file, "the serialized mesh claims " + std::to_string(nv) + " vertices and " + std::to_string(nt) +
                              " triangles, far more than its " + std::to_string(bytes.size()) + " bytes can hold");
  std::vector<float> p = readReals(z, nv, 3, dbl);
  std::vector<float> n = flags & kHasNormals ? readReals(z, nv, 3, dbl) : std::vector<float>{};
  std::vector<float> uv = flags & kHasTexcoords ? readReals(z, nv, 2, dbl) : std::vector<float>{};
  if (flags & kHasColors) readReals(z, nv, 3, dbl);  // vertex colours: not used
  // The flags' face-normals bit (0x10) is left alone, as both Mitsubas do: the shape's
  // faceNormals property decides.
  for (uint64_t v = 0; v < uv.size() / 2; ++v)
    if (!std::isfinite(uv[2 * v]) || !std::isfinite(uv[2 * v + 1])) throw fileError(file, "a texture coordinate is not finite");

  const uint32_t base = uint32_t(s.positions.size());
  for (uint64_t v = 0; v < nv; ++v) {
    Vec3f q{p[3 * v], p[3 * v + 1], p[3 * v + 2]};
    if (!isFinite(q)) throw fileError(file, "a vertex is not finite");
    s.positions.push_back(q);
  }
  // Indices are uint32 (uint64 only past 2^32 vertices, which kMaxCount refuses).
  for (uint64_t t = 0; t < nt; ++t) {
    uint64_t idx[3];
    for (uint64_t& i : idx) i = z.get<uint32_t>();
    for (uint64_t i : idx)
      if (i >= nv)
        throw fileError(file, "triangle " + std::to_string(t) + " has vertex " + std::to_string(i) + " of " + std::to_string(nv));
    Vec3f a = s.positions[base + idx[0]], b = s.positions[base + idx[1]], c = s.positions[base + idx[2]];
    if (!(length(cross(b - a, c - a)) > 0.f)) continue;  // zero area: dropped, as from OBJ
    for (uint64_t i : idx) {
      s.indices.push_back(base + uint32_t(i));
      Vec3f nn{};
      if (!n.empty()) {
        nn = normalize(Vec3f{n[3 * i], n[3 * i + 1], n[3 * i + 2]});
        if (!isFinite(nn)) nn = Vec3f{};
      }
      s.cornerNormals.push_back(nn);
      // Mitsuba's texture coordinates have v down (its OBJ reader flips them): plc's are v up.
      s.cornerUVs.push_back(uv.empty() ? Vec2f{} : Vec2f{uv[2 * i], 1.f - uv[2 * i + 1]});
    }
    s.triMaterial.push_back(0);
  }
}

}  // namespace plc
