// OBJ/MTL loading. tinyobjloader parses the geometry; before it, a strict pass over the
// OBJ lines and our own MTL parser reject what tinyobjloader would silently accept
// (garbage lines, out-of-range indices, unknown or unsupported material keys).
#include <stb_image.h>
#include <tiny_obj_loader.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"
#include "image/image_io.h"
#include "scene/scene_loader.h"

namespace plc {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> splitWs(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> out;
  std::string tok;
  while (ss >> tok) out.push_back(tok);
  return out;
}

bool parseFloatToken(const std::string& s, float& v) {
  char* end = nullptr;
  errno = 0;
  v = std::strtof(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && errno != ERANGE && std::isfinite(v);
}

// Calls fn(lineNo, tokens, line) for every line with a statement (not blank, not a comment).
template <typename Fn>
void forEachStatement(const std::string& text, Fn fn) {
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> toks = splitWs(line);
    if (toks.empty() || toks[0][0] == '#') continue;
    fn(lineNo, toks, line);
  }
}

std::string readTextFile(const std::string& path) {
  if (fs::is_directory(path)) throw fileError(path, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct ObjRefs {
  std::vector<std::string> mtllibs;
  std::vector<std::pair<std::string, int>> usemtl;  // name, line
};

// Strict line check of an OBJ file; returns the files and materials it names.
ObjRefs validateObj(const std::string& path, const std::string& text) {
  ObjRefs refs;
  std::vector<std::string>& mtllibs = refs.mtllibs;
  size_t faces = 0;
  forEachStatement(text, [&](int lineNo, const std::vector<std::string>& toks, const std::string& line) {
    const std::string& k = toks[0];
    auto where = [&](const std::string& what) { return fileError(path, "line " + std::to_string(lineNo) + ": " + what); };
    if (k == "v" || k == "vn" || k == "vt") {
      size_t need = k == "vt" ? 2 : 3;
      if (toks.size() < need + 1) throw where("'" + k + "' needs " + std::to_string(need) + " numbers");
      for (size_t i = 1; i < toks.size(); ++i) {
        float v;
        if (!parseFloatToken(toks[i], v)) throw where("'" + toks[i] + "' is not a finite number");
      }
    } else if (k == "f") {
      if (toks.size() < 4) throw where("a face needs at least 3 vertices");
      for (size_t i = 1; i < toks.size(); ++i) {
        // v, v/vt, v//vn or v/vt/vn with non-zero integers.
        std::string t = toks[i];
        int parts = 0;
        size_t pos = 0;
        while (true) {
          size_t slash = t.find('/', pos);
          std::string part = t.substr(pos, slash == std::string::npos ? std::string::npos : slash - pos);
          if (!(part.empty() && parts > 0)) {
            char* end = nullptr;
            long idx = std::strtol(part.c_str(), &end, 10);
            if (part.empty() || *end != '\0' || idx == 0) throw where("bad face vertex '" + t + "'");
          }
          ++parts;
          if (slash == std::string::npos) break;
          pos = slash + 1;
        }
        if (parts > 3) throw where("bad face vertex '" + t + "'");
      }
      ++faces;
    } else if (k == "mtllib") {
      if (toks.size() < 2) throw where("mtllib needs a file name");
      // A file name may contain spaces: take the rest of the line.
      std::string rest = line.substr(line.find("mtllib") + 6);
      rest.erase(0, rest.find_first_not_of(" \t"));
      rest.erase(rest.find_last_not_of(" \t") + 1);
      mtllibs.push_back(rest);
    } else if (k == "usemtl") {
      if (toks.size() < 2) throw where("usemtl needs a material name");
      refs.usemtl.push_back({toks[1], lineNo});
    } else if (k == "o" || k == "g" || k == "s" || k == "l" || k == "p" || k == "vp") {
      // Accepted; lines and points carry no surface and are ignored.
    } else {
      throw where("unknown statement '" + k + "'");
    }
  });
  if (faces == 0) throw fileError(path, "no faces (an OBJ mesh needs at least one 'f' line)");
  return refs;
}

struct MtlEntry {
  Material material;
  std::string texturePath;  // map_Kd, resolved
  std::string emissionPath, opacityPath, bumpPath;  // map_Ke, map_d, bump (or map_bump)
};

// Our own MTL parser: every key is known or an error that names it.
std::map<std::string, MtlEntry> parseMtl(const std::string& path) {
  std::string text = readTextFile(path);
  std::map<std::string, MtlEntry> out;
  MtlEntry* cur = nullptr;
  forEachStatement(text, [&](int lineNo, const std::vector<std::string>& toks, const std::string&) {
    const std::string& k = toks[0];
    auto where = [&](const std::string& what) { return fileError(path, "line " + std::to_string(lineNo) + ": " + what); };
    auto numbers = [&](size_t minCount, size_t maxCount) {
      if (toks.size() - 1 < minCount || toks.size() - 1 > maxCount)
        throw where("'" + k + "' needs " + std::to_string(minCount) + (maxCount > minCount ? " to " + std::to_string(maxCount) : "") + " numbers");
      std::vector<float> v;
      for (size_t i = 1; i < toks.size(); ++i) {
        float f;
        if (!parseFloatToken(toks[i], f)) throw where("'" + toks[i] + "' is not a finite number");
        if (f < 0.f) throw where("'" + k + "' must not be negative");
        v.push_back(f);
      }
      return v;
    };
    auto color = [&]() {
      auto v = numbers(1, 3);
      return v.size() == 1 ? rgb(v[0]) : (v.size() == 3 ? RGB{v[0], v[1], v[2]} : throw where("'" + k + "' needs 1 or 3 numbers"));
    };
    if (k == "newmtl") {
      if (toks.size() < 2) throw where("newmtl needs a name");
      cur = &out[toks[1]];
      cur->material.kd = rgb(0.5f);  // pbrt's default diffuse, replaced by Kd when present
    } else if (!cur) {
      throw where("'" + k + "' before any newmtl");
    } else if (k == "Kd") {
      cur->material.kd = color();
    } else if (k == "Ks") {
      cur->material.ks = color();
    } else if (k == "Ke") {
      cur->material.ke = color();
    } else if (k == "Ns") {
      cur->material.ns = numbers(1, 1)[0];
    } else if (k == "map_Kd" || k == "map_Ke" || k == "map_d") {
      if (toks.size() < 2) throw where(k + " needs a file name");
      if (toks.size() > 2) throw where(k + " options are not supported ('" + toks[1] + "')");
      std::string file = (fs::path(path).parent_path() / toks[1]).string();
      (k == "map_Kd" ? cur->texturePath : k == "map_Ke" ? cur->emissionPath : cur->opacityPath) = file;
    } else if (k == "bump" || k == "map_bump") {
      // bump [-bm scale] file
      size_t i = 1;
      if (toks.size() == 4 && toks[1] == "-bm") {
        if (!parseFloatToken(toks[2], cur->material.bumpScale)) throw where("'" + toks[2] + "' is not a finite number");
        i = 3;
      }
      if (toks.size() != i + 1) throw where(k + " takes [-bm scale] and a file name");
      cur->bumpPath = (fs::path(path).parent_path() / toks[i]).string();
    } else if (k == "d" || k == "Tr") {
      // Opacity ("dissolve"), or its complement.
      float v = numbers(1, 1)[0];
      if (v > 1.f) throw where("'" + k + "' must be between 0 and 1");
      cur->material.opacity = k == "d" ? v : 1.f - v;
    } else if (k == "Ka" || k == "Ni" || k == "illum") {
      numbers(1, 3);  // ambient, index of refraction and illumination model carry no meaning here
    } else {
      throw where("unknown material key '" + k + "'");
    }
  });
  for (auto& [name, e] : out) {
    if (e.material.ns > 1e6f) throw fileError(path, "material '" + name + "': Ns is absurdly large");
    float maxAlbedo = maxComponent(e.material.kd + e.material.ks);
    if (maxAlbedo > 1.f)
      throw fileError(path, "material '" + name + "': Kd + Ks exceeds 1 (the surface would create energy)");
  }
  return out;
}

}  // namespace

void loadTexture(const std::string& mtlPath, const std::string& texPath, Texture& tex, bool srgb) {
  std::string ext = lowerExtension(texPath);
  if (ext == ".exr" || ext == ".pfm" || ext == ".hdr") {  // linear already
    Image img = readImage(texPath);
    tex.width = img.width;
    tex.height = img.height;
    tex.texels = std::move(img.pixels);
    for (const RGB& c : tex.texels)
      if (!isFinite(c) || c.r < 0.f || c.g < 0.f || c.b < 0.f)
        throw fileError(texPath, "texture has a negative, NaN or infinite texel");
    return;
  }
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(texPath.c_str(), &w, &h, &n, 3);
  if (!data) {
    throw fileError(mtlPath, "cannot load texture '" + texPath + "': " + (stbi_failure_reason() ? stbi_failure_reason() : "unknown error"));
  }
  tex.width = w;
  tex.height = h;
  tex.texels.resize(size_t(w) * size_t(h));
  for (size_t i = 0; i < tex.texels.size(); ++i)
    tex.texels[i] = srgb ? RGB{srgbDecode(data[3 * i] / 255.f), srgbDecode(data[3 * i + 1] / 255.f), srgbDecode(data[3 * i + 2] / 255.f)}
                         : RGB{data[3 * i] / 255.f, data[3 * i + 1] / 255.f, data[3 * i + 2] / 255.f};
  stbi_image_free(data);
}

int addTexture(Scene& scene, const std::string& referrer, const std::string& file, std::vector<std::string>* files,
               bool srgb) {
  Texture tex;
  loadTexture(referrer, file, tex, srgb);
  if (files) files->push_back(file);
  scene.textures.push_back(std::move(tex));
  return int(scene.textures.size()) - 1;
}

void appendObj(Scene& scene, const std::string& objPath, std::vector<std::string>* filesRead) {
  std::string text = readTextFile(objPath);
  if (filesRead) filesRead->push_back(objPath);
  ObjRefs refs = validateObj(objPath, text);

  std::map<std::string, MtlEntry> mtl;
  std::string mtlText;  // all material libraries, handed to tinyobjloader for the face ids
  fs::path dir = fs::path(objPath).parent_path();
  for (const std::string& lib : refs.mtllibs) {
    std::string mtlPath = (dir / lib).string();
    if (!fs::exists(mtlPath)) throw fileError(objPath, "material library '" + lib + "' not found");
    auto entries = parseMtl(mtlPath);
    mtlText += readTextFile(mtlPath) + "\n";
    if (filesRead) filesRead->push_back(mtlPath);
    for (auto& [name, e] : entries) {
      auto load = [&](const std::string& file, int& index) {
        if (file.empty()) return;
        if (!fs::exists(file)) throw fileError(mtlPath, "texture '" + file + "' not found");
        index = addTexture(scene, mtlPath, file, filesRead);
      };
      load(e.texturePath, e.material.kdTexture);
      load(e.emissionPath, e.material.keTexture);
      load(e.opacityPath, e.material.opacityTexture);
      load(e.bumpPath, e.material.bumpTexture);
      mtl[name] = e;
    }
  }
  for (const auto& [name, line] : refs.usemtl)
    if (!mtl.count(name))
      throw fileError(objPath, "line " + std::to_string(line) + ": usemtl '" + name + "' names no material in its mtllib files");

  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = dir.string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromString(text, mtlText, config) && !reader.Error().empty()) {
    throw fileError(objPath, oneLine(reader.Error()));
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const std::vector<tinyobj::material_t>& tinyMaterials = reader.GetMaterials();

  // Materials: map the names tinyobjloader gives each face to scene materials.
  std::map<std::string, int> matIndex;
  auto materialFor = [&](const std::string& name) -> int {
    auto it = matIndex.find(name);
    if (it != matIndex.end()) return it->second;
    auto m = mtl.find(name);
    if (m == mtl.end()) throw fileError(objPath, "usemtl '" + name + "' names no material in its mtllib files");
    int idx = int(scene.materials.size());
    scene.materials.push_back(m->second.material);
    scene.materialNames.push_back(name);
    matIndex[name] = idx;
    return idx;
  };
  int defaultMaterial = -1;

  size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3, nt = attrib.texcoords.size() / 2;
  uint32_t base = uint32_t(scene.positions.size());
  for (size_t i = 0; i < nv; ++i)
    scene.positions.push_back(Vec3f{attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]});

  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      if (shape.mesh.num_face_vertices[f] != 3) throw fileError(objPath, "face could not be triangulated");
      tinyobj::index_t c[3] = {idx[3 * f], idx[3 * f + 1], idx[3 * f + 2]};
      for (auto& ci : c) {
        if (ci.vertex_index < 0 || size_t(ci.vertex_index) >= nv) throw fileError(objPath, "face refers to a vertex that does not exist");
        if (ci.normal_index >= 0 && size_t(ci.normal_index) >= nn) throw fileError(objPath, "face refers to a normal that does not exist");
        if (ci.texcoord_index >= 0 && size_t(ci.texcoord_index) >= nt) throw fileError(objPath, "face refers to a texture coordinate that does not exist");
      }
      Vec3f p0 = scene.positions[base + c[0].vertex_index], p1 = scene.positions[base + c[1].vertex_index],
            p2 = scene.positions[base + c[2].vertex_index];
      float area2 = length(cross(p1 - p0, p2 - p0));
      if (!(area2 > 0.f)) {
        continue;  // zero-area triangles carry no surface
      }
      int mat;
      int tinyId = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      const std::string name = tinyId >= 0 && size_t(tinyId) < tinyMaterials.size() ? tinyMaterials[tinyId].name : std::string();
      if (name.empty()) {
        if (defaultMaterial < 0) {
          defaultMaterial = int(scene.materials.size());
          Material m;
          m.kd = rgb(0.5f);
          scene.materials.push_back(m);
          scene.materialNames.push_back("(default)");
        }
        mat = defaultMaterial;
      } else {
        mat = materialFor(name);
      }
      for (auto& ci : c) scene.indices.push_back(base + uint32_t(ci.vertex_index));
      scene.triMaterial.push_back(mat);
      // Per-corner attributes, 3 per triangle (zero normal = flat shading).
      for (int k = 0; k < 3; ++k) {
        Vec3f n{0, 0, 0};
        if (c[k].normal_index >= 0) {
          n = normalize(Vec3f{attrib.normals[3 * c[k].normal_index], attrib.normals[3 * c[k].normal_index + 1],
                              attrib.normals[3 * c[k].normal_index + 2]});
        }
        Vec2f uv{0, 0};
        if (c[k].texcoord_index >= 0) {
          uv = Vec2f{attrib.texcoords[2 * c[k].texcoord_index], attrib.texcoords[2 * c[k].texcoord_index + 1]};
        }
        scene.cornerNormals.push_back(n);
        scene.cornerUVs.push_back(uv);
      }
    }
  }
  if (scene.triMaterial.empty()) throw fileError(objPath, "mesh has no triangles with non-zero area");
}

}  // namespace plc
