// glTF 2.0 scenes (.gltf, .glb) through tinygltf: the default scene's node hierarchy with its
// transforms, triangle meshes (indices, normals, texture coordinates), metallic-roughness
// materials mapped onto plc's BSDFs, the first perspective camera, and KHR_lights_punctual.
// A plc JSON scene may also name a .gltf or .glb file as a mesh (its meshes and materials).
// plc's headers first: nlohmann/json keeps its default visibility (tinygltf includes it
// hidden), as every other translation unit sees it.
#include "core/error.h"
#include "image/image_io.h"
#include "scene/scene_loader.h"
#include "scene/transform.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <array>
#include <map>
#include <tuple>

namespace plc {
namespace {

// The glTF extensions plc reads (a file that requires another is an error; a material that
// uses another gets a warning).
bool supportedExtension(const std::string& e) {
  for (const char* k : {"KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_specular",
                        "KHR_materials_ior", "KHR_materials_transmission", "KHR_materials_volume", "KHR_texture_transform",
                        "KHR_mesh_quantization", "KHR_draco_mesh_compression", "EXT_meshopt_compression"})
    if (e == k) return true;
  return false;
}

namespace fs = std::filesystem;


Mat4d localMatrix(const tinygltf::Node& n) {
  Mat4d r;
  if (n.matrix.size() == 16) {  // column-major
    for (int c = 0; c < 4; ++c)
      for (int row = 0; row < 4; ++row) r.m[row][c] = n.matrix[size_t(c * 4 + row)];
    return r;
  }
  Mat4d t, rot, s;
  if (n.translation.size() == 3)
    for (int i = 0; i < 3; ++i) t.m[i][3] = n.translation[size_t(i)];
  if (n.rotation.size() == 4) {
    double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
    double q[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                      {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                      {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rot.m[i][j] = q[i][j];
  }
  if (n.scale.size() == 3)
    for (int i = 0; i < 3; ++i) s.m[i][i] = n.scale[size_t(i)];
  return t * rot * s;
}

struct GltfReader {
  std::string path;
  bool strict = false;
  tinygltf::Model model;
  Scene* scene = nullptr;
  std::vector<std::string>* warnings = nullptr;
  std::map<int, int> materials;             // glTF material -> plc material
  bool tangentWarned = false;
  // (image, kind, uv transform, nearest) -> plc texture
  std::map<std::tuple<int, int, std::array<float, 6>, bool, int, int>, int> textures;
  bool cameraSet = false;

  // A material built a second time (a partial transmission's glass) does not repeat what the
  // first build said.
  bool muted = false;
  void warn(const std::string& what) const {
    if (muted && warnings && std::find(warnings->begin(), warnings->end(), path + ": " + what) != warnings->end()) return;
    if (strict) throw fileError(path, what + " (--strict)");
    if (warnings) warnings->push_back(path + ": " + what);
  }

  // Element i of one of the model's arrays, or the one-line error that says the file refers
  // to a `what` it does not have.
  template <class T>
  const T& at(const std::vector<T>& v, int i, const char* what) const {
    if (i < 0 || size_t(i) >= v.size()) throw fileError(path, "refers to " + std::string(what) + " " + std::to_string(i) + ", which does not exist");
    return v[size_t(i)];
  }

  // A new buffer of `bytes` (decoded data): its index.
  int newBuffer(std::vector<unsigned char> bytes) {
    tinygltf::Buffer b;
    b.data = std::move(bytes);
    model.buffers.push_back(std::move(b));
    return int(model.buffers.size()) - 1;
  }

  // EXT_meshopt_compression: each compressed buffer view is decoded (meshoptimizer's decoders
  // and filters) into a new buffer, and the view pointed at it.
  // Only the views that accessors read are decoded, and all of them together to at most 64
  // times the file's buffers (and 64 MiB): a decompression bomb is a one-line error.
  void decodeMeshopt() {
    std::vector<bool> used(model.bufferViews.size(), false);
    for (const tinygltf::Accessor& a : model.accessors)
      for (int v : {a.bufferView, a.sparse.isSparse ? a.sparse.indices.bufferView : -1, a.sparse.isSparse ? a.sparse.values.bufferView : -1})
        if (v >= 0 && size_t(v) < used.size()) used[size_t(v)] = true;
    size_t sourceBytes = 0, decodedBytes = 0;
    for (const tinygltf::Buffer& b : model.buffers) sourceBytes += b.data.size();
    const size_t budget = std::max(size_t(64) << 20, sourceBytes > (size_t(1) << 40) ? sourceBytes : 64 * sourceBytes);
    for (size_t v = 0; v < model.bufferViews.size(); ++v) {
      auto ext = model.bufferViews[v].extensions.find("EXT_meshopt_compression");
      if (ext == model.bufferViews[v].extensions.end() || !used[v]) continue;
      const tinygltf::Value& e = ext->second;
      const std::string where = "buffer view " + std::to_string(v) + ": EXT_meshopt_compression: ";
      auto integer = [&](const char* k, double def) {
        if (!e.Has(k)) {
          if (def < 0) throw fileError(path, where + "needs " + k);
          return def;
        }
        const tinygltf::Value& x = e.Get(k);
        const double d = x.IsNumber() ? x.GetNumberAsDouble() : -1.0;
        if (!(d >= 0.0) || d > 9e15 || d != std::floor(d)) throw fileError(path, where + k + " must be a non-negative integer");
        return d;
      };
      const double bufferIndex = integer("buffer", -1);
      const int buffer = bufferIndex < double(model.buffers.size()) ? int(bufferIndex) : -1;  // -1: at() says it is none
      const size_t offset = size_t(integer("byteOffset", 0)), length = size_t(integer("byteLength", -1));
      const size_t stride = size_t(integer("byteStride", -1)), count = size_t(integer("count", -1));
      auto text = [&](const char* k, const char* def) {
        return e.Has(k) && e.Get(k).IsString() ? e.Get(k).Get<std::string>() : std::string(def);
      };
      const std::string mode = text("mode", ""), filter = text("filter", "NONE");
      const tinygltf::Buffer& src = at(model.buffers, buffer, "buffer");
      if (!fits(src.data.size(), offset, 0, 1, length)) throw fileError(path, where + "runs past its buffer");
      const bool attributes = mode == "ATTRIBUTES";
      if (attributes ? (stride == 0 || stride > 256 || stride % 4) : (stride != 2 && stride != 4))
        throw fileError(path, where + "byteStride " + std::to_string(stride) + " does not suit mode " + mode);
      if (!attributes && mode != "TRIANGLES" && mode != "INDICES") throw fileError(path, where + "unknown mode '" + mode + "'");
      if (count > (size_t(1) << 30) / stride) throw fileError(path, where + "decodes to more than 1 GiB");
      decodedBytes += count * stride;
      if (decodedBytes > budget)
        throw fileError(path, where + "the compressed views decode to more than 64 times the file's buffers");
      std::vector<unsigned char> out(count * stride);
      const unsigned char* in = src.data.data() + offset;
      int rc = 0;
      if (attributes)
        rc = meshopt_decodeVertexBuffer(out.data(), count, stride, in, length);
      else if (mode == "TRIANGLES")
        rc = count % 3 ? -1 : meshopt_decodeIndexBuffer(out.data(), count, stride, in, length);
      else
        rc = meshopt_decodeIndexSequence(out.data(), count, stride, in, length);
      if (rc != 0) throw fileError(path, where + "the data does not decode");
      if (filter == "OCTAHEDRAL" && attributes && (stride == 4 || stride == 8))
        meshopt_decodeFilterOct(out.data(), count, stride);
      else if (filter == "QUATERNION" && attributes && stride == 8)
        meshopt_decodeFilterQuat(out.data(), count, stride);
      else if (filter == "EXPONENTIAL" && attributes)
        meshopt_decodeFilterExp(out.data(), count, stride);
      else if (filter != "NONE")
        throw fileError(path, where + "filter '" + filter + "' does not suit byteStride " + std::to_string(stride));
      tinygltf::BufferView& bv = model.bufferViews[v];
      bv.buffer = newBuffer(std::move(out));
      bv.byteOffset = 0;
      bv.byteLength = count * stride;
      if (attributes) bv.byteStride = stride;
    }
  }

  // KHR_draco_mesh_compression: each compressed primitive's Draco mesh (draco's decoder) is
  // decoded into new buffers, and the primitive's accessors are pointed at them: its indices as
  // 32-bit integers, its attributes in their accessors' component types, packed.
  void decodeDraco() {
    std::map<int, std::unique_ptr<draco::Mesh>> decoded;  // by buffer view
    std::map<int, int> filled;                             // accessor -> the buffer view it was decoded from
    for (tinygltf::Mesh& mesh : model.meshes)
      for (tinygltf::Primitive& prim : mesh.primitives) {
        auto ext = prim.extensions.find("KHR_draco_mesh_compression");
        if (ext == prim.extensions.end()) continue;
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;  // skipped, with a warning, by mesh()
        const tinygltf::Value& e = ext->second;
        const std::string where = "mesh '" + mesh.name + "': KHR_draco_mesh_compression: ";
        if (!e.Has("bufferView") || !e.Get("bufferView").IsInt() || !e.Has("attributes") || !e.Get("attributes").IsObject())
          throw fileError(path, where + "needs a bufferView and attributes");
        const int view = e.Get("bufferView").GetNumberAsInt();
        auto& dm = decoded[view];
        if (!dm) {
          const size_t length = at(model.bufferViews, view, "buffer view").byteLength;
          size_t stride = length;  // the view as one element
          const unsigned char* data = viewData(view, 0, stride, 1, length, where + "its buffer view runs past its buffer");
          draco::DecoderBuffer in;
          in.Init(reinterpret_cast<const char*>(data), length);
          draco::Decoder decoder;
          auto result = decoder.DecodeMeshFromBuffer(&in);
          if (!result.ok()) throw fileError(path, where + "the mesh does not decode (" + oneLine(result.status().error_msg_string()) + ")");
          dm = std::move(result).value();
        }
        const draco::Mesh& d = *dm;
        // A new packed buffer and its view: the view's index.
        auto addView = [&](std::vector<unsigned char> bytes) {
          tinygltf::BufferView v;
          v.byteLength = bytes.size();
          v.buffer = newBuffer(std::move(bytes));
          model.bufferViews.push_back(v);
          return int(model.bufferViews.size()) - 1;
        };
        // The accessor `i` to fill from this stream: a copy where another stream filled it
        // (primitives may share accessors, each with its own stream).
        auto own = [&](int i) {
          at(model.accessors, i, "accessor");
          auto f = filled.find(i);
          if (f != filled.end() && f->second != view) {
            model.accessors.push_back(model.accessors[size_t(i)]);
            i = int(model.accessors.size()) - 1;
          }
          filled[i] = view;
          return i;
        };
        auto repoint = [&](tinygltf::Accessor& a, int v, size_t count) {
          a.bufferView = v;
          a.byteOffset = 0;
          a.count = count;
          a.sparse.isSparse = false;
        };
        std::vector<unsigned char> idx(size_t(d.num_faces()) * 3 * 4);
        for (draco::FaceIndex f(0); f < d.num_faces(); ++f)
          for (int k = 0; k < 3; ++k) {
            const uint32_t i = d.face(f)[k].value();
            std::memcpy(idx.data() + (size_t(f.value()) * 3 + size_t(k)) * 4, &i, 4);
          }
        if (e.Has("plcIndices")) {  // stashed before tinygltf read the file
          if (!e.Get("plcIndices").IsInt()) throw fileError(path, where + "the primitive's indices are not an accessor");
          prim.indices = e.Get("plcIndices").GetNumberAsInt();
        }
        if (prim.indices < 0) {
          model.accessors.emplace_back();
          prim.indices = int(model.accessors.size()) - 1;
        }
        prim.indices = own(prim.indices);
        tinygltf::Accessor& ia = model.accessors[size_t(prim.indices)];
        ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        ia.type = TINYGLTF_TYPE_SCALAR;
        repoint(ia, addView(std::move(idx)), size_t(d.num_faces()) * 3);
        for (const std::string& name : e.Get("attributes").Keys()) {
          const tinygltf::Value& id = e.Get("attributes").Get(name);
          auto it = prim.attributes.find(name);
          if (!id.IsInt() || it == prim.attributes.end()) throw fileError(path, where + "attribute " + name + " is not the primitive's");
          const draco::PointAttribute* pa = d.GetAttributeByUniqueId(uint32_t(id.GetNumberAsInt()));
          if (!pa) throw fileError(path, where + "the mesh has no attribute " + std::to_string(id.GetNumberAsInt()) + " (" + name + ")");
          it->second = own(it->second);
          tinygltf::Accessor& a = model.accessors[size_t(it->second)];
          const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
          const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
          if (comps <= 0 || comps > 4 || csize <= 0 || pa->num_components() != comps)
            throw fileError(path, where + "attribute " + name + " has " + std::to_string(int(pa->num_components())) + " components, its accessor another number");
          std::vector<unsigned char> bytes(size_t(d.num_points()) * size_t(comps * csize));
          auto put = [&](auto zero) {
            using T = decltype(zero);
            T v[4] = {};
            for (draco::PointIndex i(0); i < d.num_points(); ++i) {
              if (!pa->ConvertValue<T>(pa->mapped_index(i), int8_t(comps), v))
                throw fileError(path, where + "attribute " + name + " does not convert to its accessor's type");
              std::memcpy(bytes.data() + size_t(i.value()) * size_t(comps * csize), v, size_t(comps * csize));
            }
          };
          switch (a.componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: put(float{}); break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: put(uint8_t{}); break;
            case TINYGLTF_COMPONENT_TYPE_BYTE: put(int8_t{}); break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: put(uint16_t{}); break;
            case TINYGLTF_COMPONENT_TYPE_SHORT: put(int16_t{}); break;
            default: throw fileError(path, where + "attribute " + name + ": unsupported component type");
          }
          repoint(a, addView(std::move(bytes)), size_t(d.num_points()));
        }
      }
  }

  // Whether `count` elements of `size` bytes, `stride` apart, from `offset` in a buffer of
  // `bytes` bytes fit in it: without wrapping, whatever the file's numbers.
  static bool fits(size_t bytes, size_t offset, size_t stride, size_t count, size_t size) {
    if (count == 0) return offset <= bytes;
    if (offset > bytes || size > bytes - offset) return false;
    return stride == 0 || count - 1 <= (bytes - offset - size) / stride;
  }

  // The first of `count` elements of `size` bytes in buffer view `view`, from `offset` in it,
  // `stride` apart (0: the view's stride, or packed; set to the one used), once fits() says
  // they lie in its buffer; else the one-line error `fault`.
  const unsigned char* viewData(int view, size_t offset, size_t& stride, size_t count, size_t size, const std::string& fault) const {
    const tinygltf::BufferView& bv = at(model.bufferViews, view, "buffer view");
    const tinygltf::Buffer& buf = at(model.buffers, bv.buffer, "buffer");
    if (!stride) stride = bv.byteStride ? bv.byteStride : size;
    if (bv.byteOffset > buf.data.size() || !fits(buf.data.size() - bv.byteOffset, offset, stride, count, size))
      throw fileError(path, fault);
    return buf.data.data() + bv.byteOffset + offset;
  }

  // An unsigned index of component type `type` (unsigned byte, short or int) at p in k; false
  // for another type.
  static bool unsignedIndex(const unsigned char* p, int type, uint32_t& k) {
    if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      k = *p;
    } else if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      uint16_t u;
      std::memcpy(&u, p, 2);
      k = u;
    } else if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      std::memcpy(&k, p, 4);
    } else {
      return false;
    }
    return true;
  }

  // Element `i` of a float accessor of `n` components (normalized integers too).
  template <int N>
  std::vector<std::array<float, N>> read(int accessor, const char* what, bool alwaysNormalized = false) const {
    if (accessor < 0 || size_t(accessor) >= model.accessors.size()) throw fileError(path, std::string(what) + ": no such accessor");
    const tinygltf::Accessor& a = model.accessors[size_t(accessor)];
    int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (comps != N) throw fileError(path, std::string(what) + ": expected " + std::to_string(N) + " components");
    const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (csize <= 0) throw fileError(path, std::string(what) + ": bad component type");
    const bool normalized = a.normalized || alwaysNormalized;
    const size_t size = size_t(csize * N);
    const std::string past = std::string(what) + ": accessor runs past its buffer";
    auto element = [&](const unsigned char* p) {
      std::array<float, N> e{};
      for (int k = 0; k < N; ++k) {
        const float v = component(p + size_t(csize * k), a.componentType, normalized, what);
        if (!std::isfinite(v)) throw fileError(path, std::string(what) + ": a value is not finite");
        e[size_t(k)] = v;
      }
      return e;
    };
    // Sizes are checked before anything is allocated for them.
    size_t stride = 0;
    const unsigned char* data = a.bufferView >= 0 ? viewData(a.bufferView, a.byteOffset, stride, a.count, size, past) : nullptr;
    if (!data && a.count > (size_t(1) << 24))
      throw fileError(path, std::string(what) + ": an accessor without a buffer view of " + std::to_string(a.count) + " elements");
    if (a.sparse.isSparse && (a.sparse.count < 0 || size_t(a.sparse.count) > a.count))
      throw fileError(path, std::string(what) + ": a sparse accessor's count is past the accessor's");
    std::vector<std::array<float, N>> out(a.count);  // all zeros without a buffer view
    if (data)
      for (size_t i = 0; i < a.count; ++i) out[i] = element(data + stride * i);
    if (a.sparse.isSparse) {
      // Sparse substitution: `count` indices into the accessor, and as many packed values.
      const size_t n = size_t(a.sparse.count);
      const int itype = a.sparse.indices.componentType;
      size_t isize = size_t(std::max(0, tinygltf::GetComponentSizeInBytes(uint32_t(itype))));
      if (isize == 0) throw fileError(path, std::string(what) + ": bad sparse index type");
      const unsigned char* ip = viewData(a.sparse.indices.bufferView, size_t(std::max(0, a.sparse.indices.byteOffset)), isize, n, isize, past);
      std::vector<size_t> slot(n);
      for (size_t i = 0; i < n; ++i) {
        uint32_t k = 0;
        if (!unsignedIndex(ip + isize * i, itype, k)) throw fileError(path, std::string(what) + ": bad sparse index type");
        if (k >= a.count) throw fileError(path, std::string(what) + ": a sparse index is past the accessor's count");
        slot[i] = k;
      }
      size_t vstride = size;
      const unsigned char* vp = viewData(a.sparse.values.bufferView, size_t(std::max(0, a.sparse.values.byteOffset)), vstride, n, size, past);
      for (size_t i = 0; i < n; ++i) out[slot[i]] = element(vp + vstride * i);
    }
    return out;
  }
  // One component of an accessor: a float as it is; an integer normalized (unsigned c / max,
  // signed max(c / max, -1)) where the accessor says so, else its value (KHR_mesh_quantization).
  float component(const unsigned char* p, int type, bool normalized, const char* what) const {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(*p) / 255.f : float(*p);
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const auto c = int8_t(*p);
        return normalized ? std::max(float(c) / 127.f, -1.f) : float(c);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return normalized ? float(u) / 65535.f : float(u);
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t c;
        std::memcpy(&c, p, 2);
        return normalized ? std::max(float(c) / 32767.f, -1.f) : float(c);
      }
      default: throw fileError(path, std::string(what) + ": unsupported component type");
    }
  }
  std::vector<uint32_t> indices(int accessor) const {
    const tinygltf::Accessor& a = at(model.accessors, accessor, "accessor");
    at(model.buffers, at(model.bufferViews, a.bufferView, "buffer view").buffer, "buffer");  // named before the type
    int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (csize <= 0) throw fileError(path, "indices of an unsupported type");
    size_t stride = 0;
    const unsigned char* data = viewData(a.bufferView, a.byteOffset, stride, a.count, size_t(csize), "indices run past their buffer");
    std::vector<uint32_t> out(a.count);
    for (size_t i = 0; i < a.count; ++i)
      if (!unsignedIndex(data + stride * i, a.componentType, out[i])) throw fileError(path, "indices of an unsupported type");
    return out;
  }

