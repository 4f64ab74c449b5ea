// The JSON scene file: camera, meshes (OBJ), lights and render defaults. Every key is
// known or an error naming it; every number must be finite.
#include "scene/scene_loader.h"

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "image/image_io.h"
#include "material/named.h"
#include "scene/sky.h"

namespace plc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct JsonReader {
  std::string path;

  Error err(const std::string& where, const std::string& what) const { return fileError(path, where + ": " + what); }

  void onlyKeys(const json& j, const std::string& where, std::initializer_list<const char*> allowed) const {
    if (!j.is_object()) throw err(where, "expected an object");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!ok.count(it.key())) throw err(where, "unknown key '" + it.key() + "'");
  }
  const json& need(const json& j, const std::string& where, const char* key) const {
    if (!j.contains(key)) throw err(where, std::string("missing key '") + key + "'");
    return j.at(key);
  }
  float number(const json& v, const std::string& where) const {
    if (!v.is_number()) throw err(where, "expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d) || std::fabs(d) > 1e30) throw err(where, "number is not finite");
    return float(d);
  }
  int integer(const json& v, const std::string& where) const {
    if (!v.is_number_integer()) throw err(where, "expected an integer");
    auto i = v.get<int64_t>();
    if (i < INT32_MIN || i > INT32_MAX) throw err(where, "integer out of range");
    return int(i);
  }
  Vec3f vec3(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 3) throw err(where, "expected an array of 3 numbers");
    return Vec3f{number(v[0], where), number(v[1], where), number(v[2], where)};
  }
  // A 3x3 or 4x4 matrix (rows; nested or flat, the translation of a 4x4 ignored) that must
  // be orthonormal: the world images of the local x, y and z axes (its columns) in axes.
  void rotation(const json& v, const std::string& where, Vec3f axes[3]) const {
    std::vector<float> e;
    if (v.is_array())
      for (const json& x : v) {
        if (x.is_array())
          for (const json& y : x) e.push_back(number(y, where));
        else
          e.push_back(number(x, where));
      }
    int n = e.size() == 9 ? 3 : e.size() == 16 ? 4 : 0;
    if (n == 0) throw err(where, "expected a 3x3 or 4x4 matrix (rows)");
    for (int c = 0; c < 3; ++c) axes[c] = Vec3f{e[size_t(c)], e[size_t(n + c)], e[size_t(2 * n + c)]};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (std::fabs(dot(axes[a], axes[b]) - (a == b ? 1.f : 0.f)) > 1e-3f)
          throw err(where, "must be a rotation (orthonormal rows and columns)");
  }
  RGB color(const json& v, const std::string& where) const {
    Vec3f c = vec3(v, where);
    if (c.x < 0 || c.y < 0 || c.z < 0) throw err(where, "must not be negative");
    return RGB{c.x, c.y, c.z};
  }
};

