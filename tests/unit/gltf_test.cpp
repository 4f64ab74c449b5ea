// glTF 2.0 scenes (scene/gltf_loader.cpp): node transforms, materials on plc's BSDFs, the
// camera, KHR_lights_punctual, and a glTF mesh inside a JSON scene. Files are written here
// (one triangle in an embedded base64 buffer); tests/stat/mitsuba_test.cpp renders the
// exported Cornell box.
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <fmt/core.h>
#include <stb_image_write.h>

#include <cmath>
#include <algorithm>
#include <cstring>

#include "accel/tracer.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "image/image_io.h"
#include "lightcuts/vpl_shading.h"
#include "render/surface.h"
#include "scene/scene_loader.h"
#include "test_util.h"
#include "vpl/vpl_generator.h"

namespace plc {
namespace {

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) v |= uint32_t(uint8_t(in[i + 1])) << 8;
    if (i + 2 < in.size()) v |= uint32_t(uint8_t(in[i + 2]));
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? t[v & 63] : '=';
  }
  return out;
}

// A glTF with one triangle (0,0,0) (1,0,0) (0,1,0) in mesh 0, `nodes` and `extra` top-level
// JSON (materials, cameras, extensions), written to dir/name.
std::string writeGltf(const test::TempDir& dir, const std::string& name, const std::string& nodes,
                      const std::string& extra, int material = 0) {
  float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::string bytes(reinterpret_cast<const char*>(p), sizeof p);
  std::string j = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": )" + nodes +
                  R"(, "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": )" + std::to_string(material) +
                  R"(}]}], "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
      "min": [0, 0, 0], "max": [1, 1, 0]}], "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
      "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
                  base64(bytes) + "\"}]" + extra + "}";
  test::writeFile(dir.file(name), j);
  return dir.file(name);
}

const char* kMaterials = R"(, "materials": [
    {"name": "gold", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.8, 0.3, 1], "metallicFactor": 1, "roughnessFactor": 0.5}},
    {"name": "lamp", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1], "metallicFactor": 0, "roughnessFactor": 0.8},
     "emissiveFactor": [1, 0.5, 0.25], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}}])";

TEST(Gltf, NodeTransformsCameraAndLights) {
  test::TempDir dir;
  // Node 0: translated by (0, 0, 2) and scaled by 2, with a child camera 10 up the z axis and a
  // rotated child light (a quaternion turning -z to -y: 90 degrees about x).
  // Appended rather than built with operator+, which GCC 12 misreads (-Warray-bounds, PR 105651).
  std::string extra = kMaterials;
  extra += R"(, "cameras": [{"type": "perspective", "perspective":
      {"yfov": 0.5, "aspectRatio": 2, "znear": 0.1}}], "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "spot", "intensity": 683, "color": [1, 1, 1],
      "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.4}}]}})";
  std::string f = writeGltf(dir, "s.gltf", R"([
      {"mesh": 0, "translation": [0, 0, 2], "scale": [2, 2, 2], "children": [1, 2]},
      {"camera": 0, "translation": [0, 0, 5]},
      {"rotation": [0.7071068, 0, 0, 0.7071068], "extensions": {"KHR_lights_punctual": {"light": 0}}}])",
                            extra, 1);
  LoadedScene ls = loadScene(f);
  const Scene& s = ls.scene;
  ASSERT_EQ(s.triangleCount(), 1u);
  EXPECT_NEAR(s.vertex(0, 1).x, 2.f, 1e-6f);
  EXPECT_NEAR(s.vertex(0, 1).z, 2.f, 1e-6f);
  EXPECT_NEAR(s.camera.eye.z, 12.f, 1e-5f);  // 2 + 2 x 5: the parent's scale applies
  EXPECT_NEAR(s.camera.forward.z, -1.f, 1e-5f);
  EXPECT_NEAR(s.camera.tanHalfFov, std::tan(0.25f), 1e-5f);
  EXPECT_EQ(s.camera.width, 2 * s.camera.height);
  ASSERT_EQ(s.pointLights.size(), 1u);
  const PointLight& spot = s.pointLights[0];
  EXPECT_NEAR(spot.intensity.g, 1.f, 1e-6f);  // 683 cd at 683 lm/W: 1 W/sr
  EXPECT_NEAR(spot.spotAxis.y, 1.f, 1e-5f);   // -z turned 90 degrees about x
  EXPECT_NEAR(spot.cutoff, 0.4f, 2e-3f);
  EXPECT_NEAR(spot.beam, 0.2f, 2e-3f);
  // The material: rough plastic over the base colour, emissive times its strength.
  const Material& m = s.material(0);
  EXPECT_EQ(m.type, BsdfType::Plastic);
  EXPECT_NEAR(m.alpha, 0.64f, 1e-6f);
  EXPECT_FLOAT_EQ(m.kd.b, 0.6f);
  EXPECT_FLOAT_EQ(m.ke.g, 2.f);
  EXPECT_EQ(s.emitters.size(), 1u);
}

TEST(Gltf, MetalsAndAJsonSceneThatUsesAGltfMesh) {
  test::TempDir dir;
  writeGltf(dir, "m.gltf", R"([{"mesh": 0}])", kMaterials, 0);
  test::writeFile(dir.file("s.json"), R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "m.gltf"}],
    "lights": [{"type": "point", "position": [0,0,1], "intensity": [1,1,1]}]})");
  LoadedScene ls = loadScene(dir.file("s.json"));
  const Material& m = ls.scene.material(0);
  EXPECT_EQ(m.type, BsdfType::Conductor);
  EXPECT_NEAR(m.alpha, 0.25f, 1e-6f);
  // A real index whose normal-incidence Fresnel reflectance is the base colour.
  float eta = m.etaC.g, f0 = (eta - 1.f) * (eta - 1.f) / ((eta + 1.f) * (eta + 1.f));
  EXPECT_NEAR(f0, 0.8f, 1e-4f);
  EXPECT_NE(std::find(ls.files.begin(), ls.files.end(), dir.file("m.gltf")), ls.files.end());
}