  // A material's texture reference (TextureInfo, NormalTextureInfo): its texture, with
  // KHR_texture_transform's offset, rotation and scale and the sampler's nearest filter.
  template <typename Info>
  int texture(const Info& info, int kind) {
    std::array<float, 6> uv = {1.f, 0.f, 0.f, 0.f, 1.f, 0.f};
    int texCoord = info.texCoord;
    auto ext = info.extensions.find("KHR_texture_transform");
    if (ext != info.extensions.end()) {
      const tinygltf::Value& x = ext->second;
      auto pair = [&](const char* k, float def0, float def1) {
        std::array<float, 2> v = {def0, def1};
        if (x.Has(k) && x.Get(k).IsArray() && x.Get(k).ArrayLen() == 2)
          for (int i = 0; i < 2; ++i) v[size_t(i)] = float(x.Get(k).Get(i).GetNumberAsDouble());
        return v;
      };
      std::array<float, 2> o = pair("offset", 0.f, 0.f), sc = pair("scale", 1.f, 1.f);
      float r = x.Has("rotation") ? float(x.Get("rotation").GetNumberAsDouble()) : 0.f;
      if (x.Has("texCoord")) texCoord = x.Get("texCoord").GetNumberAsInt();
      // glTF's uv' = T(offset) R(rotation) S(scale) uv, with v down the image; plc's v = 1 - v.
      float a = std::cos(r) * sc[0], b = std::sin(r) * sc[1], c = -std::sin(r) * sc[0], d = std::cos(r) * sc[1];
      uv = {a, -b, b + o[0], -c, d, 1.f - d - o[1]};
    }
    if (texCoord != 0 && info.index >= 0) warn("texture " + std::to_string(info.index) + ": TEXCOORD_" + std::to_string(texCoord) + " is not read: TEXCOORD_0");
    return texture(info.index, kind, uv);
  }