void parseCamera(const JsonReader& r, const json& j, Scene& scene) {
  r.onlyKeys(j, "camera", {"eye", "target", "up", "fov_y", "width", "height", "aperture_radius", "focus_distance", "filter"});
  Vec3f eye = r.vec3(r.need(j, "camera", "eye"), "camera.eye");
  Vec3f target = r.vec3(r.need(j, "camera", "target"), "camera.target");
  Vec3f up = j.contains("up") ? r.vec3(j["up"], "camera.up") : Vec3f{0, 0, 1};
  float fov = r.number(r.need(j, "camera", "fov_y"), "camera.fov_y");
  int w = r.integer(r.need(j, "camera", "width"), "camera.width");
  int h = r.integer(r.need(j, "camera", "height"), "camera.height");
  if (!(fov > 0.f && fov < 180.f)) throw r.err("camera.fov_y", "must be between 0 and 180 degrees");
  checkResolution(r.path, w, h);
  Vec3f fwd = target - eye;
  if (!(length(fwd) > 0.f)) throw r.err("camera", "eye and target coincide");
  if (!(length(cross(normalize(fwd), normalize(up))) > 1e-6f)) throw r.err("camera.up", "is parallel to the view direction");
  scene.camera = Camera::lookAt(eye, target, up, fov, w, h);
  // A thin lens (depth of field): the aperture's radius and the distance in focus, by default
  // the target's.
  if (j.contains("aperture_radius")) {
    float radius = r.number(j["aperture_radius"], "camera.aperture_radius");
    if (!(radius >= 0.f && radius < 1e6f)) throw r.err("camera.aperture_radius", "must be a non-negative length");
    float focus = j.contains("focus_distance") ? r.number(j["focus_distance"], "camera.focus_distance") : length(fwd);
    if (!(focus > 0.f && focus < 1e30f)) throw r.err("camera.focus_distance", "must be positive");
    scene.camera.lensRadius = radius;
    scene.camera.focusDistance = focus;
  } else if (j.contains("focus_distance")) {
    throw r.err("camera.focus_distance", "needs aperture_radius");
  }
  // The pixel filter: "box" (the default), "tent" or "gaussian", or an object with its "type"
  // and "radius" (tent: 1; Gaussian: 4 standard deviations) and "stddev" (Gaussian: 0.5).
  if (j.contains("filter")) {
    const json& f = j["filter"];
    json spec = f.is_string() ? json{{"type", f}} : f;
    if (!spec.is_object() || !spec.contains("type") || !spec["type"].is_string())
      throw r.err("camera.filter", "must be \"box\", \"tent\", \"gaussian\" or an object with a \"type\"");
    r.onlyKeys(spec, "camera.filter", {"type", "radius", "stddev"});
    std::string type = spec["type"];
    float stddev = spec.contains("stddev") ? r.number(spec["stddev"], "camera.filter.stddev") : 0.5f;
    if (type == "box") {
      if (spec.contains("radius") || spec.contains("stddev")) throw r.err("camera.filter", "a box filter takes no radius or stddev");
      setPixelFilter(scene.camera, PixelFilter::Box, 0.f, 0.5f);
    } else if (type == "tent" || type == "gaussian") {
      const bool tent = type == "tent";
      if (tent && spec.contains("stddev")) throw r.err("camera.filter.stddev", "is a Gaussian's");
      if (!(stddev > 0.f && stddev <= 4.f)) throw r.err("camera.filter.stddev", "must be in (0, 4] pixels");
      float radius = spec.contains("radius") ? r.number(spec["radius"], "camera.filter.radius") : tent ? 1.f : 4.f * stddev;
      if (!(radius > 0.f && radius <= 16.f)) throw r.err("camera.filter.radius", "must be in (0, 16] pixels");
      setPixelFilter(scene.camera, tent ? PixelFilter::Tent : PixelFilter::Gaussian, stddev, radius);
    } else {
      throw r.err("camera.filter", "unknown filter type '" + type + "' (box, tent or gaussian)");
    }
  }
}