// Textures: a metallic-roughness image makes the metal-or-not choice and the roughness per
// point (linear, read from its blue and green channels); a metal's base colour texture is
// kept; the normal texture is linear with its scale; MASK is a cutoff on the base alpha.
TEST(Gltf, MetallicRoughnessNormalAndMaskTextures) {
  test::TempDir dir;
  unsigned char px[8] = {10, 128, 255, 200, 20, 64, 0, 100};  // 2x1 RGBA
  ASSERT_NE(stbi_write_png(dir.file("t.png").c_str(), 2, 1, 4, px, 8), 0);
  std::string f = writeGltf(dir, "s.gltf", R"([{"mesh": 0, "children": [1]},
      {"translation": [0, 0, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}])", R"(, "images": [{"uri": "t.png"}],
      "textures": [{"source": 0}], "materials": [
    {"name": "mr", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "baseColorTexture": {"index": 0},
     "metallicFactor": 1, "roughnessFactor": 0.5, "metallicRoughnessTexture": {"index": 0}},
     "normalTexture": {"index": 0, "scale": 0.5}, "alphaMode": "MASK", "alphaCutoff": 0.6}],
      "extensionsUsed": ["KHR_lights_punctual"], "extensions": {"KHR_lights_punctual": {"lights":
      [{"type": "point", "intensity": 683}]}})");
  LoadedScene ls = loadScene(f);
  const Scene& s = ls.scene;
  const Material& m = s.material(0);
  EXPECT_TRUE(m.metallicRoughness);
  EXPECT_FLOAT_EQ(m.metallic, 1.f);
  EXPECT_FLOAT_EQ(m.roughness, 0.5f);
  ASSERT_GE(m.metallicTexture, 0);
  ASSERT_GE(m.kdTexture, 0);
  ASSERT_GE(m.normalTexture, 0);
  EXPECT_EQ(m.metallicTexture, m.roughnessTexture);
  EXPECT_EQ(m.metallicTexture, m.normalTexture);  // one linear copy of the image
  EXPECT_NE(m.kdTexture, m.metallicTexture);       // and one sRGB-decoded
  const Texture& lin = s.textures[size_t(m.metallicTexture)];
  EXPECT_NEAR(lin.texels[0].b, 1.f, 1e-6f);
  EXPECT_NEAR(lin.texels[0].g, 128 / 255.f, 1e-6f);
  EXPECT_NEAR(s.textures[size_t(m.kdTexture)].texels[0].g, srgbDecode(128 / 255.f), 1e-6f);
  EXPECT_FLOAT_EQ(m.normalScale, 0.5f);
  EXPECT_FLOAT_EQ(m.opacityCutoff, 0.6f);
  ASSERT_GE(m.opacityTexture, 0);
  EXPECT_NEAR(s.textures[size_t(m.opacityTexture)].texels[1].r, 100 / 255.f, 1e-6f);
  EXPECT_TRUE(m.masked());
  // No warnings about these textures any more.
  for (const std::string& w : ls.warnings) EXPECT_EQ(w.find("texture"), std::string::npos) << w;
}

// The bundled Cornell box with the glTF file dir/gltf (a floor) in it, as a JSON scene.
Scene cornellBoxWith(const test::TempDir& dir, const std::string& gltf) {
  std::string json = dir.file(gltf + ".json");
  test::writeFile(json, R"({"camera": {"eye": [0, -4, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": ")" + test::sourcePath("scenes/cornell-box/cornell_diffuse_area.obj") +
                            R"("}, {"obj": ")" + gltf + R"("}]})");
  return loadScene(json).scene;
}

// Glossy VPLs on a surface whose BSDF textures set per point (metallic, roughness) emit with
// the point's parameters, as the camera's paths see them: a Cornell box whose floor is a glTF
// rough metal leaves the same VPLs, giving the same light at every receiver, whether the
// metal and its roughness come from factors or from a uniform metallic-roughness texture.
// (The VPLs' lobes had used the material's factors, a plastic's, and lightcuts converged 3%
// dark on such a scene.)
TEST(Gltf, TexturedMetalLeavesTheVplsOfTheSameUntexturedMetal) {
  test::TempDir dir;
  unsigned char white[4] = {255, 255, 255, 255}, mr[4] = {0, 153, 255, 255};  // roughness 0.6, metallic 1
  ASSERT_NE(stbi_write_png(dir.file("white.png").c_str(), 1, 1, 4, white, 4), 0);
  ASSERT_NE(stbi_write_png(dir.file("mr.png").c_str(), 1, 1, 4, mr, 4), 0);
  const char* floorNode = R"([{"mesh": 0, "translation": [-1.2, -1.2, -1.27], "scale": [2.4, 2.4, 1]}])";
  writeGltf(dir, "textured.gltf", floorNode, R"(, "images": [{"uri": "white.png"}, {"uri": "mr.png"}],
      "textures": [{"source": 0}, {"source": 1}], "materials": [{"name": "metal", "pbrMetallicRoughness":
      {"baseColorFactor": [1, 1, 1, 1], "baseColorTexture": {"index": 0}, "metallicFactor": 1, "roughnessFactor": 1,
       "metallicRoughnessTexture": {"index": 1}}}])");
  writeGltf(dir, "plain.gltf", floorNode, R"(, "materials": [{"name": "metal", "pbrMetallicRoughness":
      {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 1, "roughnessFactor": 0.6}}])");
  std::vector<Scene> scenes;
  for (const char* g : {"textured", "plain"}) {
    scenes.push_back(cornellBoxWith(dir, std::string(g) + ".gltf"));
  }
  ASSERT_TRUE(std::any_of(scenes[0].materials.begin(), scenes[0].materials.end(),
                          [](const Material& m) { return m.metallicRoughness; }));
  std::vector<VplSet> sets;
  for (const Scene& sc : scenes) {
    Tracer tracer(sc);
    VplSettings vs;
    vs.count = 4000;
    vs.seed = 3;
    sets.push_back(generateVpls(sc, tracer, vs));
  }
  ASSERT_EQ(sets[0].glossy.size(), sets[1].glossy.size());
  ASSERT_GT(sets[0].glossy.size(), 200u) << "the floor leaves glossy VPLs";
  Pcg32 rng = makeRng(4, 4);
  int lit = 0;
  for (size_t j = 0; j < sets[0].glossy.size(); ++j) {
    const GlossyVpl &a = sets[0].glossy[j], &b = sets[1].glossy[j];
    ASSERT_EQ(lengthSquared(a.p - b.p), 0.f) << j;
    for (int k = 0; k < 4; ++k) {
      ShadingPoint sp;
      sp.p = Vec3f{2.2f * rng.next() - 1.1f, 2.2f * rng.next() - 1.1f, 2.2f * rng.next() - 1.1f};
      sp.ng = sampleUniformSphere(rng.next(), rng.next());
      sp.wo = sp.ng;
      sp.bsdf = Bsdf::make(sp.ng, rgb(0.5f), RGB{}, 1.f);
      float va = maxComponent(vplContribution(sp, a, kInfinity, sets[0].materials()));
      float vb = maxComponent(vplContribution(sp, b, kInfinity, sets[1].materials()));
      ASSERT_NEAR(va, vb, 1e-5f * std::max(1.f, vb)) << "VPL " << j << " receiver " << k;
      lit += vb > 0.f;
    }
  }
  EXPECT_GT(lit, 100);
}