  // kind 0: colour (sRGB), 1: data (linear), 2: the alpha channel (linear), 3: the red channel
  // (linear)
  int texture(int gltfTexture, int kind, const std::array<float, 6>& uv = {1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) {
    if (gltfTexture < 0 || size_t(gltfTexture) >= model.textures.size()) return -1;
    int src = model.textures[size_t(gltfTexture)].source;
    if (src < 0 || size_t(src) >= model.images.size()) return -1;
    int sampler = model.textures[size_t(gltfTexture)].sampler;
    const bool hasSampler = sampler >= 0 && size_t(sampler) < model.samplers.size();
    bool nearest = hasSampler && model.samplers[size_t(sampler)].magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    // The sampler's wrap modes: REPEAT (the default), MIRRORED_REPEAT, CLAMP_TO_EDGE.
    auto wrapOf = [](int mode) {
      return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? Texture::Wrap::Clamp
             : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? Texture::Wrap::Mirror
                                                             : Texture::Wrap::Repeat;
    };
    Texture::Wrap wrapS = hasSampler ? wrapOf(model.samplers[size_t(sampler)].wrapS) : Texture::Wrap::Repeat;
    Texture::Wrap wrapT = hasSampler ? wrapOf(model.samplers[size_t(sampler)].wrapT) : Texture::Wrap::Repeat;
    auto key = std::make_tuple(src, kind, uv, nearest, int(wrapS), int(wrapT));
    auto it = textures.find(key);
    if (it != textures.end()) return it->second;
    const tinygltf::Image& im = model.images[size_t(src)];
    if (im.width <= 0 || im.height <= 0 || im.image.empty()) {
      warn("image " + std::to_string(src) + " could not be decoded: white");
      return -1;
    }
    Texture t;
    t.width = im.width;
    t.height = im.height;
    int c = im.component, bytes = im.bits / 8;
    auto ch = [&](size_t px, int k) -> float {
      if (k >= c) {
        if (k == 3) return 1.f;
        k = 0;  // grey images
      }
      const unsigned char* p = im.image.data() + (px * size_t(c) + size_t(k)) * size_t(bytes);
      if (bytes == 2) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return float(u) / 65535.f;
      }
      return float(*p) / 255.f;
    };
    for (size_t px = 0; px < size_t(im.width) * size_t(im.height); ++px) {
      RGB v{ch(px, 0), ch(px, 1), ch(px, 2)};
      if (kind == 0) v = RGB{srgbDecode(v.r), srgbDecode(v.g), srgbDecode(v.b)};
      if (kind == 2) v = rgb(ch(px, 3));
      if (kind == 3) v = rgb(ch(px, 0));
      t.texels.push_back(v);
    }
    std::copy(uv.begin(), uv.end(), t.uv);
    t.nearest = nearest;
    t.wrapU = wrapS;
    t.wrapV = wrapT;
    scene->textures.push_back(std::move(t));
    return textures[key] = int(scene->textures.size()) - 1;
  }

