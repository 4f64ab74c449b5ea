// Mitsuba scene files (0.6 and 3; both XML), read with pugixml into a plc Scene: the sensor,
// shapes with their BSDFs and area emitters, the other emitters, textures, <default> with
// $name substitution and <include>. Names are compared without case and underscores, so
// Mitsuba 0.6's camelCase (toWorld, intIOR) and Mitsuba 3's snake_case (to_world, int_ior)
// both work. What plc does not support is one warning naming the element (an error with
// strict), and the scene still renders; malformed input is the usual one-line error.
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include "core/error.h"
#include "core/file_io.h"
#include "image/image_io.h"
#include "material/named.h"
#include "scene/scene_loader.h"
#include "scene/spectrum.h"
#include "scene/transform.h"
#include "scene/sky.h"

namespace plc {
namespace {

namespace fs = std::filesystem;

// Mitsuba's property and parameter names in either version: toWorld = to_world.
std::string norm(const std::string& s) {
  std::string out;
  for (char c : s)
    if (c != '_') out += char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}


// Reads and parses a scene file (the main one or an include): the <scene> element, or the
// usual one-line error naming the file and the line.
pugi::xml_node parseXml(const std::string& path, pugi::xml_document& doc, std::string& text) {
  if (fs::is_directory(path)) throw fileError(path, "is a directory, expected a scene file");
  text = readWholeFile(path);
  pugi::xml_parse_result res = doc.load_buffer(text.data(), text.size());
  if (!res) {
    int line = 1 + int(std::count(text.begin(), text.begin() + std::min<ptrdiff_t>(res.offset, ptrdiff_t(text.size())), '\n'));
    throw fileError(path, "invalid XML at line " + std::to_string(line) + ": " + res.description());
  }
  pugi::xml_node root = doc.child("scene");
  if (!root) throw fileError(path, "expected a Mitsuba <scene> element");
  return root;
}

// Includes are followed up to this many in all, so that a file that includes itself ends.
constexpr size_t kMaxIncludes = 64;

struct Reader {
  std::string path;  // the scene file
  bool strict = false;
  LoadedScene* out = nullptr;
  std::map<std::string, std::string> defaults;
  std::shared_ptr<const std::string> text = std::make_shared<const std::string>();  // the file being read, for line numbers
  std::map<std::string, pugi::xml_node> namedBsdfs;
  std::map<std::string, Material> bsdfCache;  // a referenced bsdf, read once (its textures loaded once)
  std::map<std::string, int> materialOfId;    // its scene material, shared by the shapes without emission
  // Shape groups by id, for the instances that place them: the node and the file it is in.
  struct Group {
    pugi::xml_node node;
    std::string path;
    std::shared_ptr<const std::string> text;
    fs::path dir;
  };
  std::map<std::string, Group> groups;
  std::map<const void*, int> materialOfNode;  // an instanced group's shape: its material
  // Top-level textures by id, for the <ref name=".." id=".."> that use them (with the folder
  // their file names are relative to), and what each reference loaded (index, scale).
  struct NamedTexture {
    pugi::xml_node node;
    fs::path dir;
  };
  std::map<std::string, NamedTexture> namedTextures;
  std::map<std::pair<std::string, bool>, std::pair<int, float>> loadedTextures;
  // How deeply bsdfs and textures are nested (references followed); a loop is an error.
  int depth = 0;
  struct Depth {
    int& d;
    Depth(int& depth, const struct Reader& r, const pugi::xml_node& n) : d(depth) {
      if (++d > 64) {
        --d;
        throw r.err(n, "bsdfs or textures nested more than 64 deep (does one refer to itself?)");
      }
    }
    ~Depth() { --d; }
  };

  // A property that is a texture: a <texture>, or a <ref> to a top-level one.
  bool isTexture(const pugi::xml_node& p) const {
    std::string tag = p.name();
    return tag == "texture" || (tag == "ref" && namedTextures.count(attr(p, "id")));
  }
  std::vector<std::unique_ptr<pugi::xml_document>> docs;  // includes, kept alive
  // Where relative file names are looked up, as Mitsuba's file resolver does: the scene's
  // folder first, then the folders of the includes being read.
  std::vector<fs::path> dirs;

  std::string resolve(const std::string& file) const {
    for (const fs::path& d : dirs)
      if (fs::exists(d / file)) return (d / file).string();
    return (dirs.front() / file).string();
  }

  std::string where(const pugi::xml_node& n) const {
    std::string s = "<" + std::string(n.name());
    if (n.attribute("type")) s += std::string(" type=\"") + n.attribute("type").value() + "\"";
    if (n.attribute("name")) s += std::string(" name=\"") + n.attribute("name").value() + "\"";
    if (n.attribute("id")) s += std::string(" id=\"") + n.attribute("id").value() + "\"";
    s += ">";
    ptrdiff_t off = n.offset_debug();
    if (off >= 0 && size_t(off) <= text->size())
      s = "line " + std::to_string(1 + std::count(text->begin(), text->begin() + off, '\n')) + ": " + s;
    return s;
  }
  Error err(const pugi::xml_node& n, const std::string& what) const { return fileError(path, where(n) + ": " + what); }
  void warn(const pugi::xml_node& n, const std::string& what) const {
    if (strict) throw fileError(path, where(n) + ": " + what + " (--strict)");
    out->warnings.push_back(path + ": " + where(n) + ": " + what);
  }