void parseLight(const JsonReader& r, const json& j, size_t index, Scene& scene, std::vector<std::string>& files) {
  std::string where = "lights[" + std::to_string(index) + "]";
  if (!j.is_object()) throw r.err(where, "expected an object");
  const json& type = r.need(j, where, "type");
  if (!type.is_string()) throw r.err(where + ".type", "expected a string");
  std::string t = type.get<std::string>();
  if (t == "point") {
    r.onlyKeys(j, where, {"type", "position", "intensity"});
    scene.pointLights.push_back({r.vec3(r.need(j, where, "position"), where + ".position"),
                                 r.color(r.need(j, where, "intensity"), where + ".intensity")});
  } else if (t == "spot") {
    // Mitsuba's spot: full intensity within beam_width of the axis, linear in angle to 0 at
    // cutoff_angle (degrees; defaults 20 and 3/4 of the cutoff).
    r.onlyKeys(j, where, {"type", "position", "direction", "target", "intensity", "cutoff_angle", "beam_width"});
    Vec3f position = r.vec3(r.need(j, where, "position"), where + ".position");
    RGB intensity = r.color(r.need(j, where, "intensity"), where + ".intensity");
    if (j.contains("direction") == j.contains("target")) throw r.err(where, "give a direction or a target (one of them)");
    Vec3f axis = j.contains("direction") ? r.vec3(j["direction"], where + ".direction")
                                         : r.vec3(j["target"], where + ".target") - position;
    if (!(length(axis) > 0.f)) throw r.err(where, "the spot's direction is zero (or its target is its position)");
    float cutoff = j.contains("cutoff_angle") ? r.number(j["cutoff_angle"], where + ".cutoff_angle") : 20.f;
    if (!(cutoff > 0.f && cutoff <= 180.f)) throw r.err(where + ".cutoff_angle", "must be in (0, 180] degrees");
    float beam = j.contains("beam_width") ? r.number(j["beam_width"], where + ".beam_width") : 0.75f * cutoff;
    if (!(beam >= 0.f && beam <= cutoff)) throw r.err(where + ".beam_width", "must be between 0 and the cutoff angle");
    scene.pointLights.push_back(PointLight::spot(position, intensity, axis, cutoff * kPi / 180.f, beam * kPi / 180.f));
  } else if (t == "directional") {
    r.onlyKeys(j, where, {"type", "direction", "irradiance", "angular_radius"});
    Vec3f d = r.vec3(r.need(j, where, "direction"), where + ".direction");
    if (!(length(d) > 0.f)) throw r.err(where + ".direction", "must not be zero");
    DirectionalLight dl{normalize(d), r.color(r.need(j, where, "irradiance"), where + ".irradiance")};
    if (j.contains("angular_radius")) {
      // degrees; the sun's is about 0.27
      float a = r.number(j["angular_radius"], where + ".angular_radius");
      if (!(a >= 0.f && a <= 45.f)) throw r.err(where + ".angular_radius", "must be between 0 and 45 degrees");
      dl.cosRadius = a > 0.f ? std::cos(double(a) * M_PI / 180.0) : 1.f;
    }
    scene.directionalLights.push_back(dl);
  } else if (t == "environment") {
    r.onlyKeys(j, where, {"type", "radiance", "map", "scale", "to_world"});
    if (scene.hasEnvironment) throw r.err(where, "only one environment light (environment, sky or sunsky) is allowed");
    scene.hasEnvironment = true;
    EnvironmentLight& env = scene.environment;
    if (!j.contains("map")) {
      if (j.contains("scale") || j.contains("to_world")) throw r.err(where, "scale and to_world belong to a map (give \"map\")");
      env.radiance = r.color(r.need(j, where, "radiance"), where + ".radiance");
      return;
    }
    if (j.contains("radiance")) throw r.err(where, "give radiance (a constant sky) or map, not both");
    const json& m = j["map"];
    if (!m.is_string()) throw r.err(where + ".map", "expected an image file name");
    std::string file = (fs::path(r.path).parent_path() / m.get<std::string>()).string();
    if (!fs::exists(file)) throw r.err(where + ".map", "image '" + file + "' not found");
    loadEnvironmentMap(r.path, file, env);
    files.push_back(file);
    env.radiance = rgb(1.f);
    if (j.contains("scale")) {
      if (j["scale"].is_number()) {
        float k = r.number(j["scale"], where + ".scale");
        if (k < 0.f) throw r.err(where + ".scale", "must not be negative");
        env.radiance = rgb(k);
      } else {
        env.radiance = r.color(j["scale"], where + ".scale");
      }
    }
    if (j.contains("to_world")) {
      Vec3f a[3];
      r.rotation(j["to_world"], where + ".to_world", a);
      for (int k = 0; k < 3; ++k) env.axes[k] = a[k];
    }
  } else if (t == "sky" || t == "sun" || t == "sunsky") {
    // Preetham's daylight (scene/sky.h), with Mitsuba's parameters.
    if (t == "sky")
      r.onlyKeys(j, where, {"type", "sun_direction", "up", "turbidity", "scale", "resolution"});
    else if (t == "sun")
      r.onlyKeys(j, where, {"type", "sun_direction", "up", "turbidity", "scale", "radius_scale"});
    else
      r.onlyKeys(j, where, {"type", "sun_direction", "up", "turbidity", "sky_scale", "sun_scale", "sun_radius_scale",
                            "resolution"});
    SkySettings sky;
    Vec3f toSun = r.vec3(r.need(j, where, "sun_direction"), where + ".sun_direction");
    if (!(length(toSun) > 0.f)) throw r.err(where + ".sun_direction", "must not be zero");
    sky.toSun = normalize(toSun);
    if (j.contains("up")) {
      Vec3f up = r.vec3(j["up"], where + ".up");
      if (!(length(up) > 0.f)) throw r.err(where + ".up", "must not be zero");
      sky.up = normalize(up);
    }
    if (!(dot(sky.toSun, sky.up) > 0.f)) throw r.err(where + ".sun_direction", "the sun is below the horizon (the sky model needs it above)");
    auto num = [&](const char* key, float def, float lo, float hi) {
      if (!j.contains(key)) return def;
      float v = r.number(j[key], where + "." + key);
      if (!(v >= lo && v <= hi)) throw r.err(where + "." + key, fmt::format("must be between {} and {}", lo, hi));
      return v;
    };
    sky.turbidity = num("turbidity", 3.f, 1.f, 10.f);
    if (j.contains("resolution")) {
      sky.resolution = r.integer(j["resolution"], where + ".resolution");
      if (sky.resolution < 8 || sky.resolution > 8192) throw r.err(where + ".resolution", "must be between 8 and 8192");
    }
    sky.skyScale = num(t == "sky" ? "scale" : "sky_scale", 1.f, 0.f, 1e30f);
    sky.sunScale = num(t == "sun" ? "scale" : "sun_scale", 1.f, 0.f, 1e30f);
    sky.sunRadiusScale = num(t == "sun" ? "radius_scale" : "sun_radius_scale", 1.f, 0.f, 300.f);
    if (t != "sun") {
      if (scene.hasEnvironment) throw r.err(where, "only one environment light (environment, sky or sunsky) is allowed");
      scene.hasEnvironment = true;
      bakeSky(sky, scene.environment);
    }
    if (t != "sky") scene.directionalLights.push_back(makeSun(sky));
  } else {
    throw r.err(where + ".type", "unknown light type '" + t + "' (use point, spot, directional, environment, sky, sun or sunsky)");
  }
}