  // KHR_materials_transmission's transmissionTexture as a grey texture of its red channel
  // (linear), with its transform; -1 without one.
  int transmissionTexture(const tinygltf::Material& g) {
    auto tr = g.extensions.find("KHR_materials_transmission");
    if (tr == g.extensions.end() || !tr->second.Has("transmissionTexture")) return -1;
    const tinygltf::Value& v = tr->second.Get("transmissionTexture");
    if (!v.IsObject() || !v.Has("index") || !v.Get("index").IsInt()) return -1;
    tinygltf::TextureInfo info;
    info.index = v.Get("index").GetNumberAsInt();
    if (v.Has("texCoord") && v.Get("texCoord").IsInt()) info.texCoord = v.Get("texCoord").GetNumberAsInt();
    if (v.Has("extensions") && v.Get("extensions").IsObject() && v.Get("extensions").Has("KHR_texture_transform"))
      info.extensions["KHR_texture_transform"] = v.Get("extensions").Get("KHR_texture_transform");
    return texture(info, 3);
  }

  // KHR_materials_transmission's factor, in [0, 1] (0 without the extension).
  static float transmissionFactor(const tinygltf::Material& g) {
    auto tr = g.extensions.find("KHR_materials_transmission");
    if (tr == g.extensions.end() || !tr->second.Has("transmissionFactor")) return 0.f;
    return std::clamp(float(tr->second.Get("transmissionFactor").GetNumberAsDouble()), 0.f, 1.f);
  }

