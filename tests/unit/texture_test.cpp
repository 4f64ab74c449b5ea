// Textures: map_Kd (sRGB-decoded, bilinear, v up as in OBJ, multiplied by Kd), emission
// images, opacity masks and bump maps.
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>

#include "accel/tracer.h"
#include "core/error.h"
#include "core/rng.h"
#include "render/surface.h"
#include "image/image_io.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

// A 2x2 image in dir (top row red (255,0,0) and black; bottom row 128 grey and white) and a
// triangle m.obj with texture coordinates, of material `material` from `mtl` (m.mtl).
void writeTexturedTriangle(const test::TempDir& dir, const std::string& image, const std::string& material,
                           const std::string& mtl) {
  unsigned char px[12] = {255, 0, 0, 0, 0, 0, 128, 128, 128, 255, 255, 255};
  ASSERT_NE(stbi_write_png(dir.file(image).c_str(), 2, 2, 3, px, 6), 0);
  test::writeFile(dir.file("m.mtl"), mtl);
  test::writeFile(dir.file("m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl " +
                                         material + "\nf 1/1 2/2 3/3\n");
}

TEST(Texture, MapKdIsLoadedAsLinearAndLookedUpWithVUp) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(writeTexturedTriangle(dir, "t.png", "tex", "newmtl tex\nKd 1 1 1\nmap_Kd t.png\n"));
  Scene s;
  appendObj(s, dir.file("m.obj"));
  ASSERT_EQ(s.textures.size(), 1u);
  const Texture& t = s.textures[0];
  EXPECT_NEAR(t.texels[2].r, srgbDecode(128 / 255.f), 1e-6f);  // row 1 (bottom), x 0
  // Texel centers: u=0.25, v=0.75 is the top-left texel (v runs up).
  RGB topLeft = t.lookup(0.25f, 0.75f);
  EXPECT_NEAR(topLeft.r, 1.f, 1e-5f);
  EXPECT_NEAR(topLeft.g, 0.f, 1e-5f);
  RGB bottomRight = t.lookup(0.75f, 0.25f);
  EXPECT_NEAR(bottomRight.g, 1.f, 1e-5f);
  // Halfway between the two bottom texels: the mean of their linear values.
  RGB mid = t.lookup(0.5f, 0.25f);
  EXPECT_NEAR(mid.g, 0.5f * (srgbDecode(128 / 255.f) + 1.f), 1e-5f);
  EXPECT_EQ(s.materials[0].kdTexture, 0);
  EXPECT_NEAR(s.cornerUVs[2].y, 1.f, 1e-6f);
}

// Wrap modes beyond [0, 1): repeat, mirror (every other repeat reversed), clamp (the edge
// texels), zero and one (black, white); inside [0, 1] all five agree, bilinear and nearest;
// the default repeat is unchanged.
TEST(Texture, WrapModes) {
  Texture t;
  t.width = 4;
  t.height = 1;
  for (int i = 0; i < 4; ++i) t.texels.push_back(rgb(float(i + 1)));  // 1, 2, 3, 4 left to right
  using W = Texture::Wrap;
  auto at = [&](W w, float u, bool nearest = true) {
    Texture c = t;
    c.wrapU = c.wrapV = w;
    c.nearest = nearest;
    return c.lookup(u, 0.5f).r;
  };
  for (W w : {W::Repeat, W::Mirror, W::Clamp, W::Zero, W::One}) {
    SCOPED_TRACE(int(w));
    for (float u : {0.f, 0.1f, 0.3f, 0.6f, 0.875f, 0.999f}) EXPECT_FLOAT_EQ(at(w, u), at(W::Repeat, u)) << u;
    if (w != W::Repeat) {
      EXPECT_FLOAT_EQ(at(w, 1.f), 4.f);  // u = 1 is the last texel (repeat: the first)
    }
    for (float u : {0.2f, 0.5f, 0.8f}) EXPECT_FLOAT_EQ(at(w, u, false), at(W::Repeat, u, false)) << u;
  }
  EXPECT_FLOAT_EQ(at(W::Repeat, 1.125f), 1.f);
  EXPECT_FLOAT_EQ(at(W::Repeat, -0.125f), 4.f);
  EXPECT_FLOAT_EQ(at(W::Mirror, 1.125f), 4.f);   // just past the right edge: the edge, mirrored
  EXPECT_FLOAT_EQ(at(W::Mirror, 1.875f), 1.f);
  EXPECT_FLOAT_EQ(at(W::Mirror, 2.125f), 1.f);   // the next period runs forwards again
  EXPECT_FLOAT_EQ(at(W::Mirror, -0.125f), 1.f);
  EXPECT_FLOAT_EQ(at(W::Mirror, -1001.875f), 1.f);  // far away: -1001.875 mod 2 = 0.125
  EXPECT_FLOAT_EQ(at(W::Mirror, 1001.875f), 1.f);   // 1.875, mirrored to 0.125
  EXPECT_FLOAT_EQ(at(W::Clamp, 7.5f), 4.f);
  EXPECT_FLOAT_EQ(at(W::Clamp, -3.f), 1.f);
  EXPECT_FLOAT_EQ(at(W::Zero, 1.5f), 0.f);
  EXPECT_FLOAT_EQ(at(W::One, -0.5f), 1.f);
  EXPECT_FLOAT_EQ(at(W::One, 1.5f), 1.f);
  // Bilinear at the edge: repeat blends the far edge in, clamp holds the edge texel.
  EXPECT_FLOAT_EQ(at(W::Repeat, 0.f, false), 2.5f);  // halfway between texels 4 and 1
  EXPECT_FLOAT_EQ(at(W::Clamp, 0.f, false), 1.f);
  EXPECT_FLOAT_EQ(at(W::Mirror, 0.f, false), 1.f);
  EXPECT_FLOAT_EQ(at(W::Zero, 0.f, false), 0.5f);
  EXPECT_FLOAT_EQ(at(W::Clamp, std::nanf(""), false), 0.f);
}