  // An attribute's value with $name substituted from <default>s.
  std::string attr(const pugi::xml_node& n, const char* a) const {
    std::string v = n.attribute(a).value(), r;
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] != '$') {
        r += v[i];
        continue;
      }
      size_t j = i + 1;
      while (j < v.size() && (std::isalnum(static_cast<unsigned char>(v[j])) || v[j] == '_')) ++j;
      std::string name = v.substr(i + 1, j - i - 1);
      auto it = defaults.find(name);
      if (it == defaults.end()) throw err(n, "$" + name + " has no <default> and no value");
      r += it->second;
      i = j - 1;
    }
    return r;
  }
  std::string type(const pugi::xml_node& n) const { return attr(n, "type"); }

  std::vector<double> numbers(const pugi::xml_node& n, const std::string& s) const {
    std::vector<double> v;
    std::string t = s;
    for (char& c : t)
      if (c == ',') c = ' ';
    const char* p = t.c_str();
    while (*p) {
      while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
      if (!*p) break;
      char* end = nullptr;
      double d = std::strtod(p, &end);
      if (end == p || !std::isfinite(d) || std::fabs(d) > 1e30) throw err(n, "'" + s + "' is not a list of finite numbers");
      v.push_back(d);
      p = end;
    }
    return v;
  }
  double number(const pugi::xml_node& n) const {
    auto v = numbers(n, attr(n, "value"));
    if (v.size() != 1) throw err(n, "expected one number");
    return v[0];
  }
  // x, y, z attributes, or a value of three numbers.
  Vec3f vec(const pugi::xml_node& n) const {
    if (n.attribute("value")) {
      auto v = numbers(n, attr(n, "value"));
      if (v.size() == 1) return Vec3f{float(v[0]), float(v[0]), float(v[0])};
      if (v.size() != 3) throw err(n, "expected 3 numbers");
      return Vec3f{float(v[0]), float(v[1]), float(v[2])};
    }
    auto c = [&](const char* a, double def) {
      if (!n.attribute(a)) return def;
      auto v = numbers(n, attr(n, a));
      if (v.size() != 1) throw err(n, std::string("attribute ") + a + ": expected a number");
      return v[0];
    };
    return Vec3f{float(c("x", 0)), float(c("y", 0)), float(c("z", 0))};
  }

  // The property child named `name`.
  pugi::xml_node prop(const pugi::xml_node& n, const char* name) const {
    std::string k = norm(name);
    for (pugi::xml_node c : n.children())
      if (c.type() == pugi::node_element && norm(attr(c, "name")) == k) return c;
    return {};
  }
  double num(const pugi::xml_node& n, const char* name, double def) const {
    pugi::xml_node p = prop(n, name);
    return p ? number(p) : def;
  }
  bool flag(const pugi::xml_node& n, const char* name, bool def) const {
    pugi::xml_node p = prop(n, name);
    if (!p) return def;
    std::string v = attr(p, "value");
    if (v == "true") return true;
    if (v == "false") return false;
    throw err(p, "expected true or false");
  }
  std::string str(const pugi::xml_node& n, const char* name, const std::string& def) const {
    pugi::xml_node p = prop(n, name);
    return p ? attr(p, "value") : def;
  }

  // A colour property: <rgb>, <srgb>, <spectrum> (one value; a sampled spectrum is averaged,
  // with a warning), <float>. A texture is loaded if `texture` is given.
  RGB color(const pugi::xml_node& p) const {
    std::string tag = p.name();
    if (tag == "float") return rgb(float(number(p)));
    if (tag == "rgb" || tag == "srgb" || tag == "color") {
      auto v = numbers(p, attr(p, "value"));
      if (v.size() == 1) v = {v[0], v[0], v[0]};
      if (v.size() != 3) throw err(p, "expected 1 or 3 numbers");
      RGB c{float(v[0]), float(v[1]), float(v[2])};
      if (tag == "srgb") c = RGB{srgbDecode(c.r), srgbDecode(c.g), srgbDecode(c.b)};
      return c;
    }
    if (tag == "spectrum") {
      std::string s = attr(p, "value");
      if (p.attribute("filename")) {
        // A spectrum file (.spd): a wavelength and a value per line, '#' comments.
        std::string file = resolve(attr(p, "filename"));
        if (!fs::exists(file)) throw err(p, "spectrum file '" + file + "' not found");
        std::string text = readWholeFile(file), pairs;
        size_t lines = 0, lineNo = 0;
        double last = -1.0;
        for (size_t at = 0; at < text.size();) {
          size_t end = text.find('\n', at);
          if (end == std::string::npos) end = text.size();
          std::string line = text.substr(at, end - at);
          at = end + 1;
          ++lineNo;
          if (size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
          if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
          // Two finite numbers, wavelengths increasing; the file is named, its bytes not echoed.
          double v[2];
          const char* q = line.c_str();
          bool ok = true;
          for (double& x : v) {
            char* e = nullptr;
            x = std::strtod(q, &e);
            ok &= e != q && std::isfinite(x) && std::fabs(x) < 1e30;
            q = e;
          }
          while (ok && (*q == ' ' || *q == '\t' || *q == '\r')) ++q;
          ok &= *q == '\0' && v[0] > last;
          if (!ok)
            throw fileError(file, "line " + std::to_string(lineNo) + ": expected a wavelength (increasing) and a value");
          last = v[0];
          pairs += fmt::format("{}:{}, ", v[0], v[1]);
          if (++lines > 100000) throw fileError(file, "more than 100000 lines: not a spectrum");
        }
        if (pairs.empty()) throw fileError(file, "a spectrum file with no values");
        out->files.push_back(file);
        s = pairs.substr(0, pairs.size() - 2);
      }
      if (s.find(':') == std::string::npos) {
        auto v = numbers(p, s);
        if (v.size() != 1) throw err(p, "expected one value or wavelength:value pairs");
        return rgb(float(v[0]));
      }
      std::string t = s;
      for (char& c : t)
        if (c == ':') c = ' ';
      auto v = numbers(p, t);
      if (v.size() < 2 || v.size() % 2) throw err(p, "expected wavelength:value pairs");
      // Piecewise linear between the pairs, to RGB as Mitsuba 0.6 does: a non-zero end falls
      // to 0 one mean spacing beyond it (Mitsuba's zeroExtend), 0 outside.
      std::vector<SpectrumSample> samples;
      for (size_t i = 0; i < v.size(); i += 2) {
        if (!samples.empty() && !(v[i] > samples.back().lambda)) throw err(p, "wavelengths must increase");
        samples.push_back(SpectrumSample{v[i], v[i + 1]});
      }
      if (samples.size() < 2) throw err(p, "a sampled spectrum needs at least two wavelength:value pairs");
      double spacing = (samples.back().lambda - samples.front().lambda) / double(samples.size() - 1);
      if (samples.front().value != 0.0) samples.insert(samples.begin(), SpectrumSample{samples.front().lambda - spacing, 0.0});
      if (samples.back().value != 0.0) samples.push_back(SpectrumSample{samples.back().lambda + spacing, 0.0});
      return sampledSpectrumToRgb(samples);
    }
    if (tag == "blackbody") {
      // Mitsuba 0.6: <blackbody name=".." temperature="5000K" scale=".."/>, the black body's
      // radiance in W m^-2 sr^-1 nm^-1 to RGB, times the scale.
      std::string k = attr(p, "temperature");
      if (!k.empty() && (k.back() == 'K' || k.back() == 'k')) k.pop_back();
      auto tv = numbers(p, k);
      if (tv.size() != 1 || !(tv[0] > 0.0) || tv[0] > 1e6) throw err(p, "temperature must be a number of kelvins in (0, 1e6]");
      double scale = 1.0;
      if (!attr(p, "scale").empty()) {
        auto sv = numbers(p, attr(p, "scale"));
        if (sv.size() != 1 || !(sv[0] >= 0.0)) throw err(p, "scale must be a non-negative number");
        scale = sv[0];
      }
      return blackbodyToRgb(tv[0]) * float(scale);
    }
    throw err(p, "expected a colour (rgb, srgb, spectrum or float)");
  }
  RGB colorOr(const pugi::xml_node& n, const char* name, RGB def) {
    pugi::xml_node p = prop(n, name);
    if (!p) return def;
    if (isTexture(p)) {
      warn(p, "a texture is not supported for this parameter: its mean colour is used");
      return textureMean(p);
    }
    return color(p);
  }
  // A number that may be given as a texture: then its mean (with a warning).
  double numOr(const pugi::xml_node& n, const char* name, double def) {
    pugi::xml_node p = prop(n, name);
    if (!p) return def;
    if (isTexture(p)) {
      warn(p, "a texture is not supported for this parameter: its mean is used");
      return average(textureMean(p));
    }
    return number(p);
  }
  // The mean texel of a texture property, times its scale; the texture is not kept.
  RGB textureMean(const pugi::xml_node& p) {
    float scale = 1.f;
    size_t before = out->scene.textures.size();
    int i = texture(p, scale);
    if (i < 0) return rgb(scale);
    RGB mean = out->scene.textures[size_t(i)].mean();
    dropTexturesFrom(p, before);
    return mean * scale;
  }
  // The textures a property `p` added from index `before` on, read only for a number and not
  // looked up: dropped, unless `p` is a top-level texture (others may refer to it). Top-level
  // textures that went with them are loaded again where used.
  void dropTexturesFrom(const pugi::xml_node& p, size_t before) {
    if (std::string(p.name()) != "texture" || out->scene.textures.size() <= before) return;
    out->scene.textures.resize(before);
    for (auto it = loadedTextures.begin(); it != loadedTextures.end();)
      it = it->second.first >= int(before) ? loadedTextures.erase(it) : std::next(it);
  }

  // A texture: bitmap (filename, gamma, uvscale / uscale, vscale) or scale (of a nested
  // texture): its index, and the scale factor, in `scale`.
  int texture(const pugi::xml_node& t, float& scale, bool linear = false) {
    // Nesting and references may not loop (a texture that refers to itself).
    Depth guard(depth, *this, t);
    if (std::string(t.name()) == "ref") {  // a top-level texture, loaded once per use kind
      std::string id = attr(t, "id");
      auto known = loadedTextures.find({id, linear});
      if (known != loadedTextures.end()) {
        scale *= known->second.second;
        return known->second.first;
      }
      auto it = namedTextures.find(id);
      if (it == namedTextures.end()) throw err(t, "refers to no texture with id '" + id + "'");
      float s = 1.f;
      dirs.push_back(it->second.dir);
      int index = texture(it->second.node, s, linear);
      dirs.pop_back();
      loadedTextures[{id, linear}] = {index, s};
      scale *= s;
      return index;
    }
    std::string ty = type(t);
    if (ty == "scale") {
      float s = float(num(t, "scale", 1.0));
      for (pugi::xml_node c : t.children()) {
        if (!isTexture(c)) continue;
        int i = texture(c, scale, linear);
        scale *= s;
        return i;
      }
      throw err(t, "a scale texture needs a nested texture");
    }
    if (ty == "checkerboard") {
      // Mitsuba's checkerboard: color0 where floor(2u) and floor(2v) have the same parity,
      // else color1, in Mitsuba's uv (v from the image's top, as its OBJ loader flips it), so
      // a 2x2 texture of nearest texels, color0 on its diagonal.
      Texture tex;
      RGB c0 = colorOr(t, "color0", rgb(0.4f)), c1 = colorOr(t, "color1", rgb(0.2f));
      tex.width = tex.height = 2;
      tex.texels = {c0, c1, c1, c0};
      tex.nearest = true;
      textureTransform(t, tex);
      out->scene.textures.push_back(std::move(tex));
      return int(out->scene.textures.size()) - 1;
    }
    if (ty != "bitmap") {
      warn(t, "texture type '" + ty + "' is not supported: white");
      return -1;
    }
    std::string file = str(t, "filename", "");
    if (file.empty()) throw err(t, "a bitmap needs a filename");
    std::string full = resolve(file);
    if (!fs::exists(full)) throw err(t, "texture '" + full + "' not found");
    float gamma = float(num(t, "gamma", -1.0));
    if (gamma != -1.f && gamma != 1.f) warn(t, "gamma other than 1 or sRGB (-1) is read as sRGB");
    bool srgb = !linear && gamma != 1.f && !flag(t, "raw", false);  // Mitsuba 3: raw = linear
    int index = addTexture(out->scene, path, full, &out->files, srgb);
    Texture& tex = out->scene.textures[size_t(index)];  // the lookup's own copy of the file
    tex.nearest = str(t, "filterType", "ewa") == "nearest";
    // Mitsuba 0.6's wrapMode (or wrapModeU and wrapModeV): repeat, mirror, clamp, zero, one;
    // Mitsuba 3's wrap_mode: repeat, mirror, clamp.
    auto wrap = [&](const char* name, const std::string& def) {
      std::string w = str(t, name, def);
      if (w == "repeat") return Texture::Wrap::Repeat;
      if (w == "mirror") return Texture::Wrap::Mirror;
      if (w == "clamp") return Texture::Wrap::Clamp;
      if (w == "zero") return Texture::Wrap::Zero;
      if (w == "one") return Texture::Wrap::One;
      throw err(t, std::string(name) + " must be repeat, mirror, clamp, zero or one, not '" + w + "'");
    };
    const Texture::Wrap both = wrap("wrapMode", "repeat");
    tex.wrapU = prop(t, "wrapModeU") ? wrap("wrapModeU", "repeat") : both;
    tex.wrapV = prop(t, "wrapModeV") ? wrap("wrapModeV", "repeat") : both;
    textureTransform(t, tex);
    return index;
  }
  // Mitsuba's 2D texture transform, uv * scale + offset: uvscale, uscale and vscale, uoffset
  // and voffset (Mitsuba's v runs down the image, plc's up).
  void textureTransform(const pugi::xml_node& t, Texture& tex) const {
    float uv = float(num(t, "uvscale", 1.0));
    tex.uScale = float(num(t, "uscale", 1.0)) * uv;
    tex.vScale = float(num(t, "vscale", 1.0)) * uv;
    // Mitsuba's v' = v s + o with v = 1 - plc's v: plc's v' = s v + (1 - s - o).
    tex.uv[2] = float(num(t, "uoffset", 0.0));
    tex.uv[5] = 1.f - tex.vScale - float(num(t, "voffset", 0.0));
    // Mitsuba 3's to_uv: any 2D transform (its x and y rows and translation) of Mitsuba's
    // (u, v), applied after the above. In plc's v (1 - Mitsuba's): u' = a u - b v + (b + c),
    // v' = -d u + e v + (1 - e - f) for Mitsuba's u' = a u + b v + c, v' = d u + e v + f.
    pugi::xml_node tu = prop(t, "to_uv");
    if (tu && std::string(tu.name()) == "transform") {
      // The translation: the fourth column of a 4x4 transform, the third of a 3x3 matrix
      // (a 2D one: Mitsuba 3's to_uv matrices are 3x3); a uv transform has nothing else there.
      Mat4d m = transform(tu);
      const double a = m.m[0][0], b = m.m[0][1], c = m.m[0][3] + m.m[0][2], d = m.m[1][0], e = m.m[1][1],
                   f = m.m[1][3] + m.m[1][2];
      const double A[6] = {a, -b, b + c, -d, e, 1.0 - e - f};
      float old[6];
      std::copy(tex.uv, tex.uv + 6, old);
      for (int row = 0; row < 2; ++row) {
        const double* r = A + 3 * row;
        tex.uv[3 * row + 0] = float(r[0] * old[0] + r[1] * old[3]);
        tex.uv[3 * row + 1] = float(r[0] * old[1] + r[1] * old[4]);
        tex.uv[3 * row + 2] = float(r[0] * old[2] + r[1] * old[5] + r[2]);
      }
    }
  }

  // A reflectance: a colour or a texture (then kd = 1 times its scale, texture index set).
  RGB albedo(const pugi::xml_node& n, const char* name, RGB def, int& tex) {
    pugi::xml_node p = prop(n, name);
    if (!p) return def;
    if (isTexture(p)) {
      float s = 1.f;
      tex = texture(p, s);
      return rgb(s);
    }
    RGB c = color(p);
    if (maxComponent(c) > 1.f) {
      warn(p, "a reflectance above 1 is clamped to 1");
      c = rgbMin(c, 1.f);
    }
    return c;
  }
  // A specular reflectance: a colour or a texture (then ks = its scale, the texture index set).
  RGB specular(const pugi::xml_node& n, RGB def, int& tex) {
    pugi::xml_node p = prop(n, "specularReflectance");
    if (!p) return def;
    if (isTexture(p)) {
      float s = 1.f;
      tex = texture(p, s);
      return rgb(s);
    }
    return color(p);
  }
  float ior(const pugi::xml_node& n, const char* name, float def) const {
    pugi::xml_node p = prop(n, name);
    if (!p) return def;
    if (std::string(p.name()) == "string") {
      auto v = namedIor(attr(p, "value"));
      if (!v) throw err(p, "unknown index of refraction '" + attr(p, "value") + "'");
      return *v;
    }
    float v = float(number(p));
    if (!(v > 0.f)) throw err(p, "must be positive");
    return v;
  }
  void roughness(const pugi::xml_node& n, Material& m) {
    pugi::xml_node ap = prop(n, "alpha");
    if (ap && isTexture(ap) && !prop(n, "alphaU") && !prop(n, "alphaV")) {
      // A textured alpha is read per point (Material::metallicRoughness with no metal): its
      // luminance times its scale is alpha, kept as the square root that metallicRoughnessAt
      // squares.
      float scale = 1.f;
      int tex = greyCopy(texture(ap, scale));
      if (tex >= 0) {
        double sum = 0.0;
        for (RGB& x : out->scene.textures[size_t(tex)].texels) {
          const float a = std::clamp(x.r * scale, 1e-4f, 4.f);
          sum += a;
          x = rgb(std::sqrt(a));
        }
        const size_t count = std::max<size_t>(1, out->scene.textures[size_t(tex)].texels.size());
        m.metallicRoughness = true;
        m.metallic = 0.f;
        m.metallicTexture = -1;
        m.roughness = 1.f;
        m.roughnessTexture = tex;
        m.alpha = float(sum / double(count));  // the mean, for what reads the material as a whole
        m.alphaV = 0.f;
        distribution(n, m);
        return;
      }
    }
    m.alpha = float(numOr(n, "alpha", 0.1));
    m.alphaV = 0.f;
    if (prop(n, "alphaU") || prop(n, "alphaV")) {
      // Anisotropic: alphaU along dp/du, alphaV along dp/dv (plc's VPL integrators pass such
      // a surface through, as a very glossy one).
      m.alpha = float(numOr(n, "alphaU", 0.1));
      float v = float(numOr(n, "alphaV", 0.1));
      if (!(v > 0.f) || v > 4.f) throw err(n, "alphaV must be in (0, 4]");
      if (v != m.alpha) m.alphaV = v;
    }
    if (!(m.alpha > 0.f) || m.alpha > 4.f) throw err(n, "alpha must be in (0, 4]");
    distribution(n, m);
  }
  void distribution(const pugi::xml_node& n, Material& m) {
    std::string d = str(n, "distribution", "beckmann");
    if (d == "ggx")
      m.distribution = Microfacet::GGX;
    else if (d == "beckmann")
      m.distribution = Microfacet::Beckmann;
    else {
      warn(n, "distribution '" + d + "' is not supported: beckmann");
      m.distribution = Microfacet::Beckmann;
    }
  }

  // A mixture's component, added to the scene's materials: its index.
  int component(const Material& c, const pugi::xml_node& n) {
    if (c.masked()) warn(n, "an opacity mask inside a mixture is ignored (the shape's opacity is the mixture's)");
    out->scene.materials.push_back(c);
    std::string id = n.attribute("id").value();
    out->scene.materialNames.push_back(id.empty() ? "(mixture component)" : "(a component of " + id + ")");
    return int(out->scene.materials.size()) - 1;
  }

  // A wrapper's change (a bump or normal map) on a material, and on every component of a
  // mixture, which is what the points see.
  template <typename F>
  void toLeaves(Material& m, const F& f) {
    f(m);
    forEachComponent(out->scene.materials, m, f);
  }

  // A number in [0, 1] or a texture (then its index in `tex`, and the scale returned).
  // Outside [0, 1] a number is clamped, with a warning.
  float unitOr(const pugi::xml_node& n, const char* name, float def, int* tex) {
    pugi::xml_node p = prop(n, name);
    if (!p) return def;
    if (isTexture(p) && tex) {
      float s = 1.f;
      *tex = texture(p, s);
      return std::max(s, 0.f);
    }
    double v = isTexture(p) ? numOr(n, name, def) : number(p);
    if (!(v >= 0.0 && v <= 1.0)) {
      warn(p, std::string(name) + " must be in [0, 1]: clamped");
      v = std::isnan(v) ? def : std::clamp(v, 0.0, 1.0);
    }
    return float(v);
  }
  // Texture `tex` with its channels each its luminance (-1 for -1): a top-level texture (which
  // other properties may read) copied, another changed where it is.
  int greyCopy(int tex) {
    if (tex < 0) return -1;
    bool shared = false;
    for (const auto& [key, loaded] : loadedTextures) shared |= loaded.first == tex;
    if (shared) {
      out->scene.textures.push_back(out->scene.textures[size_t(tex)]);
      tex = int(out->scene.textures.size()) - 1;
    }
    for (RGB& x : out->scene.textures[size_t(tex)].texels) x = rgb(luminance(x));
    return tex;
  }

  // Mitsuba 3's principled BSDF (Disney's), read much as plc reads glTF's metallic-roughness
  // material: a rough dielectric coat of index `eta` (or `specular`'s) with GGX alpha
  // roughness^2 over Disney's diffuse base of `base_color`, added undimmed as Mitsuba adds it
  // (Material::disneyRoughness), and with probability `metallic` at each point (drawn per
  // point, as a mixture's component is) a conductor whose normal-incidence reflectance is the
  // base colour. `spec_trans` makes the non-metal glass (a rough dielectric transmitting
  // sqrt(base_color), as Mitsuba's does) with that probability. `anisotropic` stretches alpha
  // as Mitsuba does where roughness and metallic are not textured. Sheen, clearcoat, spec_tint
  // and flatness are not modelled (warned).
  Material principled(const pugi::xml_node& n, const Material& like) {
    Material m = like;  // its sidedness
    m.type = BsdfType::Plastic;
    m.distribution = Microfacet::GGX;
    m.ks = rgb(1.f);
    m.nonlinear = false;
    m.kd = albedo(n, "base_color", rgb(0.5f), m.kdTexture);
    // Mitsuba's float textures give their luminance (eval_1): plc reads a grey copy of the
    // image, whose every channel is it.
    int roughTex = -1, metalTex = -1;
    const float rough = unitOr(n, "roughness", 0.5f, &roughTex);
    const float metallic = unitOr(n, "metallic", 0.f, &metalTex);
    roughTex = greyCopy(roughTex);
    metalTex = greyCopy(metalTex);
    const float specTrans = unitOr(n, "spec_trans", 0.f, nullptr);
    const float aniso = unitOr(n, "anisotropic", 0.f, nullptr);
    // eta, or specular's Schlick reflectance 0.08 specular at normal incidence. As in
    // Mitsuba, a transmitting one is never of index 1 (specular 0 is read as 1e-3, eta 1 as
    // 1.001).
    if (prop(n, "eta") && prop(n, "specular")) throw err(n, "a principled bsdf takes eta or specular, not both");
    float eta = 1.5f;
    if (pugi::xml_node p = prop(n, "eta")) {
      eta = float(number(p));
      if (!(eta > 0.f) || !std::isfinite(eta)) throw err(p, "eta must be a positive number");
      if (eta < 1.f) {
        warn(p, "eta below 1 is read as 1 / eta");
        eta = 1.f / eta;
      }
      if (eta == 1.f && specTrans > 0.f) eta = 1.001f;
    } else {
      double s = num(n, "specular", 0.5);
      if (!(s >= 0.0 && s < 12.5)) throw err(prop(n, "specular"), "specular must be in [0, 12.5)");
      if (s == 0.0 && specTrans > 0.f) s = 1e-3;
      eta = float(2.0 / (1.0 - std::sqrt(0.08 * s)) - 1.0);
    }
    m.eta = eta;
    for (const char* k : {"sheen", "clearcoat", "spec_tint", "flatness"})
      if (pugi::xml_node p = prop(n, k); p && (isTexture(p) || number(p) != 0.0))
        warn(p, std::string(k) + " is not supported: ignored");
    // Mitsuba's alphas: roughness^2 stretched by the anisotropy along dp/du, squeezed along dp/dv.
    auto alphas = [&](Material& x, float r) {
      x.alpha = alphaFromRoughness(r);
      x.alphaV = 0.f;
      if (aniso > 0.f && x.alpha > 0.f) {
        const float aspect = std::sqrt(1.f - 0.9f * aniso);
        x.alpha = std::max(1e-3f, r * r / aspect);
        x.alphaV = std::max(1e-3f, r * r * aspect);
      }
    };
    // Metal or not, and the roughness, are read per point (Material::metallicRoughness) where
    // a texture gives them, or the metal's reflectance (its base colour); otherwise a constant
    // metallic between 0 and 1 is a mixture of the plastic and the metal.
    const bool perPoint = roughTex >= 0 || metalTex >= 0 || (metallic > 0.f && m.kdTexture >= 0);
    if (perPoint && aniso > 0.f)
      warn(prop(n, "anisotropic"), "anisotropic is ignored with a textured roughness or metallic, or a metal's textured base_color");
    // The glass's share: the non-metal's, times spec_trans.
    const float metalMean = metalTex >= 0 ? std::min(1.f, out->scene.textures[size_t(metalTex)].mean().r * metallic) : metallic;
    const float glass = specTrans * (1.f - metalMean);
    Material a = m;
    alphas(a, rough);
    a.disneyRoughness = rough;  // Disney's diffuse base, undimmed by the coat (material/bsdf.h)
    // The opaque part's metal share, so that a point is metal with probability metallic.
    const float metalA = glass < 1.f ? metallic / (1.f - glass) : 0.f;
    if (perPoint) {
      a.metallicRoughness = true;
      a.metallic = metalA;
      a.roughness = rough;
      a.metallicTexture = metalA > 0.f ? metalTex : -1;
      a.roughnessTexture = rough > 0.f ? roughTex : -1;
    } else if (metalA > 0.f) {
      Material metal = a;
      metal.type = BsdfType::Conductor;
      metal.etaC = etaForReflectance(m.kd);
      metal.kC = RGB{};
      if (metalA >= 1.f) {
        a = metal;
      } else {
        Material plastic = a;
        a = like;
        if (!a.mixOf(component(plastic, n), plastic, component(metal, n), metal, metalA)) throw err(n, "mixtures nest too deep (more than 64)");
      }
    }
    if (!(glass > 0.f)) return a;
    if (metalTex >= 0) warn(prop(n, "metallic"), "spec_trans with a textured metallic: the glass's share is taken at its mean");
    Material g = like;
    RGB base = m.kd;
    if (m.kdTexture >= 0) {
      warn(prop(n, "base_color"), "a principled glass takes its base colour texture's mean");
      base = rgbMin(out->scene.textures[size_t(m.kdTexture)].mean() * m.kd, 1.f);
    }
    float r = rough;
    if (roughTex >= 0) {
      warn(prop(n, "roughness"), "a principled glass takes its roughness texture's mean");
      r = std::min(1.f, out->scene.textures[size_t(roughTex)].mean().r * rough);
    }
    alphas(g, r);
    g.type = g.alpha > 0.f ? BsdfType::RoughDielectric : BsdfType::Dielectric;
    g.eta = eta == 1.f ? 1.001f : eta;  // as Mitsuba's: an index of 1 does not transmit
    g.ks = rgb(1.f);
    g.kt = RGB{std::sqrt(base.r), std::sqrt(base.g), std::sqrt(base.b)};
    g.kd = RGB{};
    if (glass >= 1.f) return g;
    Material mix = like;
    if (!mix.mixOf(component(a, n), a, component(g, n), g, glass)) throw err(n, "mixtures nest too deep (more than 64)");
    return mix;
  }

  Material bsdf(const pugi::xml_node& n, bool twoSided) {
    Depth guard(depth, *this, n);  // a bsdf that refers to itself
    std::string t = type(n);
    auto child = [&]() {
      for (pugi::xml_node c : n.children())
        if (std::string(c.name()) == "bsdf") return c;
        else if (std::string(c.name()) == "ref" && !isTexture(c)) return resolve(c);
      throw err(n, "needs a nested bsdf");
    };
    Material m;
    m.twoSided = twoSided;
    if (t == "twosided") return bsdf(child(), true);
    if (t == "bumpmap") {
      Material inner = bsdf(child(), twoSided);
      for (pugi::xml_node c : n.children()) {
        if (!isTexture(c)) continue;
        float s = 1.f;
        int tex = texture(c, s);
        float scale = s * float(num(n, "scale", 1.0));  // Mitsuba 3's scale of the height
        toLeaves(inner, [&](Material& x) {
          x.bumpTexture = tex;
          x.bumpScale = scale;
        });
        break;
      }
      return inner;
    }
    if (t == "normalmap") {  // Mitsuba 3: tangent-space normals, always linear
      Material inner = bsdf(child(), twoSided);
      pugi::xml_node p = prop(n, "normalmap");
      if (!p || !isTexture(p)) throw err(n, "a normalmap needs a texture named 'normalmap'");
      float s = 1.f;
      int tex = texture(p, s, true);
      toLeaves(inner, [&](Material& x) { x.normalTexture = tex; });
      return inner;
    }
    if (t == "mask") {
      Material inner = bsdf(child(), twoSided);
      pugi::xml_node p = prop(n, "opacity");
      if (p && isTexture(p)) {
        float s = 1.f;
        inner.opacityTexture = texture(p, s);
        inner.opacity = std::clamp(s, 0.f, 1.f);
      } else if (p) {
        inner.opacity = std::clamp(average(color(p)), 0.f, 1.f);
      } else {
        inner.opacity = 0.5f;
      }
      return inner;
    }
    if (t == "blendbsdf" || t == "mixturebsdf") {
      // A mixture (Material::mixA, mixB): each point draws one nested BSDF by its weight.
      std::vector<pugi::xml_node> nested;
      for (pugi::xml_node c : n.children())
        if (std::string(c.name()) == "bsdf") nested.push_back(c);
        else if (std::string(c.name()) == "ref" && !isTexture(c)) nested.push_back(resolve(c));
      if (t == "blendbsdf") {
        // (1 - weight) first + weight second; a textured weight is its channel average.
        if (nested.size() != 2) throw err(n, "a blendbsdf needs two nested bsdfs");
        float weight = 0.5f;
        int weightTexture = -1;
        pugi::xml_node p = prop(n, "weight");
        if (p && isTexture(p)) {
          float scale = 1.f;
          weightTexture = texture(p, scale);
          weight = std::max(scale, 0.f);  // the weight is the scale times the texel
        } else if (p) {
          weight = float(std::clamp(number(p), 0.0, 1.0));
        }
        Material a = bsdf(nested[0], twoSided), b = bsdf(nested[1], twoSided);
        if (weightTexture < 0 && weight == 0.f) return a;
        if (weightTexture < 0 && weight == 1.f) return b;
        Material mix = m;
        mix.mixWeightTexture = weightTexture;
        if (!mix.mixOf(component(a, n), a, component(b, n), b, weight)) throw err(n, "mixtures nest too deep (more than 64)");
        return mix;
      }
      // Mitsuba 0.6's mixturebsdf: sum_i w_i f_i, weights summing above 1 scaled to 1, and
      // below 1 the rest absorbed (a black component). A balanced tree of two-way mixtures,
      // each weighing its halves by their weights' sums (so log2 of the count deep).
      std::vector<double> w = numbers(n, str(n, "weights", ""));
      if (w.size() != nested.size() || w.empty()) throw err(n, "a mixturebsdf needs one weight per nested bsdf");
      double total = 0;
      for (double x : w) {
        if (!(x >= 0)) throw err(n, "a mixturebsdf's weights must not be negative");
        total += x;
      }
      if (!(total > 0)) throw err(n, "a mixturebsdf needs a weight above 0");
      if (total > 1 + 1e-6) warn(n, fmt::format("a mixturebsdf's weights sum to {:.4g}: scaled to 1", total));
      std::vector<Material> parts;
      for (const pugi::xml_node& c : nested) parts.push_back(bsdf(c, twoSided));
      if (total < 1) {
        parts.push_back(m);  // Phong of zero albedo
        w.push_back(1 - total);
      }
      // The mixture of parts [lo, hi), its weights' sum in `sum`; parts of weight 0 left out.
      std::function<Material(size_t, size_t, double&)> tree = [&](size_t lo, size_t hi, double& sum) -> Material {
        if (hi - lo == 1) {
          sum = w[lo];
          return parts[lo];
        }
        size_t mid = lo + (hi - lo) / 2;
        double sa = 0, sb = 0;
        Material a = tree(lo, mid, sa), b = tree(mid, hi, sb);
        sum = sa + sb;
        if (!(sb > 0)) return a;
        if (!(sa > 0)) return b;
        Material mix = m;
        if (!mix.mixOf(component(a, n), a, component(b, n), b, float(sb / sum)))
          throw err(n, "mixtures nest too deep (more than 64)");
        return mix;
      };
      double sum = 0;
      return tree(0, parts.size(), sum);
    }
    if (t == "coating" || t == "roughcoating") {
      // A dielectric coat: over a diffuse BSDF it is plc's plastic (smooth or rough), the
      // coat's internal reflections summed as plastic's are; over anything else it is not
      // supported, and the nested BSDF stands alone.
      Material inner = bsdf(child(), twoSided);
      if (inner.mixed() || inner.type != BsdfType::Phong || !isBlack(inner.ks)) {
        warn(n, "a " + t + " over a non-diffuse bsdf is not supported: the nested bsdf alone");
        return inner;
      }
      inner.type = BsdfType::Plastic;
      inner.eta = ior(n, "intIOR", 1.5046f) / ior(n, "extIOR", 1.000277f);
      // Mitsuba's coating loses the light the coat reflects back inside, which plastic's
      // Kd / (1 - Fdr) sums up: so the base's albedo is taken times (1 - Fdr), and the base
      // term is Mitsuba's Kd (1 - F_i) (1 - F_o) / (pi eta^2).
      inner.finalize();
      inner.kd = inner.kd * (1.f - inner.fdrInternal);
      inner.ks = colorOr(n, "specularReflectance", rgb(1.f));
      inner.nonlinear = false;
      inner.alpha = 0.f;
      if (t == "roughcoating") roughness(n, inner);
      for (const char* k : {"thickness", "sigmaA"})
        if (prop(n, k)) warn(prop(n, k), std::string(k) + " is not supported: a clear coat");
      return inner;
    }
    if (t == "diffuse" || t == "roughdiffuse") {
      m.kd = albedo(n, "reflectance", rgb(0.5f), m.kdTexture);
      if (t == "roughdiffuse") {
        m.type = BsdfType::RoughDiffuse;
        m.alpha = float(numOr(n, "alpha", 0.2));
      }
    } else if (t == "conductor" || t == "roughconductor") {
      m.type = BsdfType::Conductor;
      ComplexIor c = *namedConductor("Cu");
      std::string mat = str(n, "material", "");
      if (!mat.empty()) {
        auto named = namedConductor(mat);
        if (!named) {
          warn(n, "conductor '" + mat + "' is not known (" + namedConductorList() + "): Cu");
        } else {
          c = *named;
        }
      }
      if (prop(n, "eta")) c.eta = color(prop(n, "eta"));
      if (prop(n, "k")) c.k = color(prop(n, "k"));
      float ext = float(num(n, "extEta", 1.0));
      if (!(ext > 0.f)) throw err(n, "extEta must be positive");
      m.etaC = c.eta / ext;
      m.kC = c.k / ext;
      m.ks = specular(n, rgb(1.f), m.ksTexture);
      if (t == "roughconductor") roughness(n, m);
    } else if (t == "plastic" || t == "roughplastic") {
      m.type = BsdfType::Plastic;
      m.kd = albedo(n, "diffuseReflectance", rgb(0.5f), m.kdTexture);
      m.ks = specular(n, rgb(1.f), m.ksTexture);
      m.eta = ior(n, "intIOR", 1.49f) / ior(n, "extIOR", 1.000277f);
      m.nonlinear = flag(n, "nonlinear", false);
      if (t == "roughplastic") roughness(n, m);
    } else if (t == "dielectric" || t == "thindielectric" || t == "roughdielectric") {
      m.type = t == "thindielectric" ? BsdfType::ThinDielectric : BsdfType::Dielectric;
      m.eta = ior(n, "intIOR", 1.5046f) / ior(n, "extIOR", 1.000277f);
      if (t == "roughdielectric") {
        m.type = BsdfType::RoughDielectric;
        roughness(n, m);
        if (m.eta == 1.f) throw err(n, "intIOR and extIOR must differ (rough glass of index 1 refracts nothing)");
      }
      m.ks = colorOr(n, "specularReflectance", rgb(1.f));
      m.kt = colorOr(n, "specularTransmittance", rgb(1.f));
    } else if (t == "phong") {
      m.kd = albedo(n, "diffuseReflectance", rgb(0.5f), m.kdTexture);
      m.ks = specular(n, rgb(0.2f), m.ksTexture);
      m.ns = float(num(n, "exponent", 30.0));
    } else if (t == "principled") {
      return principled(n, m);
    } else if (t == "null") {
      m.opacity = 0.f;
    } else {
      warn(n, "bsdf type '" + t + "' is not supported: grey diffuse");
    }
    return m;
  }

  pugi::xml_node resolve(const pugi::xml_node& ref) const {
    std::string id = attr(ref, "id");
    auto it = namedBsdfs.find(id);
    if (it == namedBsdfs.end()) throw err(ref, "refers to no bsdf with id '" + id + "'");
    return it->second;
  }

  Mat4d transform(const pugi::xml_node& t) const {
    Mat4d m;
    for (pugi::xml_node op : t.children()) {
      if (op.type() != pugi::node_element) continue;
      std::string k = op.name();
      Mat4d a;
      if (k == "matrix") {
        auto v = numbers(op, attr(op, "value"));
        if (v.size() == 16) {
          for (int i = 0; i < 16; ++i) a.m[i / 4][i % 4] = v[size_t(i)];
        } else if (v.size() == 9) {
          for (int i = 0; i < 9; ++i) a.m[i / 3][i % 3] = v[size_t(i)];
        } else {
          throw err(op, "expected 16 (or 9) numbers");
        }
      } else if (k == "translate") {
        Vec3f d = vec(op);
        a.m[0][3] = d.x;
        a.m[1][3] = d.y;
        a.m[2][3] = d.z;
      } else if (k == "scale") {
        Vec3f s = op.attribute("value") ? vec(op) : Vec3f{1, 1, 1};
        if (!op.attribute("value")) {
          auto c = [&](const char* n) { return op.attribute(n) ? float(numbers(op, attr(op, n)).at(0)) : 1.f; };
          s = Vec3f{c("x"), c("y"), c("z")};
        }
        a.m[0][0] = s.x;
        a.m[1][1] = s.y;
        a.m[2][2] = s.z;
      } else if (k == "rotate") {
        Vec3f axis = op.attribute("axis") ? Vec3f{} : vec(op);
        if (op.attribute("axis")) {
          auto v = numbers(op, attr(op, "axis"));
          if (v.size() != 3) throw err(op, "axis: expected 3 numbers");
          axis = Vec3f{float(v[0]), float(v[1]), float(v[2])};
        }
        if (!(length(axis) > 0.f)) throw err(op, "the rotation axis is zero");
        axis = normalize(axis);
        auto an = numbers(op, attr(op, "angle"));
        if (an.size() != 1) throw err(op, "angle: expected a number (degrees)");
        double th = an[0] * M_PI / 180.0, c = std::cos(th), s = std::sin(th), x = axis.x, y = axis.y, z = axis.z;
        double r[3][3] = {{c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s},
                          {y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s},
                          {z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)}};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) a.m[i][j] = r[i][j];
      } else if (k == "lookat" || k == "lookAt") {
        auto v3 = [&](const char* n) {
          auto v = numbers(op, attr(op, n));
          if (v.size() != 3) throw err(op, std::string(n) + ": expected 3 numbers");
          return Vec3f{float(v[0]), float(v[1]), float(v[2])};
        };
        Vec3f o = v3("origin"), tg = v3("target"), up = op.attribute("up") ? v3("up") : Vec3f{0, 1, 0};
        Vec3f dir = normalize(tg - o);
        Vec3f left = cross(up, dir);
        if (!(length(left) > 0.f) || !(length(tg - o) > 0.f)) throw err(op, "origin, target and up are degenerate");
        left = normalize(left);
        Vec3f nu = cross(dir, left);
        Vec3f cols[4] = {left, nu, dir, o};
        for (int j = 0; j < 4; ++j) {
          a.m[0][j] = cols[j].x;
          a.m[1][j] = cols[j].y;
          a.m[2][j] = cols[j].z;
        }
      } else {
        warn(op, "transform operation '" + k + "' is not supported: ignored");
        continue;
      }
      m = a * m;
    }
    return m;
  }
  Mat4d toWorld(const pugi::xml_node& n) const {
    pugi::xml_node t = prop(n, "toWorld");
    return t && std::string(t.name()) == "transform" ? transform(t) : Mat4d{};
  }
};

}  // namespace