// With a texture that varies over the surface (a metal with probability 0 to 1, roughness 0.3
// to 0.9), every glossy VPL there names the parameters of its own point, across the generator's chunks (which
// renumber them when they are joined): found again by a ray back to the VPL's point.
TEST(Gltf, TexturedVplsNameTheirOwnPointsParameters) {
  test::TempDir dir;
  unsigned char mr[16] = {0, 77, 255, 255, 0, 230, 0, 255, 0, 115, 255, 255, 0, 191, 0, 255};  // 4x1
  ASSERT_NE(stbi_write_png(dir.file("mr.png").c_str(), 4, 1, 4, mr, 16), 0);
  float data[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1};  // positions, then uvs
  std::string bytes(reinterpret_cast<const char*>(data), sizeof data);
  test::writeFile(dir.file("floor.gltf"), R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0, "translation": [-1.2, -1.2, -1.27], "scale": [2.4, 2.4, 1]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
    "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" + base64(bytes) + R"("}],
    "images": [{"uri": "mr.png"}], "textures": [{"source": 0}], "materials": [{"name": "mr", "pbrMetallicRoughness":
      {"baseColorFactor": [0.9, 0.8, 0.5, 1], "metallicFactor": 1, "roughnessFactor": 1, "metallicRoughnessTexture": {"index": 0}}}]})");
  Scene scene = cornellBoxWith(dir, "floor.gltf");
  Tracer tracer(scene);
  VplSettings vs;
  vs.count = 6000;
  vs.seed = 8;
  VplSet set = generateVpls(scene, tracer, vs);
  const uint32_t materials = uint32_t(scene.bsdfParams.size());
  ASSERT_GT(set.ownParams.size(), materials + 100) << "the texture varies: many points' parameters";
  int checked = 0, agree = 0, metals = 0;
  double expectedMetals = 0, lowExpected = 0;
  int low = 0, lowMetals = 0;
  for (const GlossyVpl& v : set.glossy) {
    // One microfacet VPL a point, metal or not (a plastic's base leaves another).
    if (lobeMaterial(v.lobe) < materials || lobeKind(v.lobe) != EmissionLobe::Microfacet) continue;
    ASSERT_LT(lobeMaterial(v.lobe), set.ownParams.size());
    const BsdfParams& got = set.materials()[lobeMaterial(v.lobe)];
    Ray back = spawnRay(v.p + v.n * 1e-3f, v.n, -v.n);
    back.o = v.p + v.n * 1e-3f;
    Hit hit;
    ASSERT_TRUE(tracer.intersect(back, hit));
    SurfacePoint sp = surfacePoint(scene, back, hit);
    ASSERT_TRUE(sp.material->metallicRoughness);
    // The point is a metal with probability metallic (the light path drew it): the VPL's
    // parameters are the metal's or the non-metal's there, as drawn.
    Vec2f uv = scene.uvAt(hit.prim, hit.b1, hit.b2);
    const float metallic = scene.textures[size_t(sp.material->metallicTexture)].lookup(uv.x, uv.y).b;
    RGB kd;
    sp.choice = 0.f;
    BsdfParams metal = metallicRoughnessAt(scene, sp, hit, kd);
    sp.choice = 1.f;
    BsdfParams other = metallicRoughnessAt(scene, sp, hit, kd);
    const BsdfParams& want = got.type == BsdfType::Conductor ? metal : other;
    ++checked;
    metals += got.type == BsdfType::Conductor;
    expectedMetals += metallic;
    if (metallic > 0.1f && metallic < 0.4f) {  // where rounding said "never a metal"
      ++low;
      lowMetals += got.type == BsdfType::Conductor;
      lowExpected += metallic;
    }
    agree += got.type == want.type && std::fabs(got.alpha - want.alpha) <= 1e-3f * want.alpha &&
             std::fabs(got.etaC.g - want.etaC.g) <= 1e-3f * std::max(1.f, want.etaC.g) &&
             (got.type == BsdfType::Conductor ? metallic > 0.f : metallic < 1.f);
  }
  ASSERT_GT(checked, 300);
  EXPECT_GT(metals, checked / 5);
  EXPECT_LT(metals, checked * 4 / 5);
  // As many metals as the points' metallic says (a binomial count's spread is under sqrt(n) / 2).
  EXPECT_NEAR(metals, expectedMetals, 2.0 * std::sqrt(double(checked)));
  // And where metallic is 0.1 to 0.4, metals at that rate, not none.
  ASSERT_GT(low, 40);
  EXPECT_NEAR(lowMetals, lowExpected, 2.0 * std::sqrt(double(low))) << lowMetals << " of " << low;
  EXPECT_GT(lowMetals, low / 20);
  EXPECT_GE(agree, checked * 99 / 100) << agree << " of " << checked;
}