// A JSON material's diffuse reflectance may be an image: textured plastic, say, whose base the
// texture colours (the classroom's desks).
TEST(Texture, JsonMaterialReflectanceMayBeAnImage) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(writeTexturedTriangle(dir, "wood.png", "desk", "newmtl desk\nKd 0.5 0.5 0.5\n"));
  test::writeFile(dir.file("s.json"), R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "m.obj"}],
    "materials": {"desk": {"type": "plastic", "diffuse_reflectance": "wood.png"}},
    "lights": [{"type": "point", "position": [0,0,1], "intensity": [1,1,1]}]})");
  LoadedScene ls = loadScene(dir.file("s.json"));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.materials[0].type, BsdfType::Plastic);
  EXPECT_EQ(s.materials[0].kdTexture, 0);
  EXPECT_FLOAT_EQ(s.materials[0].kd.r, 1.f);
  EXPECT_NE(std::find(ls.files.begin(), ls.files.end(), dir.file("wood.png")), ls.files.end());
  // A missing image is the usual one-line error naming the key.
  test::writeFile(dir.file("bad.json"), R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "m.obj"}],
    "materials": {"desk": {"type": "diffuse", "reflectance": "nope.png"}},
    "lights": [{"type": "point", "position": [0,0,1], "intensity": [1,1,1]}]})");
  try {
    loadScene(dir.file("bad.json"));
    FAIL() << "a missing texture must be an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("materials.desk.reflectance: texture"), std::string::npos) << e.what();
  }
}

// A unit quad in the z = 0 plane, (u, v) = (x, y), of one material, built in code.
Scene quad(const Material& m) {
  Scene s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  s.indices = {0, 1, 2, 0, 2, 3};
  s.triMaterial = {0, 0};
  s.cornerNormals.assign(6, Vec3f{});
  s.cornerUVs = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
  s.materials = {m};
  s.materialNames = {"m"};
  s.pointLights.push_back({Vec3f{0.5f, 0.5f, 1.f}, rgb(1.f)});
  s.finalize();
  return s;
}

// The quad with an opacity texture of one row of texels along x, and a cutoff if given.
Scene maskedQuad(std::vector<RGB> texels, float cutoff = -1.f) {
  Material m;
  Scene s = quad(m);
  int w = int(texels.size());
  s.textures.push_back(Texture{w, 1, std::move(texels)});
  s.materials[0].opacityTexture = 0;
  s.materials[0].opacityCutoff = cutoff;
  s.finalize();
  return s;
}

// Opacity: the fraction of rays that stop at a masked surface is its opacity, for
// closest-hit and occlusion rays; the same ray always gets the same answer.
TEST(Texture, OpacityIsTheFractionOfRaysThatStop) {
  Material m;
  m.opacity = 0.3f;
  Scene s = quad(m);
  Tracer tracer(s);
  Pcg32 rng = makeRng(2, 2);
  const int n = 40000;
  int hits = 0, blocked = 0;
  for (int i = 0; i < n; ++i) {
    Vec3f o{0.1f + 0.8f * rng.next(), 0.1f + 0.8f * rng.next(), 1.f};
    Ray r{o, normalize(Vec3f{0.1f * (rng.next() - 0.5f), 0.1f * (rng.next() - 0.5f), -1.f}), kInfinity};
    Hit h, again;
    bool hit = tracer.intersect(r, h);
    hits += hit;
    blocked += tracer.occluded(r);
    EXPECT_EQ(hit, tracer.intersect(r, again));
  }
  double se = std::sqrt(0.3 * 0.7 / n);
  EXPECT_NEAR(hits / double(n), 0.3, 4 * se);
  EXPECT_NEAR(blocked / double(n), 0.3, 4 * se);
  // A texture: opaque where x < 0.5, clear beyond (texel average, times the constant).
  Scene s2 = maskedQuad({rgb(1.f), rgb(1.f), rgb(0.f), rgb(0.f)});
  Tracer tracer2(s2);
  for (float x : {0.1f, 0.2f, 0.8f, 0.9f}) {
    Ray r{Vec3f{x, 0.5f, 1.f}, Vec3f{0, 0, -1}, kInfinity};
    Hit h;
    EXPECT_EQ(tracer2.intersect(r, h), x < 0.5f) << x;
    EXPECT_EQ(tracer2.occluded(r), x < 0.5f) << x;
  }
}