namespace {

// Meshes of Mitsuba's built-in shapes, in their own frames, appended as flat triangles with
// texture coordinates (and normals for the sphere).
struct MeshBuilder {
  Scene& s;
  size_t firstVertex, firstTri;
  explicit MeshBuilder(Scene& scene) : s(scene), firstVertex(scene.positions.size()), firstTri(scene.triangleCount()) {}
  void tri(Vec3f a, Vec3f b, Vec3f c, Vec2f ua, Vec2f ub, Vec2f uc, Vec3f na = {}, Vec3f nb = {}, Vec3f nc = {}) {
    if (!(length(cross(b - a, c - a)) > 0.f)) return;
    uint32_t base = uint32_t(s.positions.size());
    s.positions.insert(s.positions.end(), {a, b, c});
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2});
    s.triMaterial.push_back(0);
    s.cornerNormals.insert(s.cornerNormals.end(), {na, nb, nc});
    s.cornerUVs.insert(s.cornerUVs.end(), {ua, ub, uc});
  }
  void quad(Vec3f a, Vec3f b, Vec3f c, Vec3f d) {  // counter-clockwise, uv (0,0) (1,0) (1,1) (0,1)
    tri(a, b, c, {0, 0}, {1, 0}, {1, 1});
    tri(a, c, d, {0, 0}, {1, 1}, {0, 1});
  }
};