  // The scene material of glTF material `index`. A material that transmits is a mixture
  // (Material::mixA, mixB) of itself opaque and itself as glass, the glass drawn with
  // probability (1 - metallic) transmission, as glTF mixes the metal, the dielectric and the
  // dielectric's transmission; the opaque part is a metal with probability metallic over one
  // minus that (so metallic in all). With a metallic-roughness texture, the factor's metallic
  // is rounded (a non-metal's transmission between 0 and 1 still a mixture).
  int material(int index) {
    auto it = materials.find(index);
    if (it != materials.end()) return it->second;
    std::string name;
    float partial = 0.f, opaqueMetallic = -1.f;
    int weightTexture = -1;
    if (index >= 0 && size_t(index) < model.materials.size()) {
      const tinygltf::Material& g = model.materials[size_t(index)];
      const float t = transmissionFactor(g);
      const float metallic = std::clamp(float(g.pbrMetallicRoughness.metallicFactor), 0.f, 1.f);
      // transmissionTexture: the factor times its red channel, per point (the mixture's weight).
      if (t > 0.f && metallic < 1.f) weightTexture = transmissionTexture(g);
      const float mean = weightTexture >= 0 ? scene->textures[size_t(weightTexture)].mean().r : 1.f;
      if (g.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0 || metallic == 0.f) {
        if (t > 0.f && (t < 1.f || weightTexture >= 0) && metallic < 0.5f) partial = t;
      } else if (t > 0.f && metallic < 1.f) {
        partial = (1.f - metallic) * t;
        opaqueMetallic = metallic / (1.f - partial * mean);
        if (weightTexture >= 0)
          warn("material '" + g.name + "': with a fractional metallic and a transmissionTexture, the opaque part's metal share is taken at the texture's mean");
      }
      if (!(partial > 0.f)) weightTexture = -1;
    }
    Material m = build(index, name, partial > 0.f ? 0 : -1, opaqueMetallic);
    if (partial > 0.f) {
      std::string same;
      muted = true;
      Material glass = build(index, same, 1, 0.f);
      muted = false;
      Material mix = m;  // the shape's emission and opacity
      const int opaque = int(scene->materials.size());
      scene->materials.push_back(m);
      scene->materialNames.push_back(name + " (opaque)");
      scene->materials.push_back(glass);
      scene->materialNames.push_back(name + " (transmitting)");
      mix.mixOf(opaque, m, opaque + 1, glass, partial);  // one level deep
      mix.mixWeightTexture = weightTexture;
      m = mix;
    }
    int idx = int(scene->materials.size());
    scene->materials.push_back(m);
    scene->materialNames.push_back(name);
    materials[index] = idx;
    return idx;
  }