// KHR_mesh_quantization (gltfpack's default output): integer positions as their values (the
// node's scale dequantizes them), normals as normalized bytes, texture coordinates as
// normalized shorts; and a sparse accessor's substitutions.
TEST(Gltf, QuantizedAndSparseAccessors) {
  test::TempDir dir;
  std::string bytes;
  auto put = [&](const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const int16_t pos[3][4] = {{0, 0, 0, 0}, {1000, 0, 0, 0}, {0, 1000, 0, 0}};  // 8-byte elements
  put(pos, sizeof pos);                                                      // 0..24
  const int8_t nrm[3][4] = {{0, 0, 127, 0}, {0, 0, 127, 0}, {0, -128, 0, 0}};
  put(nrm, sizeof nrm);  // 24..36
  const uint16_t uv[3][2] = {{0, 0}, {65535, 0}, {0, 65535}};
  put(uv, sizeof uv);  // 36..48
  const uint8_t sparseIndex[4] = {2, 0, 0, 0};
  put(sparseIndex, sizeof sparseIndex);  // 48..52
  const int16_t sparseValue[4] = {0, 2000, 0, 0};
  put(sparseValue, sizeof sparseValue);  // 52..60
  auto gltf = [&](const std::string& required, const std::string& sparse) {
    std::string j = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0, "scale": [0.001, 0.001, 0.001], "children": [1]}, {"translation": [0, 0, 1000], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
      "extensionsUsed": ["KHR_lights_punctual", "KHR_mesh_quantization"], "extensionsRequired": [)" + required + R"(],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}]}],
      "accessors": [
        {"bufferView": 0, "componentType": 5122, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1000, 1000, 0])" + sparse + R"(},
        {"bufferView": 1, "componentType": 5120, "normalized": true, "count": 3, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC2"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 24, "byteStride": 8},
                      {"buffer": 0, "byteOffset": 24, "byteLength": 12, "byteStride": 4},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 12},
                      {"buffer": 0, "byteOffset": 48, "byteLength": 4}, {"buffer": 0, "byteOffset": 52, "byteLength": 8}],
      "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" + base64(bytes) + R"("}]})";
    test::writeFile(dir.file("q.gltf"), j);
    return dir.file("q.gltf");
  };
  LoadedScene ls = loadScene(gltf(R"("KHR_mesh_quantization")", ""));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.triangleCount(), 1u);
  EXPECT_NEAR(s.vertex(0, 1).x, 1.f, 1e-6f);
  EXPECT_NEAR(s.vertex(0, 2).y, 1.f, 1e-6f);
  EXPECT_NEAR(s.cornerNormals[0].z, 1.f, 1e-6f);
  EXPECT_NEAR(s.cornerNormals[2].y, -1.f, 1e-6f);  // -128 is -1, as -127
  EXPECT_NEAR(s.cornerUVs[1].x, 1.f, 1e-6f);
  EXPECT_NEAR(s.cornerUVs[2].y, 0.f, 1e-6f);  // glTF's v = 1 is plc's 0
  for (const std::string& w : ls.warnings) EXPECT_EQ(w.find("quantization"), std::string::npos) << w;
  // Sparse: vertex 2's position replaced by (0, 2000, 0).
  LoadedScene sp = loadScene(gltf("", R"(, "sparse": {"count": 1, "indices": {"bufferView": 3, "componentType": 5121},
      "values": {"bufferView": 4}})"));
  ASSERT_EQ(sp.scene.triangleCount(), 1u);
  EXPECT_NEAR(sp.scene.vertex(0, 2).y, 2.f, 1e-6f);
  EXPECT_NEAR(sp.scene.vertex(0, 1).x, 1.f, 1e-6f);
  // A sparse index past the accessor's count is a one-line error.
  bytes[48] = 7;
  try {
    loadScene(gltf("", R"(, "sparse": {"count": 1, "indices": {"bufferView": 3, "componentType": 5121}, "values": {"bufferView": 4}})"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sparse index"), std::string::npos) << e.what();
  }
}

// KHR_draco_mesh_compression: a unit square of two triangles, encoded by draco's encoder
// (positions quantized to 16 bits, normals to 10, texture coordinates to 12), decodes to the
// same square; a cut-off stream or an attribute the stream lacks is a one-line error.
TEST(Gltf, DracoCompressedMeshes) {
  draco::TriangleSoupMeshBuilder b;
  b.Start(2);
  const int pos = b.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int nrm = b.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
  const int tex = b.AddAttribute(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32);
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, n[3] = {0, 0, 1};
  const float t[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (int f = 0; f < 2; ++f) {
    const int* c = faces[f];
    b.SetAttributeValuesForFace(pos, draco::FaceIndex(uint32_t(f)), p[c[0]], p[c[1]], p[c[2]]);
    b.SetAttributeValuesForFace(nrm, draco::FaceIndex(uint32_t(f)), n, n, n);
    b.SetAttributeValuesForFace(tex, draco::FaceIndex(uint32_t(f)), t[c[0]], t[c[1]], t[c[2]]);
  }
  std::unique_ptr<draco::Mesh> mesh = b.Finalize();
  ASSERT_TRUE(mesh);
  draco::Encoder enc;
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 16);
  enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
  enc.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 12);
  draco::EncoderBuffer out;
  ASSERT_TRUE(enc.EncodeMeshToBuffer(*mesh, &out).ok());
  const std::string bytes(out.data(), out.size());
  auto id = [&](int att) { return std::to_string(mesh->attribute(att)->unique_id()); };
  test::TempDir dir;
  auto gltf = [&](size_t length, const std::string& normalId) {
    std::string j = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0, "children": [1]}, {"translation": [0, 0, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
      "extensionsUsed": ["KHR_lights_punctual", "KHR_draco_mesh_compression"], "extensionsRequired": ["KHR_draco_mesh_compression"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
      "meshes": [{"name": "square", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3,
        "extensions": {"KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": )" + id(pos) +
                    R"(, "NORMAL": )" + normalId + R"(, "TEXCOORD_0": )" + id(tex) + R"(}}}}]}],
      "accessors": [{"componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"componentType": 5126, "count": 4, "type": "VEC3"}, {"componentType": 5126, "count": 4, "type": "VEC2"},
        {"componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" + std::to_string(length) + R"(}],
      "buffers": [{"byteLength": )" + std::to_string(bytes.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
                    base64(bytes) + R"("}]})";
    test::writeFile(dir.file("d.gltf"), j);
    return dir.file("d.gltf");
  };
  LoadedScene ls = loadScene(gltf(bytes.size(), id(nrm)));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.triangleCount(), 2u);
  double area = 0;
  for (size_t f = 0; f < 2; ++f) {
    area += 0.5 * double(length(cross(s.vertex(f, 1) - s.vertex(f, 0), s.vertex(f, 2) - s.vertex(f, 0))));
    for (int k = 0; k < 3; ++k) {
      const Vec3f v = s.vertex(f, k);
      const Vec2f uv = s.cornerUVs[3 * f + size_t(k)];
      EXPECT_NEAR(std::min(std::abs(v.x), std::abs(v.x - 1.f)), 0.f, 1e-4f);  // a corner of the square
      EXPECT_NEAR(v.z, 0.f, 1e-4f);
      EXPECT_NEAR(uv.x, v.x, 1e-3f);  // its texture coordinates, v flipped as glTF's
      EXPECT_NEAR(uv.y, 1.f - v.y, 1e-3f);
      EXPECT_NEAR(s.cornerNormals[3 * f + size_t(k)].z, 1.f, 1e-3f);
    }
  }
  EXPECT_NEAR(area, 1.0, 1e-3);
  // The same as a .glb (its JSON chunk, whose buffer is the data URI).
  std::string json = test::readFile(gltf(bytes.size(), id(nrm)));
  while (json.size() % 4) json += ' ';
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  test::writeFile(dir.file("d.glb"), "glTF" + u32(2) + u32(uint32_t(20 + json.size())) + u32(uint32_t(json.size())) + "JSON" + json);
  LoadedScene glb = loadScene(dir.file("d.glb"));
  ASSERT_EQ(glb.scene.triangleCount(), 2u);
  ASSERT_EQ(glb.scene.positions.size(), s.positions.size());
  for (size_t i = 0; i < s.positions.size(); ++i) EXPECT_EQ(length(glb.scene.positions[i] - s.positions[i]), 0.f);
  auto error = [&](const std::string& f) {
    try {
      loadScene(f);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string cut = error(gltf(bytes.size() / 2, id(nrm)));
  EXPECT_NE(cut.find("does not decode"), std::string::npos) << cut;
  EXPECT_EQ(cut.find('\n'), std::string::npos);
  std::string lacks = error(gltf(bytes.size(), "77"));
  EXPECT_NE(lacks.find("no attribute 77"), std::string::npos) << lacks;
}

// EXT_meshopt_compression (gltfpack -c): a unit square's positions (floats), normals
// (octahedral bytes, the OCTAHEDRAL filter) and indices (TRIANGLES), encoded by
// meshoptimizer, decode to the same square; their fallback buffer has no data. Data that does
// not decode is a one-line error.
TEST(Gltf, MeshoptCompressedBuffers) {
  const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const unsigned int idx[6] = {0, 1, 2, 0, 2, 3};
  int8_t oct[4][4];
  const float n[4][4] = {{0, 0, 1, 0}, {0, 0, 1, 0}, {0, 0, 1, 0}, {0, 0, 1, 0}};
  meshopt_encodeFilterOct(oct, 4, 4, 8, &n[0][0]);
  std::vector<unsigned char> vp(meshopt_encodeVertexBufferBound(4, 12)), vn(meshopt_encodeVertexBufferBound(4, 4)),
      vi(meshopt_encodeIndexBufferBound(6, 4));
  vp.resize(meshopt_encodeVertexBuffer(vp.data(), vp.size(), pos, 4, 12));
  vn.resize(meshopt_encodeVertexBuffer(vn.data(), vn.size(), oct, 4, 4));
  vi.resize(meshopt_encodeIndexBuffer(vi.data(), vi.size(), idx, 6));
  std::string bytes(vp.begin(), vp.end());
  const size_t onormals = bytes.size();
  bytes.append(vn.begin(), vn.end());
  const size_t oindices = bytes.size();
  bytes.append(vi.begin(), vi.end());
  test::TempDir dir;
  auto gltf = [&](const std::string& data) {
    auto view = [&](size_t at, size_t fallbackAt, size_t length, int stride, int count, const char* mode, const char* filter) {
      return fmt::format(R"({{"buffer": 1, "byteOffset": {}, "byteLength": {},{} "extensions": {{"EXT_meshopt_compression":
          {{"buffer": 0, "byteOffset": {}, "byteLength": {}, "byteStride": {}, "count": {}, "mode": "{}", "filter": "{}"}}}}}})",
                         fallbackAt, stride * count, std::string(mode) == "ATTRIBUTES" ? fmt::format(R"( "byteStride": {},)", stride) : "",
                         at, length, stride, count, mode, filter);
    };
    std::string j = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0, "children": [1]}, {"translation": [0, 0, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
      "extensionsUsed": ["KHR_lights_punctual", "EXT_meshopt_compression"], "extensionsRequired": ["EXT_meshopt_compression"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5120, "normalized": true, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5125, "count": 6, "type": "SCALAR"}],
      "bufferViews": [)" + view(0, 0, onormals, 12, 4, "ATTRIBUTES", "NONE") + ", " +
                    view(onormals, 48, oindices - onormals, 4, 4, "ATTRIBUTES", "OCTAHEDRAL") + ", " +
                    view(oindices, 64, bytes.size() - oindices, 4, 6, "TRIANGLES", "NONE") + R"(],
      "buffers": [{"byteLength": )" + std::to_string(data.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + base64(data) +
                    R"("}, {"byteLength": 88, "extensions": {"EXT_meshopt_compression": {"fallback": true}}}]})";
    test::writeFile(dir.file("m.gltf"), j);
    return dir.file("m.gltf");
  };
  LoadedScene ls = loadScene(gltf(bytes));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.triangleCount(), 2u);
  for (size_t t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) {
      const float* want = pos[idx[3 * t + size_t(k)]];
      EXPECT_EQ(s.vertex(t, k).x, want[0]);
      EXPECT_EQ(s.vertex(t, k).y, want[1]);
      EXPECT_NEAR(s.cornerNormals[3 * t + size_t(k)].z, 1.f, 1e-6f);
    }
  // A view that claims far more than its bytes can hold (a decompression bomb) is refused
  // before anything is decoded or allocated: 2^24 vertices of 16 bytes from a few bytes.
  {
    std::string j = test::readFile(gltf(bytes));
    const std::string from = R"("byteStride": 12, "count": 4, "mode": "ATTRIBUTES")";
    const size_t at = j.find(from);
    ASSERT_NE(at, std::string::npos);
    j.replace(at, from.size(), R"("byteStride": 16, "count": 16777216, "mode": "ATTRIBUTES")");
    test::writeFile(dir.file("bomb.gltf"), j);
    try {
      loadScene(dir.file("bomb.gltf"));
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("64 times"), std::string::npos) << e.what();
    }
  }
  std::string broken = bytes;
  for (size_t i = 0; i < broken.size(); ++i) broken[i] = char(0xff);
  try {
    loadScene(gltf(broken));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not decode"), std::string::npos) << e.what();
  }
}