void rectangle(MeshBuilder& b) { b.quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}); }

void cube(MeshBuilder& b) {
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.f, 1.f}) {
      auto p = [&](float u, float v) {
        Vec3f q;
        q[axis] = side;
        q[(axis + 1) % 3] = u;
        q[(axis + 2) % 3] = v;
        return q;
      };
      if (side > 0)
        b.quad(p(-1, -1), p(1, -1), p(1, 1), p(-1, 1));
      else
        b.quad(p(-1, -1), p(-1, 1), p(1, 1), p(1, -1));
    }
}

void disk(MeshBuilder& b) {
  const int n = 64;
  for (int i = 0; i < n; ++i) {
    float a0 = 2.f * kPi * float(i) / n, a1 = 2.f * kPi * float(i + 1) / n;
    Vec3f p0{std::cos(a0), std::sin(a0), 0}, p1{std::cos(a1), std::sin(a1), 0};
    b.tri({0, 0, 0}, p0, p1, {0.5f, 0.5f}, {0.5f + 0.5f * p0.x, 0.5f + 0.5f * p0.y}, {0.5f + 0.5f * p1.x, 0.5f + 0.5f * p1.y});
  }
}

void sphere(MeshBuilder& b, Vec3f c, float r) {
  const int rings = 32, segments = 64;
  auto at = [&](int i, int j) {
    float th = kPi * float(i) / rings, ph = 2.f * kPi * float(j) / segments;
    return Vec3f{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
  };
  auto uv = [&](int i, int j) { return Vec2f{float(j) / segments, 1.f - float(i) / rings}; };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      Vec3f n00 = at(i, j), n10 = at(i + 1, j), n11 = at(i + 1, j + 1), n01 = at(i, j + 1);
      b.tri(c + n00 * r, c + n10 * r, c + n11 * r, uv(i, j), uv(i + 1, j), uv(i + 1, j + 1), n00, n10, n11);
      b.tri(c + n00 * r, c + n11 * r, c + n01 * r, uv(i, j), uv(i + 1, j + 1), uv(i, j + 1), n00, n11, n01);
    }
}