// A height that rises linearly in u (a linear PFM texture, so bilinear lookups are exact)
// tilts the shading normal to (-s, 0, 1) / |.| for slope s = bump_scale dh/du.
TEST(Texture, BumpMapTiltsTheNormalByTheHeightsSlope) {
  test::TempDir dir;
  Image h(64, 1);
  for (int x = 0; x < 64; ++x) h.at(x, 0) = rgb((float(x) + 0.5f) / 64.f);
  writeImage(dir.file("h.pfm"), h);
  Material m;
  Scene s = quad(m);
  loadTexture(dir.file("m.mtl"), dir.file("h.pfm"), s.textures.emplace_back());
  s.materials[0].bumpTexture = 0;
  s.materials[0].bumpScale = 0.4f;
  s.finalize();
  Ray r{Vec3f{0.5f, 0.3f, 1.f}, Vec3f{0, 0, -1}, kInfinity};
  Tracer tracer(s);
  Hit hit;
  ASSERT_TRUE(tracer.intersect(r, hit));
  SurfacePoint sp = surfacePoint(s, r, hit);
  // luminance of a grey texel is its value: dh/du = 1 in (u, v) units, times 0.4.
  Vec3f expect = normalize(Vec3f{-0.4f, 0.f, 1.f});
  EXPECT_NEAR(sp.ns.x, expect.x, 1e-3f);
  EXPECT_NEAR(sp.ns.y, expect.y, 1e-3f);
  EXPECT_NEAR(sp.ns.z, expect.z, 1e-3f);
  EXPECT_TRUE(sp.smooth);
  EXPECT_EQ(sp.ng.z, 1.f);  // the geometry is unchanged
}

// A normal map: a texel (sin t, 0, cos t) mapped to [0, 1] tilts the shading normal by t
// toward +x (dp/du) on a quad whose (u, v) are (x, y); with normalScale 2 the tangent part
// doubles. The same texel on the quad mirrored in v tilts toward dp/du still, and the y part
// follows dp/dv.
TEST(Texture, NormalMapGivesTheTangentSpaceNormal) {
  float t = 0.3f;
  Material m;
  Scene s = quad(m);
  RGB texel{0.5f * (std::sin(t) + 1.f), 0.5f * (0.2f + 1.f), 0.5f * (std::cos(t) + 1.f)};
  s.textures.push_back(Texture{1, 1, {texel}});
  s.materials[0].normalTexture = 0;
  s.finalize();
  Tracer tracer(s);
  Ray r{Vec3f{0.6f, 0.3f, 1.f}, Vec3f{0, 0, -1}, kInfinity};
  Hit hit;
  ASSERT_TRUE(tracer.intersect(r, hit));
  SurfacePoint sp = surfacePoint(s, r, hit);
  Vec3f expect = normalize(Vec3f{std::sin(t), 0.2f, std::cos(t)});
  EXPECT_NEAR(sp.ns.x, expect.x, 1e-5f);
  EXPECT_NEAR(sp.ns.y, expect.y, 1e-5f);
  EXPECT_NEAR(sp.ns.z, expect.z, 1e-5f);
  EXPECT_TRUE(sp.smooth);
  s.materials[0].normalScale = 2.f;
  sp = surfacePoint(s, r, hit);
  expect = normalize(Vec3f{2.f * std::sin(t), 0.4f, std::cos(t)});
  EXPECT_NEAR(sp.ns.x, expect.x, 1e-5f);
  EXPECT_NEAR(sp.ns.y, expect.y, 1e-5f);
  // v mirrored: dp/dv is -y, so the texel's +y goes to -y.
  s.materials[0].normalScale = 1.f;
  for (Vec2f& uv : s.cornerUVs) uv.y = 1.f - uv.y;
  sp = surfacePoint(s, r, hit);
  EXPECT_NEAR(sp.ns.x, std::sin(t) / length(Vec3f{std::sin(t), 0.2f, std::cos(t)}), 1e-5f);
  EXPECT_NEAR(sp.ns.y, -0.2f / length(Vec3f{std::sin(t), 0.2f, std::cos(t)}), 1e-5f);
  // A texel pointing below the surface leaves the normal as it was.
  s.textures[0].texels[0] = RGB{1.f, 0.5f, 0.f};
  sp = surfacePoint(s, r, hit);
  EXPECT_EQ(sp.ns.z, 1.f);
}