// A blend's component without a bump map of its own takes `from`'s.
void bumpIfNone(Material& c, const Material& from) {
  if (c.bumpTexture >= 0) return;
  c.bumpTexture = from.bumpTexture;
  c.bumpScale = from.bumpScale;
}

// A material of the "materials" block (docs/scene-format.md, "Materials (JSON)"): Mitsuba's
// BSDF names and parameters.
// `texture(file, where)` loads an image named by a reflectance key and returns its index.
// A blend's components go to `parts`, its mixA and mixB their indices there (addMaterial
// moves them into the scene); `component`: this is one (no emission or opacity of its own).
Material parseMaterial(const JsonReader& r, const json& j, const std::string& name,
                       const std::function<int(const std::string&, const std::string&)>& texture,
                       std::vector<Material>& parts, int depth = 0) {
  std::string where = "materials." + name;
  if (depth > Material::kMaxMixDepth) throw r.err(where, "blends nest too deep (more than 64)");
  const bool component = depth > 0;
  if (!j.is_object()) throw r.err(where, "expected an object");
  const json& type = r.need(j, where, "type");
  if (!type.is_string()) throw r.err(where + ".type", "expected a string");
  std::string t = type.get<std::string>();
  Material m;
  auto albedo = [&](const char* key, RGB def) {
    if (!j.contains(key)) return def;
    RGB c = r.color(j[key], where + "." + key);
    if (maxComponent(c) > 1.f) throw r.err(where + "." + key, "must not exceed 1 (the surface would create energy)");
    return c;
  };
  auto positive = [&](const char* key, float def) {
    if (!j.contains(key)) return def;
    float v = r.number(j[key], where + "." + key);
    if (!(v > 0.f)) throw r.err(where + "." + key, "must be positive");
    return v;
  };
  // eta, or int_ior / ext_ior (numbers or Mitsuba's names): the interior's index over the exterior's.
  auto ior = [&](float defInt) {
    auto one = [&](const char* key, float def) {
      if (!j.contains(key)) return def;
      if (j[key].is_string()) {
        auto v = namedIor(j[key].get<std::string>());
        if (!v) throw r.err(where + "." + key, "unknown index of refraction '" + j[key].get<std::string>() + "'");
        return *v;
      }
      return positive(key, def);
    };
    if (j.contains("eta")) {
      if (j.contains("int_ior") || j.contains("ext_ior")) throw r.err(where, "give eta or int_ior/ext_ior, not both");
      return positive("eta", 1.f);
    }
    return one("int_ior", defInt) / one("ext_ior", 1.000277f);
  };
  auto alpha = [&](float def) {
    m.alpha = positive("alpha", def);
    if (m.alpha > 4.f) throw r.err(where + ".alpha", "must be at most 4");
  };
  auto roughness = [&]() {
    alpha(0.1f);
    // Anisotropic: alpha_u along dp/du and alpha_v along dp/dv (Mitsuba's alphaU, alphaV).
    if (j.contains("alpha_u") || j.contains("alpha_v")) {
      if (j.contains("alpha")) throw r.err(where, "give alpha or alpha_u/alpha_v, not both");
      m.alpha = positive("alpha_u", 0.1f);
      float v = positive("alpha_v", 0.1f);
      if (m.alpha > 4.f || v > 4.f) throw r.err(where, "alpha_u and alpha_v must be at most 4");
      m.alphaV = v != m.alpha ? v : 0.f;
    }
    m.distribution = Microfacet::Beckmann;  // Mitsuba's default
    if (j.contains("distribution")) {
      const json& d = j["distribution"];
      std::string s = d.is_string() ? d.get<std::string>() : std::string();
      if (s == "ggx")
        m.distribution = Microfacet::GGX;
      else if (s != "beckmann")
        throw r.err(where + ".distribution", "expected \"ggx\" or \"beckmann\"");
    }
  };
  auto flag = [&](const char* key, bool def) {
    if (!j.contains(key)) return def;
    if (!j[key].is_boolean()) throw r.err(where + "." + key, "expected true or false");
    return j[key].get<bool>();
  };
  std::initializer_list<const char*> common = {"type", "twosided", "emission", "emission_scale", "opacity", "bump",
                                               "bump_scale"};
  auto keys = [&](std::initializer_list<const char*> extra) {
    std::vector<const char*> all(common);
    all.insert(all.end(), extra.begin(), extra.end());
    std::set<std::string> ok(all.begin(), all.end());
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!ok.count(it.key())) throw r.err(where, "unknown key '" + it.key() + "' for type " + t);
  };
  // A diffuse reflectance may be an image file (sRGB, relative to the scene file) instead.
  auto diffuseAlbedo = [&](const char* key) {
    if (j.contains(key) && j[key].is_string()) {
      m.kdTexture = texture(j[key].get<std::string>(), where + "." + key);
      return rgb(1.f);
    }
    return albedo(key, rgb(0.5f));
  };
  if (t == "diffuse") {
    keys({"reflectance"});
    m.kd = diffuseAlbedo("reflectance");
  } else if (t == "roughdiffuse") {
    keys({"reflectance", "alpha"});
    m.type = BsdfType::RoughDiffuse;
    m.kd = diffuseAlbedo("reflectance");
    alpha(0.2f);  // Mitsuba's default
  } else if (t == "phong") {
    keys({"kd", "ks", "ns"});
    m.kd = diffuseAlbedo("kd");
    m.ks = albedo("ks", RGB{});
    m.ns = positive("ns", 1.f);
    if (maxComponent(m.kd + m.ks) > 1.f) throw r.err(where, "kd + ks exceeds 1 (the surface would create energy)");
  } else if (t == "conductor" || t == "roughconductor") {
    if (t == "conductor")
      keys({"material", "eta", "k", "specular_reflectance"});
    else
      keys({"material", "eta", "k", "specular_reflectance", "alpha", "alpha_u", "alpha_v", "distribution"});
    m.type = BsdfType::Conductor;
    ComplexIor c = *namedConductor("Cu");  // Mitsuba's default
    if (j.contains("material")) {
      if (j.contains("eta") || j.contains("k")) throw r.err(where, "give material or eta/k, not both");
      std::string n = j["material"].is_string() ? j["material"].get<std::string>() : std::string();
      auto named = namedConductor(n);
      if (!named) throw r.err(where + ".material", "unknown conductor '" + n + "' (known: " + namedConductorList() + ")");
      c = *named;
    } else if (j.contains("eta") || j.contains("k")) {
      c.eta = j.contains("eta") ? r.color(j["eta"], where + ".eta") : RGB{};
      c.k = j.contains("k") ? r.color(j["k"], where + ".k") : RGB{};
      if (!(maxComponent(c.eta) > 0.f || maxComponent(c.k) > 0.f)) throw r.err(where + ".eta", "eta and k are both 0");
    }
    m.etaC = c.eta;
    m.kC = c.k;
    m.ks = albedo("specular_reflectance", rgb(1.f));
    if (t == "roughconductor") roughness();
  } else if (t == "plastic" || t == "roughplastic") {
    if (t == "plastic")
      keys({"diffuse_reflectance", "specular_reflectance", "eta", "int_ior", "ext_ior", "nonlinear"});
    else
      keys({"diffuse_reflectance", "specular_reflectance", "eta", "int_ior", "ext_ior", "nonlinear", "alpha", "alpha_u",
            "alpha_v", "distribution"});
    m.type = BsdfType::Plastic;
    m.kd = diffuseAlbedo("diffuse_reflectance");
    m.ks = albedo("specular_reflectance", rgb(1.f));
    m.eta = ior(1.49f);  // polypropylene, Mitsuba's default
    m.nonlinear = flag("nonlinear", false);
    if (t == "roughplastic") roughness();
  } else if (t == "dielectric" || t == "thindielectric" || t == "roughdielectric") {
    if (t == "roughdielectric")
      keys({"eta", "int_ior", "ext_ior", "specular_reflectance", "specular_transmittance", "alpha", "alpha_u", "alpha_v",
            "distribution"});
    else
      keys({"eta", "int_ior", "ext_ior", "specular_reflectance", "specular_transmittance"});
    m.type = t == "dielectric" ? BsdfType::Dielectric : t == "thindielectric" ? BsdfType::ThinDielectric : BsdfType::RoughDielectric;
    if (t == "roughdielectric") roughness();
    m.eta = ior(1.5046f);  // BK7, Mitsuba's default
    if (t == "roughdielectric" && m.eta == 1.f)
      throw r.err(where, "the indices inside and outside must differ (rough glass of index 1 refracts nothing)");
    m.ks = albedo("specular_reflectance", rgb(1.f));
    m.kt = albedo("specular_transmittance", rgb(1.f));
  } else if (t == "blend") {
    // Mitsuba's blendbsdf: (1 - weight) the first + weight the second, each point drawing one.
    keys({"weight", "bsdfs"});
    if (j.contains("twosided")) throw r.err(where + ".twosided", "belongs to a blend's components, not to the blend");
    float weight = 0.5f;
    if (j.contains("weight")) {
      if (j["weight"].is_string()) {
        m.mixWeightTexture = texture(j["weight"].get<std::string>(), where + ".weight");
        weight = 1.f;
      } else {
        weight = r.number(j["weight"], where + ".weight");
        if (!(weight >= 0.f && weight <= 1.f)) throw r.err(where + ".weight", "must be between 0 and 1");
      }
    }
    const json& b = r.need(j, where, "bsdfs");
    if (!b.is_array() || b.size() != 2) throw r.err(where + ".bsdfs", "expected two materials (objects)");
    int index[2];
    for (size_t k = 0; k < 2; ++k) {
      Material c = parseMaterial(r, b[k], name + ".bsdfs[" + std::to_string(k) + "]", texture, parts, depth + 1);
      parts.push_back(c);
      index[k] = int(parts.size()) - 1;
    }
    // Depth: the components are at most kMaxMixDepth - 1 deep (checked as they were parsed).
    m.mixOf(index[0], parts[size_t(index[0])], index[1], parts[size_t(index[1])], weight);
  } else {
    throw r.err(where + ".type", "unknown material type '" + t +
                                     "' (use diffuse, roughdiffuse, phong, conductor, roughconductor, plastic, roughplastic, dielectric, roughdielectric, thindielectric or blend)");
  }
  if (component)
    for (const char* k : {"emission", "emission_scale", "opacity"})
      if (j.contains(k)) throw r.err(where + "." + k, "a blend's component takes none (give it to the blend)");
  m.twoSided = flag("twosided", true);
  // Emission: a color, or an image (its texels times emission_scale, default 1).
  if (j.contains("emission")) {
    if (j["emission"].is_string()) {
      m.keTexture = texture(j["emission"].get<std::string>(), where + ".emission");
      m.ke = rgb(1.f);
    } else {
      m.ke = r.color(j["emission"], where + ".emission");
    }
  }
  if (j.contains("emission_scale")) {
    if (m.keTexture < 0) throw r.err(where + ".emission_scale", "scales an emission image (give \"emission\" a file)");
    const json& k = j["emission_scale"];
    m.ke = k.is_number() ? rgb(r.number(k, where + ".emission_scale")) : r.color(k, where + ".emission_scale");
    if (m.ke.r < 0.f) throw r.err(where + ".emission_scale", "must not be negative");
  }
  // Opacity (Mitsuba's mask): a number in [0, 1] or an image (its channel average).
  if (j.contains("opacity")) {
    if (j["opacity"].is_string()) {
      m.opacityTexture = texture(j["opacity"].get<std::string>(), where + ".opacity");
    } else {
      m.opacity = r.number(j["opacity"], where + ".opacity");
      if (!(m.opacity >= 0.f && m.opacity <= 1.f)) throw r.err(where + ".opacity", "must be between 0 and 1");
    }
  }
  // A bump map: a height image, its luminance times bump_scale.
  if (j.contains("bump")) {
    if (!j["bump"].is_string()) throw r.err(where + ".bump", "expected a height image file name");
    m.bumpTexture = texture(j["bump"].get<std::string>(), where + ".bump");
    if (j.contains("bump_scale")) m.bumpScale = r.number(j["bump_scale"], where + ".bump_scale");
  } else if (j.contains("bump_scale")) {
    throw r.err(where + ".bump_scale", "scales a bump map (give \"bump\" a file)");
  }
  // A blend's bump map bumps its components (the points see theirs) that have none.
  if (m.bumpTexture >= 0) forEachComponent(parts, m, [&](Material& c) { bumpIfNone(c, m); });
  return m;
}