  // glTF's metallic-roughness material on plc's BSDFs: metallic 1 a rough conductor whose
  // normal-incidence reflectance is the base colour (a real index giving that F0), metallic 0
  // rough plastic (index 1.5: glTF's F0 of 0.04) over the base colour, its coat scaled by
  // KHR_materials_specular (0: Lambertian); alpha = roughness^2 (GGX). Between, glTF's mix of
  // the two: each point is the metal with probability metallic. With a metallic-roughness
  // texture, a metal's base colour texture or a fractional metallic, the choice and the
  // roughness are made per point (Material::metallicRoughness). Normal maps; MASK is a cutoff.
  // This for glTF material `index` (glTF's default where there is none), its name in `name`;
  // `transmissionOverride` 0 or 1 overrides KHR_materials_transmission's factor (-1: the
  // factor, rounded at 0.5), and `metallicOverride` in [0, 1] the metallic factor (negative:
  // the factor).
  Material build(int index, std::string& name, int transmissionOverride, float metallicOverride = -1.f) {
    Material m;
    m.kd = rgb(1.f);
    m.type = BsdfType::Plastic;
    m.distribution = Microfacet::GGX;
    m.eta = 1.5f;
    m.ks = rgb(1.f);
    m.alpha = 1.f;
    name = "(glTF default)";
    if (index < 0 || size_t(index) >= model.materials.size()) {
      // glTF's default material: base colour 1, metallic 1, roughness 1 (a rough white metal).
      m.type = BsdfType::Conductor;
      m.etaC = etaForReflectance(rgb(1.f));
      m.kC = RGB{};
      m.ks = rgb(1.f);
      m.kd = rgb(1.f);  // the base colour (a metal's reflectance where it is read per point)
      m.alpha = alphaFromRoughness(1.f);
      m.roughness = 1.f;
    } else {
      const tinygltf::Material& g = model.materials[size_t(index)];
      name = g.name.empty() ? "(glTF material " + std::to_string(index) + ")" : g.name;
      const auto& pbr = g.pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() != 4) throw fileError(path, "material '" + name + "': baseColorFactor needs 4 numbers");
      if (g.emissiveFactor.size() != 3) throw fileError(path, "material '" + name + "': emissiveFactor needs 3 numbers");
      RGB base{float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2])};
      base = rgbMin(base, 1.f);
      int baseTex = texture(pbr.baseColorTexture, 0);
      float metallic = metallicOverride >= 0.f ? metallicOverride : float(pbr.metallicFactor), rough = float(pbr.roughnessFactor);
      int mrTex = pbr.metallicRoughnessTexture.index;
      m.alpha = alphaFromRoughness(rough);
      m.roughness = rough;  // for a per-point material (textures, or vertex colours on a metal)
      // The non-metal: rough plastic over the base colour; KHR_materials_specular's factor
      // scales the coat, and 0 leaves a Lambertian base.
      m.kd = base;
      m.kdTexture = baseTex;
      auto spec = g.extensions.find("KHR_materials_specular");
      if (spec != g.extensions.end() && (spec->second.Has("specularFactor") || spec->second.Has("specularColorFactor"))) {
        // The factor and the colour factor (each 1 by default) scale the coat; 0 leaves the base.
        float k = spec->second.Has("specularFactor")
                      ? std::clamp(float(spec->second.Get("specularFactor").GetNumberAsDouble()), 0.f, 1.f)
                      : 1.f;
        RGB color = rgb(1.f);
        if (spec->second.Has("specularColorFactor")) {
          const tinygltf::Value& c = spec->second.Get("specularColorFactor");
          if (!c.IsArray() || c.ArrayLen() != 3) throw fileError(path, "material '" + name + "': specularColorFactor needs 3 numbers");
          for (int i = 0; i < 3; ++i) color[i] = std::clamp(float(c.Get(i).GetNumberAsDouble()), 0.f, 1.f);
        }
        m.ks = color * k;
        if (isBlack(m.ks)) {
          m.type = BsdfType::Phong;
          m.ks = RGB{};
        }
      }
      // Glass or not is decided by metallic rounded (a transmitting material's metallic is
      // rounded); otherwise a metallic between 0 and 1 is the probability of a metal, drawn per
      // point (Material::metallicRoughness).
      bool metal = metallic >= 0.5f;
      const bool fractional = metallic > 0.f && metallic < 1.f;
      // KHR_materials_ior: the non-metal's index (its coat's Fresnel, glass's refraction).
      auto iorExt = g.extensions.find("KHR_materials_ior");
      if (iorExt != g.extensions.end() && iorExt->second.Has("ior")) {
        float ior = float(iorExt->second.Get("ior").GetNumberAsDouble());
        if (ior == 0.f) {
          // The extension's compatibility value: a Fresnel reflectance of 1, which no index gives.
          warn("material '" + name + "': KHR_materials_ior's ior 0 (full reflectance) is read as 10");
          ior = 10.f;
        }
        if (!(ior >= 1.f && ior <= 10.f)) throw fileError(path, "material '" + name + "': KHR_materials_ior's ior must be 0 or in [1, 10]");
        m.eta = ior;
      }
      // KHR_materials_transmission: a non-metal that transmits is glass, its transmission
      // tinted by the base colour; solid (KHR_materials_volume with a thickness) it refracts,
      // smooth or rough; thin-walled (the extension's default) a thin sheet.
      float transmission = transmissionFactor(g);
      auto trExt = g.extensions.find("KHR_materials_transmission");
      if (trExt != g.extensions.end()) {
        if (transmission > 0.f && transmission < 1.f && transmissionOverride < 0)
          warn("material '" + name + "': transmission " + std::to_string(transmission) + " is read as " + (transmission >= 0.5f ? "1" : "0"));
      }
      if (transmissionOverride >= 0) transmission = float(transmissionOverride);
      // A transmitting material with a metallic-roughness texture: glass or not by the
      // texture's mean metallic, and its roughness the mean's (plc's glass has one of each).
      bool glassMeans = false;
      if (transmission >= 0.5f && mrTex >= 0) {
        const size_t before = scene->textures.size();
        int mr = texture(pbr.metallicRoughnessTexture, 1);
        if (mr >= 0) {
          const RGB mean = scene->textures[size_t(mr)].mean();
          metal = metallic * mean.b >= 0.5f;
          if (!metal) {
            m.alpha = alphaFromRoughness(rough * mean.g);
            glassMeans = true;
          }
          // Read for its means only if the material is glass: then not kept.
          if (!metal && scene->textures.size() > before) {
            scene->textures.resize(before);
            for (auto it = textures.begin(); it != textures.end();)
              it = it->second >= int(before) ? textures.erase(it) : std::next(it);
          }
        }
      }
      auto volExt = g.extensions.find("KHR_materials_volume");
      bool solid = volExt != g.extensions.end() && volExt->second.Has("thicknessFactor") &&
                   volExt->second.Get("thicknessFactor").GetNumberAsDouble() > 0.0;
      if (solid && (volExt->second.Has("attenuationDistance") || volExt->second.Has("attenuationColor")))
        warn("material '" + name + "': KHR_materials_volume's attenuation is ignored (no absorption inside)");
      if (!metal && transmission >= 0.5f) {
        if (mrTex >= 0)
          warn("material '" + name + "': glass takes its metallic-roughness texture's means" +
               std::string(glassMeans ? "" : " (the texture could not be read: the factors)"));
        m.kt = base;
        m.kdTexture = -1;
        if (baseTex >= 0) warn("material '" + name + "': glass ignores its base colour texture (the factor tints it)");
        m.kd = RGB{};
        if (m.type == BsdfType::Phong) m.ks = RGB{};  // KHR_materials_specular 0: no reflection
        if (!solid) {
          m.type = BsdfType::ThinDielectric;
          if (m.alpha > 0.f) warn("material '" + name + "': a thin-walled glass is smooth in plc (its roughness is ignored)");
          m.alpha = 0.f;
        } else {
          m.type = m.alpha > 0.f && m.eta > 1.f ? BsdfType::RoughDielectric : BsdfType::Dielectric;
          if (m.type == BsdfType::Dielectric) m.alpha = 0.f;
        }
      } else if (mrTex >= 0 || (metal && baseTex >= 0) || (fractional && transmission < 0.5f)) {
        // Textures or a fractional metallic: metal or not, and the roughness, are read per point.
        m.metallicRoughness = true;
        m.metallic = metallic;
        m.roughness = rough;
        int mr = texture(pbr.metallicRoughnessTexture, 1);  // -1 without one
        m.metallicTexture = metallic > 0.f ? mr : -1;
        m.roughnessTexture = rough > 0.f ? mr : -1;
      } else if (metal) {
        // A conductor whose normal-incidence reflectance is the base colour: a real index
        // giving that F0, k = 0.
        m.type = BsdfType::Conductor;
        m.etaC = etaForReflectance(base);
        m.kC = RGB{};
        m.ks = rgb(1.f);
        m.kdTexture = -1;
      }
      RGB e{float(g.emissiveFactor[0]), float(g.emissiveFactor[1]), float(g.emissiveFactor[2])};
      auto ext = g.extensions.find("KHR_materials_emissive_strength");
      if (ext != g.extensions.end() && ext->second.Has("emissiveStrength"))
        e = e * float(ext->second.Get("emissiveStrength").GetNumberAsDouble());
      m.ke = e;
      m.keTexture = isBlack(e) ? -1 : texture(g.emissiveTexture, 0);
      if (g.occlusionTexture.index >= 0) warn("material '" + name + "': occlusionTexture is ignored (plc computes the occlusion)");
      if (g.normalTexture.index >= 0) {
        m.normalTexture = texture(g.normalTexture, 1);
        m.normalScale = float(g.normalTexture.scale);
      }
      if (g.alphaMode == "MASK" || g.alphaMode == "BLEND") {
        m.opacity = float(pbr.baseColorFactor[3]);
        m.opacityTexture = texture(pbr.baseColorTexture, 2);
        if (g.alphaMode == "MASK") m.opacityCutoff = float(g.alphaCutoff);
      }
      m.twoSided = true;  // glTF's doubleSided is about culling; plc reflects on both sides
      for (const auto& [k, v] : g.extensions)
        if (!supportedExtension(k)) warn("material '" + name + "': extension " + k + " is not supported");
    }
    return m;
  }

  void mesh(const tinygltf::Mesh& mesh, const Mat4d& w) {
    for (const tinygltf::Primitive& p : mesh.primitives) {
      if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) {
        warn("mesh '" + mesh.name + "': a primitive that is not triangles is skipped");
        continue;
      }
      auto pos = p.attributes.find("POSITION");
      if (pos == p.attributes.end()) continue;
      auto P = read<3>(pos->second, "POSITION");
      std::vector<std::array<float, 3>> N;
      std::vector<std::array<float, 2>> T;
      if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end()) N = read<3>(it->second, "NORMAL");
      if (auto it = p.attributes.find("TEXCOORD_0"); it != p.attributes.end()) T = read<2>(it->second, "TEXCOORD_0");
      // COLOR_0: RGB or RGBA (the alpha is not used), multiplying the base colour.
      std::vector<std::array<float, 3>> C;
      if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
        const tinygltf::Accessor& a = at(model.accessors, it->second, "accessor");
        if (a.type == TINYGLTF_TYPE_VEC4) {
          for (const auto& c : read<4>(it->second, "COLOR_0", true)) C.push_back({c[0], c[1], c[2]});
        } else {
          C = read<3>(it->second, "COLOR_0", true);  // colours are normalized
        }
        if (C.size() != P.size()) throw fileError(path, "mesh '" + mesh.name + "': COLOR_0 has " + std::to_string(C.size()) +
                                                                " values for " + std::to_string(P.size()) + " vertices");
        // The corners before this primitive's are white.
        scene->cornerColors.resize(3 * scene->triangleCount(), rgb(1.f));
      }
      std::vector<uint32_t> idx;
      if (p.indices >= 0) {
        idx = indices(p.indices);
      } else {
        idx.resize(P.size());
        for (size_t i = 0; i < idx.size(); ++i) idx[i] = uint32_t(i);
      }
      int mat = material(p.material);
      if (!C.empty()) {
        // A metal's reflectance is its base colour, which the vertex colours vary: read per point.
        // On a mixture (a partial transmission), its metal component's.
        auto perPoint = [](Material& m) {
          if (m.type == BsdfType::Conductor && !m.metallicRoughness) {
            m.metallicRoughness = true;
            m.metallic = 1.f;
            m.metallicTexture = m.roughnessTexture = -1;
          }
        };
        perPoint(scene->materials[size_t(mat)]);
        forEachComponent(scene->materials, scene->materials[size_t(mat)], perPoint);
      }
      if (p.attributes.count("TANGENT") && scene->materials[size_t(mat)].normalTexture >= 0 && !tangentWarned) {
        warn("mesh '" + mesh.name + "': TANGENT is not read: normal maps use tangents from the texture coordinates");
        tangentWarned = true;
      }
      bool flip = w.det3() < 0;  // a mirroring transform keeps counter-clockwise fronts
      uint32_t base = uint32_t(scene->positions.size());
      for (const auto& v : P) scene->positions.push_back(w.point(Vec3f{v[0], v[1], v[2]}));
      for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        uint32_t c[3] = {idx[t], idx[t + 1], idx[t + 2]};
        if (flip) std::swap(c[1], c[2]);
        bool ok = true;
        for (uint32_t k : c) ok &= k < P.size();
        if (!ok) throw fileError(path, "mesh '" + (mesh.name.empty() ? std::string("(unnamed)") : mesh.name) + "': an index refers to no vertex");
        Vec3f a = scene->positions[base + c[0]], b = scene->positions[base + c[1]], d = scene->positions[base + c[2]];
        if (!(length(cross(b - a, d - a)) > 0.f)) continue;
        for (uint32_t k : c) {
          scene->indices.push_back(base + k);
          scene->cornerNormals.push_back(N.size() == P.size() ? w.normal(Vec3f{N[k][0], N[k][1], N[k][2]}) : Vec3f{});
          // glTF's v runs down the image; plc's (OBJ's) up.
          scene->cornerUVs.push_back(T.size() == P.size() ? Vec2f{T[k][0], 1.f - T[k][1]} : Vec2f{});
          if (!C.empty())
            scene->cornerColors.push_back(RGB{std::clamp(C[k][0], 0.f, 1.f), std::clamp(C[k][1], 0.f, 1.f), std::clamp(C[k][2], 0.f, 1.f)});
        }
        scene->triMaterial.push_back(mat);
      }
    }
  }

  void node(int index, const Mat4d& parent, bool all, int depth) {
    if (depth > 256) throw fileError(path, "the node hierarchy is too deep (a cycle?)");
    const tinygltf::Node& n = at(model.nodes, index, "node");
    Mat4d w = parent * localMatrix(n);
    if (n.mesh >= 0) mesh(at(model.meshes, n.mesh, "mesh"), w);
    if (all && n.camera >= 0 && !cameraSet) {
      const tinygltf::Camera& c = at(model.cameras, n.camera, "camera");
      if (c.type == "perspective" && c.perspective.yfov > 0) {
        double aspect = c.perspective.aspectRatio > 0 ? c.perspective.aspectRatio : 16.0 / 9.0;
        int width = 960, height = std::max(1, int(std::lround(width / aspect)));
        Vec3f eye = w.point(Vec3f{}), fwd = normalize(w.vector(Vec3f{0, 0, -1})), up = normalize(w.vector(Vec3f{0, 1, 0}));
        scene->camera = Camera::lookAt(eye, eye + fwd, up, float(c.perspective.yfov * 180.0 / M_PI), width, height);
        cameraSet = true;
      } else {
        warn("camera '" + c.name + "': only perspective cameras are supported");
      }
    }
    if (all) {
      auto ext = n.extensions.find("KHR_lights_punctual");
      if (ext != n.extensions.end() && ext->second.Has("light")) {
        int li = ext->second.Get("light").GetNumberAsInt();
        if (li < 0 || size_t(li) >= model.lights.size()) throw fileError(path, "a node refers to no light");
        const tinygltf::Light& l = model.lights[size_t(li)];
        RGB color = l.color.size() == 3 ? RGB{float(l.color[0]), float(l.color[1]), float(l.color[2])} : rgb(1.f);
        // Photometric to radiometric: 683 lm/W (as Blender's exporter).
        RGB power = color * float(l.intensity / 683.0);
        Vec3f pos = w.point(Vec3f{}), dir = normalize(w.vector(Vec3f{0, 0, -1}));
        if (l.type == "point") {
          scene->pointLights.push_back({pos, power});
        } else if (l.type == "spot") {
          float outer = float(l.spot.outerConeAngle);
          scene->pointLights.push_back(PointLight::spot(pos, power, dir, outer, std::min(float(l.spot.innerConeAngle), outer)));
        } else if (l.type == "directional") {
          scene->directionalLights.push_back({dir, power});
        } else {
          warn("light type '" + l.type + "' is not supported");
        }
        if (l.range > 0) warn("light '" + l.name + "': range is not supported: ignored");
      }
    }
    for (int c : n.children) node(c, w, all, depth + 1);
  }
};