// A PLY mesh through Assimp, appended like an OBJ (texture coordinates turned to plc's v-up:
// Mitsuba keeps a PLY's as they are, v down, where it flips an OBJ's).
void appendPly(Scene& s, const std::string& file) {
  const aiScene* sc = aiImportFile(file.c_str(), aiProcess_Triangulate | aiProcess_SortByPType);
  if (!sc) throw fileError(file, "cannot read the PLY mesh: " + oneLine(aiGetErrorString()));
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* m = sc->mMeshes[mi];
    uint32_t base = uint32_t(s.positions.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      Vec3f p{m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z};
      if (!isFinite(p)) {
        aiReleaseImport(sc);
        throw fileError(file, "a vertex is not finite");
      }
      s.positions.push_back(p);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      Vec3f a = s.positions[base + face.mIndices[0]], b = s.positions[base + face.mIndices[1]],
            c = s.positions[base + face.mIndices[2]];
      if (!(length(cross(b - a, c - a)) > 0.f)) continue;
      for (int k = 0; k < 3; ++k) {
        unsigned v = face.mIndices[k];
        s.indices.push_back(base + v);
        s.cornerNormals.push_back(m->mNormals ? normalize(Vec3f{m->mNormals[v].x, m->mNormals[v].y, m->mNormals[v].z}) : Vec3f{});
        s.cornerUVs.push_back(m->mTextureCoords[0] ? Vec2f{m->mTextureCoords[0][v].x, 1.f - m->mTextureCoords[0][v].y}
                                                   : Vec2f{});
      }
      s.triMaterial.push_back(0);
    }
  }
  aiReleaseImport(sc);
}