// Offsets and counts whose sums wrap around 2^64 are one-line errors, at once, not reads
// outside the buffer or a loop over 2^62 elements.
TEST(Gltf, AccessorSizesThatWrapAreErrors) {
  test::TempDir dir;
  float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::string data = base64(std::string(reinterpret_cast<const char*>(p), sizeof p));
  auto error = [&](const std::string& view, const std::string& accessor) {
    const std::string j = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0], )" + accessor + R"(}],
      "bufferViews": [{"buffer": 0, "byteLength": 36, )" + view + R"(}],
      "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" + data + R"("}]})";
    test::writeFile(dir.file("w.gltf"), j);
    try {
      loadScene(dir.file("w.gltf"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (auto [view, accessor] : {std::pair<std::string, std::string>{R"("byteOffset": 18446744073708503040)", R"("count": 87384)"},
                                {R"("byteOffset": 18446744073709551604)", R"("count": 3)"},
                                {R"("byteOffset": 0)", R"("count": 3, "byteOffset": 18446744073709551604)"},
                                {R"("byteOffset": 0, "byteStride": 4)", R"("count": 4611686018427387905)"}}) {
    std::string e = error(view, accessor);
    EXPECT_NE(e.find("runs past its buffer"), std::string::npos) << view << " " << accessor << ": " << e;
  }
  EXPECT_EQ(error(R"("byteOffset": 0)", R"("count": 3)"), "no error");
}

TEST(Gltf, BrokenFilesAreOneLineErrors) {
  test::TempDir dir;
  test::writeFile(dir.file("bad.gltf"), "{ not json");
  try {
    loadScene(dir.file("bad.gltf"));
    FAIL();
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_EQ(m.rfind(dir.file("bad.gltf") + ": invalid glTF", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// KHR_materials_transmission, _volume and _ior: a transmitting non-metal is glass tinted by the
// base colour, solid (a volume with a thickness) rough or smooth, thin-walled a thin sheet,
// and a partial transmission a mixture of the glass and the opaque material; the index is
// KHR_materials_ior's, also for a plastic's coat.
TEST(Gltf, TransmissionVolumeAndIorMakeGlass) {
  test::TempDir dir;
  const char* mats = R"(, "extensionsUsed": ["KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior",
    "KHR_lights_punctual"], "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
    "materials": [
    {"name": "frosted", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.8, 0.7, 1], "metallicFactor": 0, "roughnessFactor": 0.4},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_volume": {"thicknessFactor": 0.5},
                    "KHR_materials_ior": {"ior": 1.33}}},
    {"name": "pane", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}},
    {"name": "clear", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 0.9}, "KHR_materials_volume": {"thicknessFactor": 1}}},
    {"name": "coat", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0.5},
     "extensions": {"KHR_materials_ior": {"ior": 1.7}}}])";
  auto load = [&](int material) {
    std::string f = writeGltf(dir, "g" + std::to_string(material) + ".gltf",
                              R"([{"mesh": 0, "children": [1]}, {"translation": [0, 0, 1],
                                  "extensions": {"KHR_lights_punctual": {"light": 0}}}])",
                              mats, material);
    return loadScene(f);
  };
  LoadedScene frosted = load(0);
  const Material& a = frosted.scene.material(0);
  auto materialWarnings = [](const LoadedScene& ls) {
    std::vector<std::string> w;
    for (const std::string& m : ls.warnings)
      if (m.find("material '") != std::string::npos) w.push_back(m);
    return w;
  };
  EXPECT_TRUE(materialWarnings(frosted).empty()) << materialWarnings(frosted)[0];
  EXPECT_EQ(a.type, BsdfType::RoughDielectric);
  EXPECT_EQ(a.distribution, Microfacet::GGX);
  EXPECT_NEAR(a.alpha, 0.16f, 1e-6f);
  EXPECT_FLOAT_EQ(a.eta, 1.33f);
  EXPECT_FLOAT_EQ(a.kt.b, 0.7f);
  EXPECT_TRUE(isBlack(a.kd));
  EXPECT_EQ(load(1).scene.material(0).type, BsdfType::ThinDielectric);
  // Transmission 0.9: a mixture of the opaque material (rough plastic) and its glass, the
  // glass at 90% of the points; no warning (it was read as 1).
  LoadedScene clear = load(2);
  const Scene& cs = clear.scene;
  ASSERT_TRUE(cs.material(0).mixed());
  EXPECT_FLOAT_EQ(cs.material(0).mixWeight, 0.9f);
  const Material& glass = cs.materials[size_t(cs.material(0).mixB)];
  EXPECT_EQ(glass.type, BsdfType::Dielectric);
  EXPECT_FLOAT_EQ(glass.eta, 1.5f);  // glTF's default index
  EXPECT_EQ(cs.materials[size_t(cs.material(0).mixA)].type, BsdfType::Plastic);
  EXPECT_TRUE(materialWarnings(clear).empty()) << materialWarnings(clear)[0];
  LoadedScene coated = load(3);
  const Material& coat = coated.scene.material(0);
  EXPECT_EQ(coat.type, BsdfType::Plastic);
  EXPECT_FLOAT_EQ(coat.eta, 1.7f);
}

