// A scene read from Mitsuba XML or glTF renders like the same scene read from plc's JSON: the
// bundled Cornell box and its exports (scenes/cornell-box/mitsuba, tools/export_mitsuba.py;
// scenes/cornell-box/gltf, tools/export_gltf.py), by the path tracer with independent seeds
// and by progressive lightcuts.
#include <gtest/gtest.h>

#include "material/named.h"
#include "scene/scene_loader.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

// A 1x1 texture of `texel`, the scene's last.
void addTexel(Scene& s, RGB texel) {
  Texture t;
  t.width = t.height = 1;
  t.texels = {texel};
  s.textures.push_back(t);
}

Material* materialNamed(Scene& s, const std::string& name) {
  int i = materialIndex(s, name);
  return i < 0 ? nullptr : &s.materials[size_t(i)];
}

void expectSameScene(const Scene& other, const Scene& json) {
  ASSERT_EQ(other.triangleCount(), json.triangleCount());
  ASSERT_EQ(other.emitters.size(), json.emitters.size());
  EXPECT_NEAR(other.camera.tanHalfFov, json.camera.tanHalfFov, 1e-6f);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(other.camera.eye[k], json.camera.eye[k], 1e-5f);
    EXPECT_NEAR(other.camera.forward[k], json.camera.forward[k], 1e-5f);
    EXPECT_NEAR(other.camera.up[k], json.camera.up[k], 1e-5f);
  }
  double a = 0, b = 0;  // the triangles come in another order (one mesh per material)
  for (size_t t = 0; t < json.triangleCount(); ++t) {
    a += other.triangleArea(t);
    b += json.triangleArea(t);
  }
  EXPECT_NEAR(a, b, 1e-5 * b);
}

// Both exports against the JSON: the same scene, then the Mitsuba one rendered by the path
// tracer and the glTF one by progressive lightcuts, each against the JSON's path tracer.
TEST(SceneFormats, CornellBoxExportsRenderLikeTheJson) {
  Scene json = at32("scenes/cornell-box/cornell-box.json");
  Scene xml = at32("scenes/cornell-box/mitsuba/cornell-box.xml");
  Scene gltf = at32("scenes/cornell-box/gltf/cornell-box.gltf");
  expectSameScene(xml, json);
  expectSameScene(gltf, json);
  std::vector<MeanSe> pt = pathStats(json, 32, 24, 3);
  expectAgreement("Mitsuba export, path tracer", pathStats(xml, 32, 24, 4), pt, 0.01);
  expectAgreement("glTF export, lightcuts", lightcutsStats(gltf, smallLightcuts(53), 100), pt, 0.015);
}

// glTF's metallic-roughness textures set metal-or-not and the roughness per point. Progressive
// lightcuts must see the point's BSDF everywhere the path tracer does: the glTF Cornell box
// with its white surfaces a textured rough metal (its glossy VPLs' lobes) and a textured very
// glossy plastic (alpha 0.125 below the factor's 1: passed through and gathered), each against
// the path tracer on the same scene. Both had converged dark: by 3% and 16%.
TEST(SceneFormats, GltfTexturedRoughnessRendersLikeThePathTracer) {
  for (bool metal : {true, false}) {
    Scene s = at32("scenes/cornell-box/gltf/cornell-box.gltf");
    // Blue: metallic, green: roughness, as glTF packs them.
    addTexel(s, RGB{0.f, metal ? 0.6f : 90.f / 255.f, metal ? 1.f : 0.f});
    Material* white = materialNamed(s, "white");
    ASSERT_NE(white, nullptr);
    Material& m = *white;
    m.type = BsdfType::Plastic;  // the non-metal: rough plastic over the base colour
    m.ks = rgb(1.f);
    m.eta = 1.5f;
    m.metallicRoughness = true;
    m.metallic = 1.f;
    m.roughness = 1.f;
    m.alpha = 1.f;  // the factor's: every point's comes from the texture
    m.metallicTexture = m.roughnessTexture = int(s.textures.size()) - 1;
    s.finalize();
    std::vector<MeanSe> pt = pathStats(s, 32, 24, 5);
    expectAgreement(metal ? "textured metal, lightcuts" : "textured very glossy plastic, lightcuts",
                    lightcutsStats(s, smallLightcuts(59), 100), pt, 0.015);
  }
}

// A textured specular reflectance (Mitsuba's specularReflectance texture, Material::ksTexture)
// on the Cornell box's white walls, a rough aluminium: the point's reflectance (0.3, 0.6, 0.9),
// not the material's factor 1, in the path tracer and in the glossy VPLs' power (their lobe
// does not depend on it); the image is clearly darker than with the factor alone.
TEST(SceneFormats, TexturedSpecularReflectanceRendersLikeThePathTracer) {
  Scene s = at32("scenes/cornell-box/cornell-box.json");
  addTexel(s, RGB{0.3f, 0.6f, 0.9f});
  Material* white = materialNamed(s, "white");
  ASSERT_NE(white, nullptr);
  Material& m = *white;
  m.type = BsdfType::Conductor;
  ComplexIor al = *namedConductor("Al");
  m.etaC = al.eta;
  m.kC = al.k;
  m.ks = rgb(1.f);
  m.alpha = 0.3f;
  m.distribution = Microfacet::GGX;
  Scene plain = s;  // the factor alone
  plain.finalize();
  m.ksTexture = int(s.textures.size()) - 1;
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 7);
  expectAgreement("textured specular reflectance, lightcuts", lightcutsStats(s, smallLightcuts(61), 100), pt, 0.015);
  std::vector<MeanSe> untextured = pathStats(plain, 32, 24, 8);
  ::testing::Test::RecordProperty("textured_over_factor", fmt::format("{:.3f}", pt[0].mean / untextured[0].mean));
  EXPECT_LT(pt[0].mean, 0.9 * untextured[0].mean);
}

}  // namespace
}  // namespace plc