// A named material and its blend's components into the scene: the components at its end,
// their indices moved there; the material itself at `at` (-1: after them). Its index.
int addMaterial(Scene& scene, Material m, const std::vector<Material>& parts, const std::string& name, int at = -1) {
  const int offset = int(scene.materials.size());
  auto move = [&](Material& x) {
    if (!x.mixed()) return;
    x.mixA += offset;
    x.mixB += offset;
  };
  for (size_t k = 0; k < parts.size(); ++k) {
    Material c = parts[k];
    move(c);
    scene.materials.push_back(c);
    scene.materialNames.push_back(name + " (component " + std::to_string(k) + ")");
  }
  move(m);
  if (at >= 0) {
    scene.materials[size_t(at)] = m;
    return at;
  }
  scene.materials.push_back(m);
  scene.materialNames.push_back(name);
  return int(scene.materials.size()) - 1;
}

void parsePortal(const JsonReader& r, const json& j, size_t index, Scene& scene) {
  std::string where = "portals[" + std::to_string(index) + "]";
  r.onlyKeys(j, where, {"corners"});
  const json& c = r.need(j, where, "corners");
  if (!c.is_array() || c.size() != 4) throw r.err(where + ".corners", "expected 4 corners [[x,y,z], ...]");
  Vec3f p[4];
  for (int k = 0; k < 4; ++k) p[k] = r.vec3(c[size_t(k)], where + ".corners[" + std::to_string(k) + "]");
  Portal portal;
  portal.corner = p[0];
  portal.e1 = p[1] - p[0];
  portal.e2 = p[3] - p[0];
  Vec3f n = cross(portal.e1, portal.e2);
  portal.area = length(n);
  float size = std::max(length(portal.e1), length(portal.e2));
  if (!(portal.area > 1e-8f * size * size) || !(size > 0.f)) throw r.err(where + ".corners", "the portal has no area");
  if (length(p[0] + p[2] - p[1] - p[3]) > 1e-4f * size)
    throw r.err(where + ".corners", "must form a parallelogram (corner 0 + corner 2 = corner 1 + corner 3)");
  portal.n = n * (1.f / portal.area);
  scene.portals.push_back(portal);
}

}  // namespace