// KHR_texture_transform (offset, rotation, scale, in glTF's uv whose v runs down the image) and
// a sampler's NEAREST filter: looked up in plc's uv (v up), each texture reference its own.
TEST(Gltf, TextureTransformsAndNearestSamplers) {
  test::TempDir dir;
  unsigned char px[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};  // 2x2: red green / blue white
  ASSERT_NE(stbi_write_png(dir.file("q.png").c_str(), 2, 2, 3, px, 6), 0);
  auto material = [](const char* transform) {
    return std::string(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0)") +
           (transform[0] ? std::string(R"(, "extensions": {"KHR_texture_transform": )") + transform + "}" : "") +
           R"(}, "metallicFactor": 0}})";
  };
  std::string mats = R"(, "images": [{"uri": "q.png"}], "samplers": [{"magFilter": 9728}],
      "textures": [{"source": 0, "sampler": 0}], "extensionsUsed": ["KHR_texture_transform", "KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}}, "materials": [)" +
                     material("") + ", " + material(R"({"offset": [0.5, 0]})") + ", " +
                     material(R"({"rotation": 1.5707963})") + ", " + material(R"({"scale": [2, 2]})") + "]";
  auto lookup = [&](int mat, float ug, float vg) {
    std::string f = writeGltf(dir, "t" + std::to_string(mat) + ".gltf",
                              R"([{"mesh": 0, "children": [1]}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}])", mats, mat);
    LoadedScene ls = loadScene(f);
    const Texture& t = ls.scene.textures[size_t(ls.scene.material(0).kdTexture)];
    EXPECT_TRUE(t.nearest);
    return t.lookup(ug, 1.f - vg);  // glTF's (u, v) in plc's
  };
  auto is = [](RGB c, RGB want) { return std::fabs(c.r - want.r) + std::fabs(c.g - want.g) + std::fabs(c.b - want.b) < 1e-5f; };
  const RGB red{1, 0, 0}, green{0, 1, 0}, blue{0, 0, 1}, white{1, 1, 1};
  EXPECT_TRUE(is(lookup(0, 0.25f, 0.25f), red));
  EXPECT_TRUE(is(lookup(0, 0.75f, 0.25f), green));
  EXPECT_TRUE(is(lookup(0, 0.25f, 0.75f), blue));
  EXPECT_TRUE(is(lookup(1, 0.25f, 0.25f), green));  // offset: u + 0.5
  EXPECT_TRUE(is(lookup(2, 0.25f, 0.75f), white));  // rotation: (v, -u) = (0.75, -0.25)
  EXPECT_TRUE(is(lookup(3, 0.3f, 0.3f), white));    // scale: (0.6, 0.6)
  EXPECT_TRUE(is(lookup(3, 0.1f, 0.3f), blue));     // (0.2, 0.6)
  EXPECT_TRUE(is(lookup(0, 1.25f, 0.25f), red));    // REPEAT, the default
}

// What sample models often lack: lights (then a uniform sky of radiance 1, with a warning),
// a camera (one on +z framing the bounds), a material (glTF's default: a rough white metal).
TEST(Gltf, ModelsWithoutLightsCameraOrMaterial) {
  test::TempDir dir;
  std::string f = writeGltf(dir, "bare.gltf", R"([{"mesh": 0}])", "", -1);
  LoadedScene ls = loadScene(f);
  const Scene& s = ls.scene;
  ASSERT_EQ(ls.warnings.size(), 2u);
  EXPECT_NE(ls.warnings[0].find("framing the scene's bounds"), std::string::npos);
  EXPECT_NE(ls.warnings[1].find("a uniform sky of radiance 1"), std::string::npos);
  EXPECT_TRUE(s.hasEnvironment);
  EXPECT_FLOAT_EQ(s.environment.radiance.g, 1.f);
  EXPECT_FALSE(s.lights.empty());
  // The triangle's bounds are [0,1]^2 x {0}: centre (0.5, 0.5, 0), looked at from +z.
  EXPECT_NEAR(s.camera.eye.x, 0.5f, 1e-5f);
  EXPECT_NEAR(s.camera.eye.y, 0.5f, 1e-5f);
  EXPECT_GT(s.camera.eye.z, 1.f);
  EXPECT_NEAR(s.camera.forward.z, -1.f, 1e-5f);
  EXPECT_EQ(s.material(0).type, BsdfType::Conductor);
  EXPECT_GT(s.material(0).alpha, 0.5f);
  EXPECT_THROW(loadScene(f, true), Error);  // --strict: no lights is an error, as before
}

// An image stb cannot decode (here a WebP's header and garbage) leaves its texture white with a
// warning, and the file loads (tinygltf decodes every image, even an optional extension's).
// A transmitting material whose metallic-roughness texture says "not metal" is glass despite
// its metallicFactor 1, rough by the texture's mean roughness.
TEST(Gltf, UndecodableImagesAndGlassByItsTexture) {
  test::TempDir dir;
  test::writeFile(dir.file("x.webp"), std::string("RIFF\x10\x00\x00\x00WEBPVP8 garbage", 24));
  unsigned char mr[3] = {0, 128, 0};  // metallic (blue) 0, roughness (green) 128/255
  ASSERT_NE(stbi_write_png(dir.file("mr.png").c_str(), 1, 1, 3, mr, 3), 0);
  std::string extra = R"(, "images": [{"uri": "x.webp"}, {"uri": "mr.png"}], "textures": [{"source": 0}, {"source": 1}],
      "extensionsUsed": ["KHR_materials_transmission", "KHR_materials_volume", "KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}},
                    {"pbrMetallicRoughness": {"metallicRoughnessTexture": {"index": 1}},
                     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                                    "KHR_materials_volume": {"thicknessFactor": 1}}}])";
  const std::string nodes = R"([{"mesh": 0, "children": [1]}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}])";
  LoadedScene image = loadScene(writeGltf(dir, "img.gltf", nodes, extra, 0));
  bool warned = false;
  for (const std::string& w : image.warnings) warned |= w.find("could not be decoded") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_LT(image.scene.material(0).kdTexture, 0);  // white: no texture
  LoadedScene glass = loadScene(writeGltf(dir, "glass.gltf", nodes, extra, 1));
  const Material& g = glass.scene.material(0);
  EXPECT_EQ(g.type, BsdfType::RoughDielectric);
  EXPECT_NEAR(g.alpha, (128.f / 255.f) * (128.f / 255.f), 1e-4f);
  EXPECT_TRUE(glass.scene.textures.empty());  // read for its means, not kept
}

// KHR_materials_specular: specularFactor times specularColorFactor scales the plastic's coat;
// zero (either) leaves a Lambertian base.
TEST(Gltf, SpecularFactorAndColourScaleTheCoat) {
  test::TempDir dir;
  auto material = [&](const std::string& spec) {
    std::string extra = R"(, "extensionsUsed": ["KHR_materials_specular", "KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
        "materials": [{"pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0.5},
                       "extensions": {"KHR_materials_specular": )" + spec + "}}]";
    LoadedScene ls = loadScene(writeGltf(dir, "spec.gltf", R"([{"mesh": 0, "children": [1]},
        {"extensions": {"KHR_lights_punctual": {"light": 0}}}])", extra, 0));
    return ls.scene.material(0);
  };
  Material tinted = material(R"({"specularFactor": 0.5, "specularColorFactor": [1, 0.5, 0]})");
  EXPECT_EQ(tinted.type, BsdfType::Plastic);
  EXPECT_FLOAT_EQ(tinted.ks.r, 0.5f);
  EXPECT_FLOAT_EQ(tinted.ks.g, 0.25f);
  EXPECT_FLOAT_EQ(tinted.ks.b, 0.f);
  Material none = material(R"({"specularColorFactor": [0, 0, 0]})");
  EXPECT_EQ(none.type, BsdfType::Phong);
  EXPECT_TRUE(isBlack(none.ks));
  Material factor = material(R"({"specularFactor": 0})");
  EXPECT_EQ(factor.type, BsdfType::Phong);
  EXPECT_TRUE(isBlack(factor.ks));
}