// What tinygltf refuses in compressed files, changed before it reads them (false where there
// is nothing to change):
// - a Draco primitive's indices, whose accessor has no buffer view until the mesh is decoded
//   (tinygltf is built without its Draco decoder): moved into the extension's object
//   ("plcIndices"), where decodeDraco takes them from;
// - EXT_meshopt_compression's fallback buffers, which may have no data and are never read:
//   given one byte (their views are decoded into new buffers).
bool stashForTinygltf(nlohmann::json& j) {
  bool any = false;
  if (!j.is_object()) return false;
  if (j.contains("buffers") && j["buffers"].is_array())
    for (auto& b : j["buffers"]) {
      if (!b.is_object() || !b.contains("extensions") || !b["extensions"].is_object()) continue;
      auto& e = b["extensions"];
      if (!e.contains("EXT_meshopt_compression") || !e["EXT_meshopt_compression"].is_object()) continue;
      const auto& x = e["EXT_meshopt_compression"];
      if (!x.contains("fallback") || x["fallback"] != true) continue;  // only compressed views read it
      b["uri"] = "data:application/octet-stream;base64,AA==";  // one byte: tinygltf refuses none
      b["byteLength"] = 1;
      any = true;
    }
  if (!j.contains("meshes") || !j["meshes"].is_array()) return any;
  for (auto& m : j["meshes"]) {
    if (!m.is_object() || !m.contains("primitives") || !m["primitives"].is_array()) continue;
    for (auto& p : m["primitives"]) {
      if (!p.is_object() || !p.contains("indices") || !p.contains("extensions") || !p["extensions"].is_object()) continue;
      auto& e = p["extensions"];
      if (!e.contains("KHR_draco_mesh_compression") || !e["KHR_draco_mesh_compression"].is_object()) continue;
      e["KHR_draco_mesh_compression"]["plcIndices"] = p["indices"];
      p.erase("indices");
      any = true;
    }
  }
  return any;
}