void loadEnvironmentMap(const std::string& referrer, const std::string& file, EnvironmentLight& env) {
  Texture tex;
  loadTexture(referrer, file, tex);
  if (size_t(tex.width) * size_t(tex.height) > (size_t(1) << 26))
    throw fileError(file, "environment map of " + std::to_string(tex.width) + "x" + std::to_string(tex.height) +
                              " texels is too large (at most 2^26 texels)");
  env.width = tex.width;
  env.height = tex.height;
  env.texels = std::move(tex.texels);
}

void checkResolution(const std::string& path, int width, int height) {
  if (width <= 0 || height <= 0 || width > kMaxResolution || height > kMaxResolution)
    throw fileError(path, "resolution " + std::to_string(width) + "x" + std::to_string(height) +
                              " is out of range (1 to " + std::to_string(kMaxResolution) + " per side)");
}

LoadedScene loadScene(const std::string& path, bool strict) {
  if (lowerExtension(path) == ".xml") return loadMitsubaScene(path, strict);
  if (lowerExtension(path) == ".gltf" || lowerExtension(path) == ".glb") return loadGltfScene(path, strict);
  if (fs::is_directory(path)) throw fileError(path, "is a directory, expected a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fileError(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();

  json root;
  try {
    root = json::parse(ss.str());
  } catch (const json::exception& e) {  // parse errors, and numbers too large for a double
    std::string msg = e.what();
    auto pos = msg.find("] ");
    throw fileError(path, "invalid JSON: " + (pos == std::string::npos ? msg : msg.substr(pos + 2)));
  }
  JsonReader r{path};
  LoadedScene out;
  out.files.push_back(path);
  Scene& scene = out.scene;
  scene.sourcePath = path;
  r.onlyKeys(root, "scene", {"camera", "meshes", "materials", "lights", "portals", "render"});
  parseCamera(r, r.need(root, "scene", "camera"), scene);

  std::map<std::string, Material> named;
  std::map<std::string, std::vector<Material>> namedParts;  // a blend's components
  if (root.contains("materials")) {
    const json& mats = root["materials"];
    if (!mats.is_object()) throw r.err("materials", "expected an object of named materials");
    fs::path base = fs::path(path).parent_path();
    auto texture = [&](const std::string& file, const std::string& where) {
      std::string texPath = (base / file).string();
      if (!fs::exists(texPath)) throw r.err(where, "texture '" + texPath + "' not found");
      return addTexture(scene, path, texPath, &out.files);
    };
    for (auto it = mats.begin(); it != mats.end(); ++it)
      named[it.key()] = parseMaterial(r, it.value(), it.key(), texture, namedParts[it.key()]);
  }
  const json& meshes = r.need(root, "scene", "meshes");
  if (!meshes.is_array()) throw r.err("meshes", "expected an array");
  fs::path dir = fs::path(path).parent_path();
  std::map<std::string, int> namedIndex;  // named material -> scene material, for meshes' "material"
  std::set<int> given;  // the scene materials they added (a blend's components too)
  for (size_t i = 0; i < meshes.size(); ++i) {
    std::string where = "meshes[" + std::to_string(i) + "]";
    r.onlyKeys(meshes[i], where, {"obj", "material"});
    const json& obj = r.need(meshes[i], where, "obj");
    if (!obj.is_string()) throw r.err(where + ".obj", "expected a file name");
    std::string objPath = (dir / obj.get<std::string>()).string();
    if (!fs::exists(objPath)) throw r.err(where + ".obj", "file '" + objPath + "' not found");
    size_t firstTri = scene.triangleCount();
    std::string meshExt = lowerExtension(objPath);
    if (meshExt == ".gltf" || meshExt == ".glb") {
      appendGltf(scene, objPath, &out.warnings);
      out.files.push_back(objPath);
    } else {
      appendObj(scene, objPath, &out.files);
    }
    if (meshes[i].contains("material")) {
      const json& mj = meshes[i]["material"];
      if (!mj.is_string()) throw r.err(where + ".material", "expected a material name");
      std::string mn = mj.get<std::string>();
      auto it = named.find(mn);
      if (it == named.end()) throw r.err(where + ".material", "names no material of the \"materials\" block ('" + mn + "')");
      auto idx = namedIndex.find(mn);
      if (idx == namedIndex.end()) {
        const int first = int(scene.materials.size());
        idx = namedIndex.emplace(mn, addMaterial(scene, it->second, namedParts[mn], mn)).first;
        for (int k = first; k < int(scene.materials.size()); ++k) given.insert(k);  // a blend's components too
      }
      for (size_t t = firstTri; t < scene.triangleCount(); ++t) scene.triMaterial[t] = idx->second;
    }
  }
  // A named material replaces the MTL material of the same name (its Ke and map_Kd kept
  // unless it gives its own emission).
  for (size_t i = 0, count = scene.materials.size(); i < count; ++i) {
    auto it = named.find(scene.materialNames[i]);
    if (it == named.end() || given.count(int(i))) continue;
    Material m = it->second;
    if (!root["materials"][scene.materialNames[i]].contains("emission")) m.ke = scene.materials[i].ke;
    if (m.kdTexture < 0) m.kdTexture = scene.materials[i].kdTexture;
    if (!root["materials"][scene.materialNames[i]].contains("emission")) m.keTexture = scene.materials[i].keTexture;
    if (m.opacityTexture < 0 && !root["materials"][scene.materialNames[i]].contains("opacity")) {
      m.opacityTexture = scene.materials[i].opacityTexture;
      m.opacity = scene.materials[i].opacity;
    }
    if (m.bumpTexture < 0) {
      m.bumpTexture = scene.materials[i].bumpTexture;
      m.bumpScale = scene.materials[i].bumpScale;
    }
    const std::string name = scene.materialNames[i];  // a copy: addMaterial adds names
    // A blend: what it took from the MTL (its diffuse texture, bump map) goes on to its
    // components that have none.
    std::vector<Material> parts = namedParts[name];
    forEachComponent(parts, m, [&](Material& c) {
      if (c.kdTexture < 0) c.kdTexture = m.kdTexture;
      bumpIfNone(c, m);
    });
    addMaterial(scene, m, parts, name, int(i));
  }

  if (root.contains("lights")) {
    const json& lights = root["lights"];
    if (!lights.is_array()) throw r.err("lights", "expected an array");
    for (size_t i = 0; i < lights.size(); ++i) parseLight(r, lights[i], i, scene, out.files);
  }
  if (root.contains("portals")) {
    const json& portals = root["portals"];
    if (!portals.is_array()) throw r.err("portals", "expected an array");
    for (size_t i = 0; i < portals.size(); ++i) parsePortal(r, portals[i], i, scene);
    if (!scene.portals.empty() && scene.directionalLights.empty() && !scene.hasEnvironment)
      throw r.err("portals", "portals let in directional and environment light, and the scene has neither");
    // A reversed corner order turns a portal outward and leaves the interior dark.
    bool facesCamera = false;
    for (const Portal& p : scene.portals) facesCamera |= dot(scene.camera.eye - p.corner, p.n) > 0.f;
    if (!scene.portals.empty() && !facesCamera)
      out.warnings.push_back(path + ": portals: the camera is behind every portal (a portal's normal, cross(c1 - c0, c3 - c0), "
                                    "points into the interior: are its corners in reverse order?)");
  }
  if (root.contains("render")) {
    if (!root["render"].is_object()) throw r.err("render", "expected an object");
    out.renderDefaults = root["render"];
  }
  scene.finalize();
  if (scene.lights.empty()) throw fileError(path, "scene has no lights (no emissive triangles, point, directional or environment lights)");
  return out;
}

}  // namespace plc