// Vertex normals for a mesh that has none, as Mitsuba computes them unless faceNormals: the
// faces around each shared vertex, weighted by their angle there.
void smoothNormals(Scene& s, size_t firstTri) {
  for (size_t i = 3 * firstTri; i < s.cornerNormals.size(); ++i)
    if (lengthSquared(s.cornerNormals[i]) > 0.f) return;  // the mesh has its own
  std::map<uint32_t, Vec3f> sum;
  for (size_t t = firstTri; t < s.triangleCount(); ++t) {
    Vec3f n = s.geometricNormal(t);
    for (int k = 0; k < 3; ++k) {
      Vec3f p = s.vertex(t, k), e1 = normalize(s.vertex(t, (k + 1) % 3) - p), e2 = normalize(s.vertex(t, (k + 2) % 3) - p);
      float angle = std::acos(clampf(dot(e1, e2), -1.f, 1.f));
      sum[s.indices[3 * t + size_t(k)]] += n * angle;
    }
  }
  for (size_t t = firstTri; t < s.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      Vec3f n = normalize(sum[s.indices[3 * t + size_t(k)]]);
      s.cornerNormals[3 * t + size_t(k)] = isFinite(n) && lengthSquared(n) > 0.f ? n : Vec3f{};
    }
}

// Instances are copied: a bound on what they may add up to (plc's indices are 32-bit).
constexpr size_t kMaxTriangles = size_t(1) << 30;