// glTF's metallic-roughness textures, per point: the left half of the quad is metal (blue 1),
// the right half is not; the green channel scales the roughness factor (alpha = r^2).
TEST(Texture, MetallicRoughnessTexturesChooseTheBsdfPerPoint) {
  Material m;
  m.type = BsdfType::Plastic;
  m.eta = 1.5f;
  m.ks = rgb(1.f);
  m.kd = RGB{0.9f, 0.6f, 0.3f};
  m.metallicRoughness = true;
  m.metallic = 1.f;
  m.roughness = 0.8f;
  m.metallicTexture = 0;
  m.roughnessTexture = 0;
  Scene s = quad(m);
  s.textures.push_back(Texture{2, 1, {RGB{0.f, 0.5f, 1.f}, RGB{0.f, 0.25f, 0.f}}});
  s.finalize();
  Tracer tracer(s);
  for (float x : {0.25f, 0.75f}) {  // texel centres
    Ray r{Vec3f{x, 0.5f, 1.f}, Vec3f{0, 0, -1}, kInfinity};
    Hit hit;
    ASSERT_TRUE(tracer.intersect(r, hit));
    SurfacePoint sp = surfacePoint(s, r, hit);
    Bsdf b = surfaceBsdf(s, sp, hit, Vec3f{0, 0, 1});
    if (x < 0.5f) {
      EXPECT_EQ(b.type, BsdfType::Conductor);
      EXPECT_NEAR(b.alpha, 0.16f, 1e-6f);  // (0.8 x 0.5)^2
      // Its normal-incidence reflectance is the base colour.
      EXPECT_NEAR(fresnelConductor(1.f, b.etaC.g, b.kC.g), 0.6f, 1e-4f);
    } else {
      EXPECT_EQ(b.type, BsdfType::Plastic);
      EXPECT_NEAR(b.alpha, 0.04f, 1e-6f);  // (0.8 x 0.25)^2
      EXPECT_FLOAT_EQ(b.kd.r, 0.9f);
    }
  }
}

// glTF's alphaMode MASK: opacity at or above the cutoff is opaque, below it clear.
TEST(Texture, OpacityCutoffMakesAMaskBinary) {
  Scene s = maskedQuad({rgb(0.9f), rgb(0.6f), rgb(0.4f), rgb(0.1f)}, 0.5f);
  Tracer tracer(s);
  for (float x : {0.125f, 0.375f, 0.625f, 0.875f}) {
    Ray r{Vec3f{x, 0.5f, 1.f}, Vec3f{0, 0, -1}, kInfinity};
    Hit h;
    bool stop = x < 0.5f;
    for (int k = 0; k < 16; ++k) {  // every ray alike: no fraction stops
      r.o.y = 0.1f + 0.05f * float(k);
      EXPECT_EQ(tracer.intersect(r, h), stop) << x;
      EXPECT_EQ(tracer.occluded(r), stop) << x;
    }
  }
  // A constant opacity at the cutoff is no mask at all.
  Material c;
  c.opacity = 0.5f;
  c.opacityCutoff = 0.5f;
  EXPECT_FALSE(c.masked());
  c.opacity = 0.4f;
  EXPECT_TRUE(c.masked());
}

// An emission image: Ke times the texel, from JSON ("emission": file, "emission_scale").
TEST(Texture, EmissionImageTimesItsScale) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(writeTexturedTriangle(dir, "e.png", "lamp", "newmtl lamp\nKd 0 0 0\n"));
  test::writeFile(dir.file("s.json"), R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "m.obj"}],
    "materials": {"lamp": {"type": "diffuse", "reflectance": [0,0,0], "emission": "e.png", "emission_scale": 3}}})");
  LoadedScene ls = loadScene(dir.file("s.json"));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.emitters.size(), 1u);
  // At the (u, v) of the bottom-right texel (white): 3.
  RGB e = s.emission(0, 0.75f, 0.2f);  // barycentrics: u = 0.75, v = 0.2 on this triangle
  Vec2f uv = s.uvAt(0, 0.75f, 0.2f);
  RGB expect = s.textures[0].lookup(uv.x, uv.y) * 3.f;
  EXPECT_FLOAT_EQ(e.g, expect.g);
  EXPECT_GT(e.g, 0.f);
}

}  // namespace
}  // namespace plc