// f(ray, hit) for n rays from random points above triangle 0 to its point at barycentrics
// (0.3, 0.3), each a new draw of what the point is.
template <typename F>
void drawAtPoint(const Scene& s, int n, uint64_t seed, uint64_t stream, const F& f) {
  Pcg32 rng;
  rng.seed(seed, stream);
  Vec3f p = s.pointAt(0, 0.3f, 0.3f);
  for (int i = 0; i < n; ++i) {
    Vec3f o{rng.next(), rng.next(), 1.f + rng.next()};
    f(Ray{o, normalize(p - o)}, Hit{length(p - o), 0, 0.3f, 0.3f});
  }
}

// A metallic between 0 and 1 is glTF's mix of the metal and the non-metal: each point is the
// metal (a conductor of the base colour's reflectance) with probability metallic, the same
// for the same ray (SurfacePoint::choice), whatever the rounding would have said.
TEST(Gltf, FractionalMetallicIsTheMetalWithThatProbability) {
  test::TempDir dir;
  for (float metallic : {0.3f, 0.8f}) {
    std::string extra = R"(, "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.5, 0.2, 1], "metallicFactor": )" +
                        std::to_string(metallic) + R"(, "roughnessFactor": 0.5}}])";
    LoadedScene ls = loadScene(writeGltf(dir, "mix.gltf", R"([{"mesh": 0, "children": [1]},
        {"translation": [0, 0, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}])", extra, 0));
    const Scene& s = ls.scene;
    ASSERT_TRUE(s.material(0).metallicRoughness);
    for (const std::string& w : ls.warnings) EXPECT_EQ(w.find("metallic"), std::string::npos) << w;
    const int n = 20000;
    int metals = 0;
    drawAtPoint(s, n, 3, 5, [&](const Ray& ray, const Hit& hit) {
      SurfacePoint sp = surfacePoint(s, ray, hit);
      RGB kd;
      BsdfParams b = metallicRoughnessAt(s, sp, hit, kd);
      if (b.type == BsdfType::Conductor) {
        ++metals;
        EXPECT_TRUE(isBlack(kd));
      } else {
        EXPECT_EQ(b.type, BsdfType::Plastic);
        EXPECT_FLOAT_EQ(kd.r, 0.9f);
      }
      EXPECT_EQ(metallicRoughnessAt(s, surfacePoint(s, ray, hit), hit, kd).type, b.type);
    });
    EXPECT_NEAR(double(metals) / n, metallic, 0.015) << metallic;  // standard error under 0.0035
  }
  // With KHR_materials_transmission, the glass is a share of the non-metal: metallic 0.3 and
  // transmission 0.5 are metal at 30% of the points, glass at 35% and plastic at 35%; metallic
  // 0.7 and transmission 1, metal at 70% and glass at 30%.
  for (auto [metallic, transmission] : {std::pair{0.3f, 0.5f}, std::pair{0.7f, 1.f}}) {
    std::string extra = R"(, "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_transmission"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
        "materials": [{"pbrMetallicRoughness": {"metallicFactor": )" + std::to_string(metallic) +
                        R"(, "roughnessFactor": 0.5}, "extensions": {"KHR_materials_transmission": {"transmissionFactor": )" +
                        std::to_string(transmission) + "}}}]";
    LoadedScene ls = loadScene(writeGltf(dir, "glassmix.gltf", R"([{"mesh": 0, "children": [1]},
        {"translation": [0, 0, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}])", extra, 0));
    const Scene& s = ls.scene;
    ASSERT_TRUE(s.material(0).mixed());
    for (const std::string& w : ls.warnings) EXPECT_EQ(w.find("transmission"), std::string::npos) << w;
    const int n = 20000;
    int metals = 0, glass = 0, plastic = 0;
    drawAtPoint(s, n, 4, 6, [&](const Ray& ray, const Hit& hit) {
      SurfacePoint sp = surfacePoint(s, ray, hit);
      RGB kd;
      BsdfType t = sp.material->metallicRoughness ? metallicRoughnessAt(s, sp, hit, kd).type : sp.material->type;
      metals += t == BsdfType::Conductor;
      glass += t == BsdfType::ThinDielectric;
      plastic += t == BsdfType::Plastic;
    });
    EXPECT_EQ(metals + glass + plastic, n);
    EXPECT_NEAR(double(metals) / n, metallic, 0.015) << metallic;
    EXPECT_NEAR(double(glass) / n, (1 - metallic) * transmission, 0.015) << metallic;
  }
}

// KHR_materials_transmission's transmissionTexture: the factor times the texture's red channel
// is the glass's share at each point (an image of red 0 and 255, green and blue the other way
// round: no glass on its left half, 80% on its right with a factor of 0.8).
TEST(Gltf, TransmissionTextureIsTheGlassShareAtEachPoint) {
  test::TempDir dir;
  unsigned char px[6] = {0, 255, 255, 255, 0, 0};  // 2x1 RGB
  ASSERT_NE(stbi_write_png(dir.file("t.png").c_str(), 2, 1, 3, px, 6), 0);
  float data[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1};  // positions, then uvs
  std::string bytes(reinterpret_cast<const char*>(data), sizeof data);
  test::writeFile(dir.file("t.gltf"), R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
    "nodes": [{"mesh": 0}, {"translation": [0, 0, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
    "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_transmission"],
    "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
    "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" + base64(bytes) + R"("}],
    "images": [{"uri": "t.png"}], "textures": [{"source": 0}],
    "materials": [{"pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0.5},
      "extensions": {"KHR_materials_transmission": {"transmissionFactor": 0.8, "transmissionTexture": {"index": 0}}}}]})");
  LoadedScene ls = loadScene(dir.file("t.gltf"));
  const Scene& s = ls.scene;
  ASSERT_TRUE(s.material(0).mixed());
  ASSERT_GE(s.material(0).mixWeightTexture, 0);
  for (const std::string& w : ls.warnings) EXPECT_EQ(w.find("transmission"), std::string::npos) << w;
  // The triangle's (u, v) at barycentrics (b1, b2) is (b1, b2): u 0.75 is the right texel's centre, 0.25 the left's.
  for (auto [b1, want] : {std::pair{0.75f, 0.8}, std::pair{0.25f, 0.0}}) {  // the texels' centres
    const int n = 20000;
    int glass = 0;
    Pcg32 rng;
    rng.seed(5, 9);
    Vec3f p = s.pointAt(0, b1, 0.1f);
    for (int i = 0; i < n; ++i) {
      Vec3f o{rng.next(), rng.next(), 1.f + rng.next()};
      Hit hit{length(p - o), 0, b1, 0.1f};
      glass += surfacePoint(s, Ray{o, normalize(p - o)}, hit).material->glass();
    }
    EXPECT_NEAR(double(glass) / n, want, 0.015) << "u " << b1;
  }
}

// Vertex colours reach a mixture's metal (metallic 0.5, transmission 1: half metal, half
// glass), which then reads its reflectance per point; signed normalized colours below 0 are 0.
TEST(Gltf, VertexColoursReachAMixturesMetal) {
  test::TempDir dir;
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, c[9] = {1, 0, 0, 1, 0, 0, 1, 0, 0};
  const int8_t sc[12] = {127, -127, -128, 0, 127, -127, -128, 0, 127, -127, -128, 0};
  std::string bytes(reinterpret_cast<const char*>(p), sizeof p);
  bytes.append(reinterpret_cast<const char*>(c), sizeof c);
  bytes.append(reinterpret_cast<const char*>(sc), sizeof sc);
  auto scene = [&](int colours) {
    const std::string j = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
      "nodes": [{"mesh": 0}, {"translation": [0, 0, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
      "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_transmission"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
      "materials": [{"pbrMetallicRoughness": {"metallicFactor": 0.5, "roughnessFactor": 0.5},
                     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": )" + std::to_string(colours) + R"(}, "material": 0}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 2, "componentType": 5120, "normalized": true, "count": 3, "type": "VEC3"}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 72, "byteLength": 12, "byteStride": 4}],
      "buffers": [{"byteLength": 84, "uri": "data:application/octet-stream;base64,)" + base64(bytes) + R"("}]})";
    test::writeFile(dir.file("c.gltf"), j);
    return loadScene(dir.file("c.gltf")).scene;
  };
  Scene s = scene(1);
  const Material& mix = s.material(0);
  ASSERT_TRUE(mix.mixed());
  int metals = 0;
  for (int i : {mix.mixA, mix.mixB}) {
    const Material& m = s.materials[size_t(i)];
    if (m.type != BsdfType::Conductor) continue;
    ++metals;
    EXPECT_TRUE(m.metallicRoughness);  // its base colour, times the vertex colour, per point
  }
  EXPECT_EQ(metals, 1);
  Scene n = scene(2);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_FLOAT_EQ(n.cornerColors[k].r, 1.f);
    EXPECT_FLOAT_EQ(n.cornerColors[k].g, 0.f);
    EXPECT_FLOAT_EQ(n.cornerColors[k].b, 0.f);
  }
}

// COLOR_0 (float RGB, or normalized unsigned bytes RGBA) multiplies the base colour, per
// corner and interpolated; meshes without it are white; a count that does not match is an error.
TEST(Gltf, VertexColoursMultiplyTheBaseColour) {
  test::TempDir dir;
  auto write = [&](const std::string& name, bool bytes, int colorCount, float metallic = 0.f) {
    float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::string data(reinterpret_cast<const char*>(p), sizeof p);
    std::string colorAccessor;
    if (bytes) {
      unsigned char c[12] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255};
      data.append(reinterpret_cast<const char*>(c), sizeof c);
      colorAccessor = R"({"bufferView": 1, "componentType": 5121, "normalized": true, "count": )" + std::to_string(colorCount) +
                      R"(, "type": "VEC4"})";
    } else {
      float c[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      data.append(reinterpret_cast<const char*>(c), sizeof c);
      colorAccessor = R"({"bufferView": 1, "componentType": 5126, "count": )" + std::to_string(colorCount) + R"(, "type": "VEC3"})";
    }
    const size_t colorBytes = data.size() - 36;
    std::string j = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
      "nodes": [{"mesh": 0}, {"mesh": 1, "translation": [0, 0, 1]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "material": 0}]},
                 {"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}, )" +
                    colorAccessor + R"(],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 36, "byteLength": )" + std::to_string(colorBytes) + R"(}],
      "buffers": [{"byteLength": )" + std::to_string(data.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
                    base64(data) + R"("}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": )" +
                    std::to_string(metallic) + R"(}, "emissiveFactor": [0, 0, 0]}],
      "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}}})";
    test::writeFile(dir.file(name), j);
    return dir.file(name);
  };
  for (bool bytes : {false, true}) {
    SCOPED_TRACE(bytes);
    LoadedScene ls = loadScene(write(bytes ? "b.gltf" : "f.gltf", bytes, 3));
    const Scene& s = ls.scene;
    ASSERT_EQ(s.triangleCount(), 2u);
    ASSERT_EQ(s.cornerColors.size(), 6u);
    SurfacePoint sp{};
    sp.material = &s.material(0);
    Hit hit;
    auto albedo = [&](uint32_t tri, float b1, float b2) {
      sp.prim = tri;
      hit.prim = tri;
      hit.b1 = b1;
      hit.b2 = b2;
      return diffuseAlbedo(s, sp, hit);
    };
    RGB c0 = albedo(0, 0.f, 0.f), c1 = albedo(0, 1.f, 0.f), mid = albedo(0, 1.f / 3.f, 1.f / 3.f);
    EXPECT_NEAR(c0.r, 0.5f, 1e-6f);  // red corner
    EXPECT_NEAR(c0.g, 0.f, 1e-6f);
    EXPECT_NEAR(c1.g, 0.5f, 1e-6f);  // green corner
    EXPECT_NEAR(mid.b, 0.5f / 3.f, 1e-6f);
    RGB plain = albedo(1, 0.2f, 0.2f);  // the mesh without COLOR_0: white
    EXPECT_NEAR(plain.r, 0.5f, 1e-6f);
    EXPECT_NEAR(plain.b, 0.5f, 1e-6f);
  }
  // A metal's reflectance is the coloured base: read per point (its F0 at the red corner is
  // 0.5 in red and 0 in green).
  LoadedScene metal = loadScene(write("m.gltf", false, 3, 1.f));
  const Material& mm = metal.scene.material(0);
  EXPECT_TRUE(mm.metallicRoughness);
  SurfacePoint sp{};
  sp.material = &mm;
  sp.prim = 0;
  Hit hit;
  hit.prim = 0;
  RGB kd;
  BsdfParams at = metallicRoughnessAt(metal.scene, sp, hit, kd);
  EXPECT_EQ(at.type, BsdfType::Conductor);
  EXPECT_NEAR(at.etaC.r, etaForReflectance(0.5f), 1e-4f);
  EXPECT_NEAR(at.etaC.g, etaForReflectance(0.f), 1e-4f);
  try {
    loadScene(write("bad.gltf", false, 2));
    FAIL() << "must fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("COLOR_0 has 2 values for 3 vertices"), std::string::npos) << e.what();
  }
}

// A sampler's wrap modes: CLAMP_TO_EDGE and MIRRORED_REPEAT per axis (REPEAT by default).
TEST(Gltf, SamplerWrapModes) {
  test::TempDir dir;
  unsigned char px[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};  // 2x2: red green / blue white
  ASSERT_NE(stbi_write_png(dir.file("q.png").c_str(), 2, 2, 3, px, 6), 0);
  std::string mats = R"(, "images": [{"uri": "q.png"}], "samplers": [{"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}],
      "textures": [{"source": 0, "sampler": 0}], "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1}]}},
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}, "metallicFactor": 0}])";
  std::string f = writeGltf(dir, "w.gltf", R"([{"mesh": 0, "children": [1]}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}])",
                            mats, 0);
  LoadedScene ls = loadScene(f);
  const Texture& t = ls.scene.textures[size_t(ls.scene.material(0).kdTexture)];
  EXPECT_EQ(t.wrapU, Texture::Wrap::Clamp);
  EXPECT_EQ(t.wrapV, Texture::Wrap::Mirror);
  auto g = [&](float ug, float vg) { return t.lookup(ug, 1.f - vg); };  // glTF's (u, v) in plc's
  EXPECT_FLOAT_EQ(g(3.f, 0.25f).g, 1.f);    // clamped to the right column: green
  EXPECT_FLOAT_EQ(g(-2.f, 0.25f).r, 1.f);   // the left one: red
  EXPECT_FLOAT_EQ(g(0.25f, 1.25f).b, 1.f);  // mirrored below the bottom: blue again
  EXPECT_FLOAT_EQ(g(0.25f, 1.75f).r, 1.f);  // then red
}

}  // namespace
}  // namespace plc