void readShape(Reader& r, const pugi::xml_node& n, const Mat4d* instance = nullptr) {
  Scene& s = r.out->scene;
  std::string t = r.type(n);
  size_t firstVertex = s.positions.size(), firstTri = s.triangleCount(), firstMaterial = s.materials.size();
  Mat4d m = r.toWorld(n);
  if (instance) m = *instance * m;  // a shape of a group, placed by an instance
  if (t == "shapegroup" || t == "instance") {
    if (instance) {
      r.warn(n, "a " + t + " inside a shapegroup (nested instancing, which Mitsuba does not support either): skipped");
      return;
    }
    if (t == "shapegroup") {
      // Its shapes are not in the scene until an instance places them.
      if (!n.attribute("id")) throw r.err(n, "a shapegroup needs an id");
      r.groups[r.attr(n, "id")] = Reader::Group{n, r.path, r.text, r.dirs.back()};
      return;
    }
    pugi::xml_node ref = n.child("ref");
    if (!ref) throw r.err(n, "an instance needs a <ref id> to a shapegroup");
    std::string id = r.attr(ref, "id");
    auto g = r.groups.find(id);
    if (g == r.groups.end()) throw r.err(ref, "no shapegroup with id '" + id + "' before this instance");
    // The group's shapes, read where the group is (its file, for messages and relative paths).
    Reader::Group group = g->second;
    std::swap(r.path, group.path);
    std::swap(r.text, group.text);
    r.dirs.push_back(group.dir);
    for (pugi::xml_node c : group.node.children()) {
      if (c.type() != pugi::node_element) continue;
      if (std::string(c.name()) != "shape") {
        r.warn(c, "only shapes are instanced from a shapegroup: <" + std::string(c.name()) + "> skipped");
        continue;
      }
      readShape(r, c, &m);
      if (s.triangleCount() > kMaxTriangles)
        throw r.err(n, "more than " + std::to_string(kMaxTriangles) + " triangles with the instances flattened");
    }
    r.dirs.pop_back();
    std::swap(r.path, group.path);
    std::swap(r.text, group.text);
    return;
  }
  if (t == "obj") {
    std::string file = r.str(n, "filename", "");
    if (file.empty()) throw r.err(n, "an obj shape needs a filename");
    std::string full = r.resolve(file);
    if (!fs::exists(full)) throw r.err(n, "mesh '" + full + "' not found");
    appendObj(s, full, &r.out->files);
    // Mitsuba flips an OBJ's v to its own v-down convention (flipTexCoords); plc keeps OBJ's.
    if (!r.flag(n, "flipTexCoords", true))
      for (size_t i = 3 * firstTri; i < s.cornerUVs.size(); ++i) s.cornerUVs[i].y = 1.f - s.cornerUVs[i].y;
  } else if (t == "ply") {
    std::string file = r.str(n, "filename", "");
    if (file.empty()) throw r.err(n, "a ply shape needs a filename");
    std::string full = r.resolve(file);
    if (!fs::exists(full)) throw r.err(n, "mesh '" + full + "' not found");
    appendPly(s, full);
    r.out->files.push_back(full);
  } else if (t == "serialized") {
    std::string file = r.str(n, "filename", "");
    if (file.empty()) throw r.err(n, "a serialized shape needs a filename");
    std::string full = r.resolve(file);
    if (!fs::exists(full)) throw r.err(n, "mesh '" + full + "' not found");
    double index = r.num(n, "shapeIndex", 0.0);
    if (!(index >= 0.0 && index < 2147483647.0 && index == std::floor(index)))
      throw r.err(n, "shapeIndex must be a whole number >= 0");
    appendSerialized(s, full, int(index));
    r.out->files.push_back(full);
  } else if (t == "rectangle" || t == "cube" || t == "disk" || t == "sphere") {
    MeshBuilder b(s);
    if (t == "rectangle") rectangle(b);
    if (t == "cube") cube(b);
    if (t == "disk") disk(b);
    if (t == "sphere") {
      pugi::xml_node c = r.prop(n, "center");
      sphere(b, c ? r.vec(c) : Vec3f{}, float(r.num(n, "radius", 1.0)));
    }
  } else {
    r.warn(n, "shape type '" + t + "' is not supported: skipped");
    return;
  }
  if (t == "obj" || t == "ply" || t == "serialized") {
    if (r.flag(n, "faceNormals", false))
      std::fill(s.cornerNormals.begin() + ptrdiff_t(3 * firstTri), s.cornerNormals.end(), Vec3f{});
    else
      smoothNormals(s, firstTri);
  }
  // The shape's frame.
  for (size_t i = firstVertex; i < s.positions.size(); ++i) s.positions[i] = m.point(s.positions[i]);
  for (size_t i = 3 * firstTri; i < s.cornerNormals.size(); ++i)
    if (lengthSquared(s.cornerNormals[i]) > 0.f) s.cornerNormals[i] = m.normal(s.cornerNormals[i]);
  // A mirroring toWorld turns the winding, which sets the front side: turned back (Mitsuba's
  // mesh readers do so), unless flipNormals asks for the other side.
  if (r.flag(n, "flipNormals", false) != (m.det3() < 0))
    for (size_t tr = firstTri; tr < s.triangleCount(); ++tr) {
      std::swap(s.indices[3 * tr + 1], s.indices[3 * tr + 2]);
      std::swap(s.cornerNormals[3 * tr + 1], s.cornerNormals[3 * tr + 2]);
      std::swap(s.cornerUVs[3 * tr + 1], s.cornerUVs[3 * tr + 2]);
    }
  // Its material: a nested or referenced bsdf, and an area emitter. Without either, an OBJ
  // keeps the materials of its MTL files (as Mitsuba 0.6 converts them); other shapes are
  // grey diffuse.
  Material mat;
  mat.twoSided = false;
  std::string key;
  bool given = false;
  // A reference to a medium (its interior or exterior) and a nested medium: participating
  // media are not supported.
  auto medium = [&](const pugi::xml_node& c) {
    std::string tag = c.name(), name = r.attr(c, "name");
    return tag == "medium" || (tag == "ref" && (name == "interior" || name == "exterior"));
  };
  for (pugi::xml_node c : n.children()) {
    std::string tag = c.name();
    if (medium(c)) {
      r.warn(c, "participating media are not supported: the shape has none");
      continue;
    }
    given |= tag == "bsdf" || tag == "ref" || tag == "emitter";
  }
  if (!given && t == "obj") return;
  s.materials.resize(firstMaterial);  // the OBJ's own, which this shape's replaces
  s.materialNames.resize(firstMaterial);
  // An instanced group's shape: its material once, for every instance.
  if (instance) {
    auto known = r.materialOfNode.find(n.internal_object());
    if (known != r.materialOfNode.end()) {
      for (size_t tr = firstTri; tr < s.triangleCount(); ++tr) s.triMaterial[tr] = known->second;
      return;
    }
  }
  RGB ke{};  // the emitter's, whether it comes before the bsdf or after
  for (pugi::xml_node c : n.children()) {
    std::string tag = c.name();
    if (medium(c)) continue;
    if (tag == "bsdf") {
      mat = r.bsdf(c, false);
    } else if (tag == "ref") {
      pugi::xml_node b = r.resolve(c);
      key = r.attr(c, "id");
      auto it = r.bsdfCache.find(key);
      if (it == r.bsdfCache.end()) it = r.bsdfCache.emplace(key, r.bsdf(b, false)).first;
      mat = it->second;
    } else if (tag == "emitter") {
      if (r.type(c) != "area") {
        r.warn(c, "only area emitters attach to shapes: ignored");
        continue;
      }
      ke = r.colorOr(c, "radiance", rgb(1.f));
      if (instance) r.warn(c, "an emitter in an instanced shapegroup (which Mitsuba refuses): emits from every instance");
    }
  }
  mat.ke = ke;
  bool shared = !key.empty() && isBlack(mat.ke);  // shapes that share a named bsdf share one material
  auto known = shared ? r.materialOfId.find(key) : r.materialOfId.end();
  int index;
  if (known != r.materialOfId.end()) {
    index = known->second;
  } else {
    index = int(s.materials.size());
    s.materials.push_back(mat);
    s.materialNames.push_back(shared ? key : "(shape " + std::to_string(firstTri) + ")");
    if (shared) r.materialOfId[key] = index;
  }
  for (size_t tr = firstTri; tr < s.triangleCount(); ++tr) s.triMaterial[tr] = index;
  if (instance) r.materialOfNode[n.internal_object()] = index;
}

void readEmitter(Reader& r, const pugi::xml_node& n) {
  Scene& s = r.out->scene;
  std::string t = r.type(n);
  Mat4d m = r.toWorld(n);
  if (t == "point") {
    pugi::xml_node p = r.prop(n, "position");
    PointLight pl{p ? r.vec(p) : m.point(Vec3f{}), r.colorOr(n, "intensity", rgb(1.f))};
    s.pointLights.push_back(pl);
  } else if (t == "spot") {
    float cutoff = float(r.num(n, "cutoffAngle", 20.0)), beam = float(r.num(n, "beamWidth", 0.75 * cutoff));
    if (!(cutoff > 0.f && cutoff <= 180.f) || !(beam >= 0.f && beam <= cutoff))
      throw r.err(n, "needs 0 < cutoffAngle <= 180 and 0 <= beamWidth <= cutoffAngle");
    s.pointLights.push_back(PointLight::spot(m.point(Vec3f{}), r.colorOr(n, "intensity", rgb(1.f)), m.vector(Vec3f{0, 0, 1}),
                                             cutoff * kPi / 180.f, beam * kPi / 180.f));
  } else if (t == "directional") {
    pugi::xml_node d = r.prop(n, "direction");
    Vec3f dir = d ? r.vec(d) : m.vector(Vec3f{0, 0, 1});
    if (!(length(dir) > 0.f)) throw r.err(n, "the direction is zero");
    s.directionalLights.push_back({normalize(dir), r.colorOr(n, "irradiance", rgb(1.f))});
  } else if (t == "constant" || t == "envmap" || t == "sky" || t == "sunsky" || t == "sun") {
    if (t != "sun") {
      if (s.hasEnvironment) throw r.err(n, "only one environment emitter (constant, envmap, sky, sunsky) is supported");
      s.hasEnvironment = true;
    }
    if (t == "constant") {
      s.environment.radiance = r.colorOr(n, "radiance", rgb(1.f));
    } else if (t == "envmap") {
      std::string file = r.str(n, "filename", "");
      if (file.empty()) throw r.err(n, "an envmap needs a filename");
      std::string full = r.resolve(file);
      if (!fs::exists(full)) throw r.err(n, "image '" + full + "' not found");
      loadEnvironmentMap(r.path, full, s.environment);
      r.out->files.push_back(full);
      s.environment.radiance = rgb(float(r.num(n, "scale", 1.0)));
      // The rotation of toWorld (a scale is removed; a shear is not supported).
      for (int k = 0; k < 3; ++k) {
        Vec3f e{};
        e[k] = 1.f;
        s.environment.axes[k] = normalize(m.vector(e));
      }
    } else {
      SkySettings sky;
      pugi::xml_node d = r.prop(n, "sunDirection");
      if (!d) throw r.err(n, "needs sunDirection (a sun placed by date, time and location is not supported)");
      sky.toSun = normalize(r.vec(d));
      sky.up = normalize(m.vector(Vec3f{0, 1, 0}));  // Mitsuba's sky frame: +Y up
      if (!(dot(sky.toSun, sky.up) > 0.f)) throw r.err(n, "the sun is below the horizon");
      sky.turbidity = float(r.num(n, "turbidity", 3.0));
      if (!(sky.turbidity >= 1.f && sky.turbidity <= 10.f)) throw r.err(n, "turbidity must be between 1 and 10");
      sky.resolution = int(r.num(n, "resolution", 512));
      if (sky.resolution < 8 || sky.resolution > 8192) throw r.err(n, "resolution must be between 8 and 8192");
      sky.skyScale = float(r.num(n, t == "sky" ? "scale" : "skyScale", 1.0));
      sky.sunScale = float(r.num(n, t == "sun" ? "scale" : "sunScale", 1.0));
      sky.sunRadiusScale = float(r.num(n, "sunRadiusScale", 1.0));
      for (const char* k : {"albedo", "stretch", "extend"})
        if (r.prop(n, k)) r.warn(r.prop(n, k), std::string(k) + " is not supported: ignored");
      if (t != "sun") bakeSky(sky, s.environment);
      if (t != "sky") s.directionalLights.push_back(makeSun(sky));
    }
  } else if (t == "area") {
    throw r.err(n, "an area emitter belongs inside a shape");
  } else {
    r.warn(n, "emitter type '" + t + "' is not supported: skipped");
  }
}