// The file's bytes changed as stashForTinygltf says, or empty where nothing needs it: a .gltf's
// JSON, or a .glb with its JSON chunk rewritten.
std::string stashedForTinygltf(const std::string& path, bool binary) {
  std::ifstream f(path, std::ios::binary);
  auto mentions = [](const std::string& text) {
    return text.find("KHR_draco_mesh_compression") != std::string::npos || text.find("EXT_meshopt_compression") != std::string::npos;
  };
  if (binary) {  // the JSON chunk alone first: most files need nothing, and their BIN is not read twice
    char head[20];
    if (!f.read(head, 20)) return {};
    uint32_t n;
    std::memcpy(&n, head + 12, 4);
    std::string json(std::min<size_t>(n, size_t(1) << 30), '\0');
    if (!f.read(json.data(), std::streamsize(json.size())) || !mentions(json)) return {};
    f.clear();
    f.seekg(0);
  }
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (!binary && !mentions(bytes)) return {};  // a .glb's JSON chunk was looked at above
  size_t begin = 0, length = bytes.size();
  if (binary) {  // header (magic, version, length), then the JSON chunk (length, type, data)
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0 || bytes.compare(16, 4, "JSON") != 0) return {};
    uint32_t n;
    std::memcpy(&n, bytes.data() + 12, 4);
    if (n > bytes.size() - 20) return {};
    begin = 20;
    length = n;
  }
  nlohmann::json j = nlohmann::json::parse(bytes.begin() + long(begin), bytes.begin() + long(begin + length), nullptr, false);
  if (j.is_discarded() || !stashForTinygltf(j)) return {};
  std::string text = j.dump();
  if (!binary) return text;
  while (text.size() % 4) text += ' ';
  std::string out = bytes.substr(0, 12);
  const uint32_t n = uint32_t(text.size()), total = uint32_t(20 + text.size() + (bytes.size() - begin - length));
  std::memcpy(out.data() + 8, &total, 4);
  out.append(reinterpret_cast<const char*>(&n), 4);
  out += "JSON";
  out += text;
  out += bytes.substr(begin + length);
  return out;
}

void readGltf(GltfReader& r, bool all) {
  std::string err, warn;
  tinygltf::TinyGLTF loader;
  // An image stb cannot decode (WebP, KTX2: often an optional extension's, beside a PNG
  // fallback that the texture's source names) is left empty, with a warning, instead of
  // failing the whole file: a texture that uses it is white ("could not be decoded").
  loader.SetImageLoader(
      [](tinygltf::Image* image, const int index, std::string* err, std::string* warn, int w, int h,
         const unsigned char* bytes, int size, void* user) {
        std::string e;
        if (tinygltf::LoadImageData(image, index, &e, warn, w, h, bytes, size, user)) return true;
        image->width = image->height = 0;  // texture() warns where it is used
        image->image.clear();
        (void)err;
        return true;
      },
      nullptr);
  const bool binary = lowerExtension(r.path) == ".glb";
  const std::string stashed = stashedForTinygltf(r.path, binary);
  const std::string dir = fs::path(r.path).parent_path().string();
  bool ok = !stashed.empty()
                ? (binary ? loader.LoadBinaryFromMemory(&r.model, &err, &warn, reinterpret_cast<const unsigned char*>(stashed.data()),
                                                        unsigned(stashed.size()), dir)
                          : loader.LoadASCIIFromString(&r.model, &err, &warn, stashed.data(), unsigned(stashed.size()), dir))
            : binary ? loader.LoadBinaryFromFile(&r.model, &err, &warn, r.path)
                     : loader.LoadASCIIFromFile(&r.model, &err, &warn, r.path);
  if (!ok) throw fileError(r.path, "invalid glTF: " + oneLine(err.empty() ? warn : err));
  if (!warn.empty()) r.warn(oneLine(warn));
  for (const std::string& e : r.model.extensionsRequired)
    if (!supportedExtension(e))
      throw fileError(r.path, "requires extension " + e + ", which plc does not support");
  r.decodeMeshopt();
  r.decodeDraco();
  int sceneIndex = r.model.defaultScene >= 0 ? r.model.defaultScene : 0;
  if (r.model.scenes.empty()) {
    for (size_t i = 0; i < r.model.nodes.size(); ++i) r.node(int(i), Mat4d{}, all, 0);
  } else {
    for (int n : r.at(r.model.scenes, sceneIndex, "scene").nodes) r.node(n, Mat4d{}, all, 0);
  }
}

}  // namespace

void appendGltf(Scene& scene, const std::string& path, std::vector<std::string>* warnings) {
  GltfReader r;
  r.path = path;
  r.scene = &scene;
  r.warnings = warnings;
  readGltf(r, false);
}

LoadedScene loadGltfScene(const std::string& path, bool strict) {
  if (fs::is_directory(path)) throw fileError(path, "is a directory, expected a scene file");
  if (!fs::exists(path)) throw fileError(path, "cannot open: no such file");
  LoadedScene out;
  out.files.push_back(path);
  Scene& s = out.scene;
  s.sourcePath = path;
  s.camera = Camera::lookAt(Vec3f{0, 0, 5}, Vec3f{0, 0, 0}, Vec3f{0, 1, 0}, 40.f, 960, 540);
  GltfReader r;
  r.path = path;
  r.strict = strict;
  r.scene = &s;
  r.warnings = &out.warnings;
  readGltf(r, true);
  if (s.triangleCount() == 0) throw fileError(path, "no triangles");
  if (!r.cameraSet) {
    // As glTF viewers do: from +z (glTF's front), toward the centre of the bounds, far enough
    // that their sphere fits the 40-degree vertical field (the narrower of a 16:9 film's).
    Bounds3f b;
    for (const Vec3f& p : s.positions) b.expand(p);
    Vec3f c = (b.lo + b.hi) * 0.5f;
    float radius = std::max(0.5f * b.diagonal(), 1e-6f);
    float d = radius / std::sin(20.f * kPi / 180.f);
    if (isFinite(c) && std::isfinite(d) && std::isfinite(c.z + d)) {
      s.camera = Camera::lookAt(c + Vec3f{0, 0, d}, c, Vec3f{0, 1, 0}, 40.f, 960, 540);
      out.warnings.push_back(path + ": no perspective camera: one on +z framing the scene's bounds");
    } else {
      out.warnings.push_back(path + ": no perspective camera, and bounds too large to frame: one at (0, 0, 5) looking at the origin");
    }
  }
  s.finalize();
  if (s.lights.empty()) {
    if (strict) throw fileError(path, "scene has no lights (no emissive material or KHR_lights_punctual light; --strict)");
    // Most models come without lights (viewers light them with an environment): a uniform
    // white sky of radiance 1, as a studio's.
    s.hasEnvironment = true;
    s.environment.radiance = rgb(1.f);
    s.finalize();
    out.warnings.push_back(path + ": no lights (no emissive material or KHR_lights_punctual light): a uniform sky of radiance 1");
  }
  return out;
}

}  // namespace plc