void readSensor(Reader& r, const pugi::xml_node& n) {
  std::string t = r.type(n);
  if (t != "perspective" && t != "thinlens") r.warn(n, "sensor type '" + t + "' is read as a pinhole perspective camera");
  int w = 768, h = 576;
  // The film's reconstruction filter: Mitsuba's default is its Gaussian (standard deviation
  // 0.5 pixels, to 4 of them).
  PixelFilter filter = PixelFilter::Gaussian;
  float stddev = 0.5f, filterRadius = 2.f;
  bool inFilm = true;
  for (pugi::xml_node f : n.children("film")) {
    auto side = [&](const char* k, double def) {
      const double v = r.num(f, k, def);
      // Checked before the conversion to int, which a value out of its range would not survive
      // (checkResolution, below, then has nothing left to refuse here).
      if (!(v >= 1.0 && v <= double(kMaxResolution)))
        throw r.err(f, fmt::format("the film's {} must be 1 to {} pixels", k, kMaxResolution));
      return int(v);
    };
    w = side("width", 768);
    h = side("height", 576);
    // Mitsuba samples only the film unless highQualityEdges (0.6) or sample_border (3).
    inFilm = !r.flag(f, "highQualityEdges", false) && !r.flag(f, "sampleBorder", false);
    for (pugi::xml_node rf : f.children("rfilter")) {
      std::string ft = r.type(rf);
      if (ft == "box") {
        filter = PixelFilter::Box;
        if (r.prop(rf, "radius") && r.num(rf, "radius", 0.5) != 0.5) r.warn(rf, "a box filter's radius other than 0.5 is read as 0.5 (one pixel)");
      } else if (ft == "tent") {
        filter = PixelFilter::Tent;
        filterRadius = float(r.num(rf, "radius", 1.0));
        if (!(filterRadius > 0.f && filterRadius <= 16.f)) throw r.err(rf, "a tent's radius must be in (0, 16] pixels");
      } else {
        if (ft != "gaussian")
          r.warn(rf, "reconstruction filter '" + ft + "' (negative lobes) is replaced by a Gaussian of standard deviation 0.5");
        filter = PixelFilter::Gaussian;
        stddev = ft == "gaussian" ? float(r.num(rf, "stddev", 0.5)) : 0.5f;
        if (!(stddev > 0.f && stddev <= 4.f)) throw r.err(rf, "a Gaussian's stddev must be in (0, 4] pixels");
        filterRadius = 4.f * stddev;
      }
    }
  }
  checkResolution(r.path, w, h);
  Mat4d m = r.toWorld(n);
  Vec3f eye = m.point(Vec3f{}), dir = normalize(m.vector(Vec3f{0, 0, 1})), up = normalize(m.vector(Vec3f{0, 1, 0}));
  if (dot(m.vector(Vec3f{1, 0, 0}), cross(up, dir)) < 0.f)
    r.warn(n, "a mirrored camera (a left-handed toWorld) is not supported: the image is not mirrored");
  double fov = r.num(n, "fov", 0.0);
  if (!(fov > 0.0)) {
    // A focal length on 35 mm film (36 mm wide), "50mm" by default, along x.
    std::string f = r.str(n, "focalLength", "50mm");
    double mm = std::strtod(f.c_str(), nullptr);
    if (!(mm > 0.0)) throw r.err(n, "focalLength must be a positive length in mm");
    fov = 2.0 * std::atan(18.0 / mm) * 180.0 / M_PI;
  }
  if (!(fov < 180.0)) throw r.err(n, "fov must be between 0 and 180 degrees");
  std::string axis = r.str(n, "fovAxis", "x");
  double aspect = double(w) / double(h), tx = std::tan(fov * M_PI / 360.0), fovY;
  if (axis == "x" || (axis == "larger" && w >= h) || (axis == "smaller" && w < h))
    fovY = 2.0 * std::atan(tx / aspect) * 180.0 / M_PI;
  else if (axis == "y" || axis == "larger" || axis == "smaller")
    fovY = fov;
  else if (axis == "diagonal")
    fovY = 2.0 * std::atan(tx / std::sqrt(1.0 + aspect * aspect)) * 180.0 / M_PI;
  else
    throw r.err(n, "fovAxis must be x, y, diagonal, smaller or larger");
  r.out->scene.camera = Camera::lookAt(eye, eye + dir, up, float(fovY), w, h);
  setPixelFilter(r.out->scene.camera, filter, stddev, filterRadius);
  r.out->scene.camera.filterInFilm = inFilm;
  if (t == "thinlens") {
    // Depth of field: both are required, as in Mitsuba.
    if (!r.prop(n, "apertureRadius") || !r.prop(n, "focusDistance"))
      throw r.err(n, "a thinlens sensor needs apertureRadius and focusDistance");
    float radius = float(r.num(n, "apertureRadius", 0.0)), focus = float(r.num(n, "focusDistance", 1.0));
    if (!(radius >= 0.f && radius < 1e6f)) throw r.err(n, "apertureRadius must be a non-negative length");
    if (!(focus > 0.f && focus < 1e30f)) throw r.err(n, "focusDistance must be positive");
    r.out->scene.camera.lensRadius = radius;
    r.out->scene.camera.focusDistance = focus;
  }
}

// The elements of a scene (or of an included file), in order.
void readChildren(Reader& r, const pugi::xml_node& scene) {
  for (pugi::xml_node n : scene.children()) {
    if (n.type() != pugi::node_element) continue;
    std::string tag = n.name();
    if (tag == "default") {
      std::string name = n.attribute("name").value();
      if (!r.defaults.count(name)) r.defaults[name] = n.attribute("value").value();
    } else if (tag == "bsdf") {
      // Every id in it, nested ones too (Mitsuba's ids are global: a bumpmap's inner bsdf
      // may be referred to without the bump).
      std::function<void(const pugi::xml_node&)> ids = [&](const pugi::xml_node& b) {
        if (b.attribute("id")) r.namedBsdfs[r.attr(b, "id")] = b;
        for (pugi::xml_node c : b.children("bsdf")) ids(c);
      };
      ids(n);
      if (!n.attribute("id")) r.warn(n, "a top-level bsdf without an id is never used as a whole");
    } else if (tag == "shape") {
      readShape(r, n);
    } else if (tag == "emitter") {
      readEmitter(r, n);
    } else if (tag == "sensor") {
      readSensor(r, n);
    } else if (tag == "include") {
      std::string file = r.resolve(r.attr(n, "filename"));
      if (!fs::exists(file)) throw r.err(n, "included file '" + file + "' not found");
      if (r.docs.size() >= kMaxIncludes) throw r.err(n, "more than " + std::to_string(kMaxIncludes) + " includes (does a file include itself?)");
      auto doc = std::make_unique<pugi::xml_document>();
      std::string raw;
      pugi::xml_node root = parseXml(file, *doc, raw);
      std::shared_ptr<const std::string> text = std::make_shared<const std::string>(std::move(raw));
      r.out->files.push_back(file);
      r.docs.push_back(std::move(doc));
      // Messages from the included file name it and its lines.
      std::swap(r.path, file);
      std::swap(r.text, text);
      r.dirs.push_back(fs::path(r.path).parent_path());
      readChildren(r, root);
      r.dirs.pop_back();
      std::swap(r.path, file);
      std::swap(r.text, text);
    } else if (tag == "integrator" || tag == "sampler" || tag == "film" || tag == "rfilter") {
      // plc's own integrators and sampling: the command line chooses.
    } else if (tag == "texture") {
      // Used where a <ref name=".." id=".."> names it.
      if (!n.attribute("id")) r.warn(n, "a top-level texture without an id is never used");
      else r.namedTextures[r.attr(n, "id")] = Reader::NamedTexture{n, r.dirs.back()};
    } else {
      r.warn(n, "element <" + tag + "> is not supported: skipped");
    }
  }
}

}  // namespace

LoadedScene loadMitsubaScene(const std::string& path, bool strict) {
  pugi::xml_document doc;
  std::string text;
  pugi::xml_node root = parseXml(path, doc, text);
  LoadedScene out;
  out.files.push_back(path);
  out.scene.sourcePath = path;
  out.scene.camera = Camera::lookAt(Vec3f{0, 0, 0}, Vec3f{0, 0, 1}, Vec3f{0, 1, 0}, 30.f, 768, 576);
  setPixelFilter(out.scene.camera, PixelFilter::Gaussian, 0.5f, 2.f);  // Mitsuba's default film's
  out.scene.camera.filterInFilm = true;
  Reader r;
  r.path = path;
  r.dirs.push_back(fs::path(path).parent_path());
  r.strict = strict;
  r.out = &out;
  r.text = std::make_shared<const std::string>(std::move(text));
  readChildren(r, root);
  if (out.scene.triangleCount() == 0) throw fileError(path, "no shapes with triangles");
  out.scene.finalize();
  if (out.scene.lights.empty()) throw fileError(path, "scene has no emitters");
  return out;
}

}  // namespace plc
