// Scene files: the bundled scenes load as described, and every kind of bad input is one
// plc::Error naming the file and the problem.
#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

using test::TempDir;
using test::writeFile;

const char* kTriangleObj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n";
const char* kMtl = "newmtl white\nKd 0.5 0.5 0.5\n";
const char* kCamera = R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 8, "height": 8})";

std::string sceneJson(const std::string& extra = "", const std::string& camera = kCamera) {
  return "{" + camera + R"(, "meshes": [{"obj": "t.obj"}], "lights": [{"type": "point", "position": [0, 0, 1], "intensity": [1, 1, 1]}])" +
         extra + "}";
}

// Writes a scene (t.json, t.obj, m.mtl) and returns the error message of loading it.
std::string loadError(TempDir& dir, const std::string& json, const std::string& obj = kTriangleObj,
                      const std::string& mtl = kMtl) {
  writeFile(dir.file("t.json"), json);
  writeFile(dir.file("t.obj"), obj);
  writeFile(dir.file("m.mtl"), mtl);
  try {
    loadScene(dir.file("t.json"));
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    return msg;
  }
  return "";
}

TEST(SceneLoader, CornellBoxLoads) {
  LoadedScene l = loadScene(test::sourcePath("scenes/cornell-box/cornell-box.json"));
  EXPECT_EQ(l.scene.triangleCount(), 20u);
  EXPECT_EQ(l.scene.emitters.size(), 2u);
  EXPECT_EQ(l.scene.camera.width, 512);
  // Power of the light: pi * A * Le per channel (scene README).
  double power = 0;
  for (int t : l.scene.emitters) power += l.scene.triangleArea(size_t(t)) * kPi * l.scene.material(size_t(t)).ke.r;
  EXPECT_NEAR(power, 19.6611, 1e-3);
  // The emitter faces down (-Z): its front side is the room.
  EXPECT_NEAR(l.scene.geometricNormal(size_t(l.scene.emitters[0])).z, -1.f, 1e-6f);
}

TEST(SceneLoader, BundledScenesLoad) {
  for (const char* s : {"scenes/cornell-point/cornell-point.json", "scenes/cornell-glossy/cornell-glossy.json",
                        "scenes/furnace/furnace.json", "scenes/blinds/blinds.json"}) {
    EXPECT_NO_THROW(loadScene(test::sourcePath(s))) << s;
  }
  Scene glossy = loadScene(test::sourcePath("scenes/cornell-glossy/cornell-glossy.json")).scene;
  bool found = false;
  for (size_t i = 0; i < glossy.materials.size(); ++i)
    if (glossy.materialNames[i] == "glossy_floor") {
      EXPECT_FLOAT_EQ(glossy.materials[i].ns, 90.f);
      EXPECT_FLOAT_EQ(glossy.materials[i].ks.r, 0.7f);
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST(SceneLoader, ValidSceneWithRenderBlock) {
  TempDir dir;
  EXPECT_EQ(loadError(dir, sceneJson(R"(, "render": {"spp": 3})")), "");
  LoadedScene l = loadScene(dir.file("t.json"));
  EXPECT_EQ(l.renderDefaults["spp"], 3);
  EXPECT_EQ(l.files.size(), 3u);  // json, obj, mtl
}

struct BadCase {
  const char* name;
  std::string json, obj, mtl;
  const char* fileInMessage;  // t.json, t.obj or m.mtl
  const char* problem;        // a substring of the message
};

TEST(SceneLoader, BadInputsGiveOneLineNamingFileAndProblem) {
  std::vector<BadCase> cases = {
      {"truncated JSON", R"({"camera": {"eye": [0, 0)", kTriangleObj, kMtl, "t.json", "invalid JSON"},
      {"unknown top-level key", sceneJson(R"(, "colour": 1)"), kTriangleObj, kMtl, "t.json", "unknown key 'colour'"},
      {"unknown camera key",
       sceneJson("", R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "fov": 40, "fov_y": 40, "width": 8, "height": 8})"),
       kTriangleObj, kMtl, "t.json", "unknown key 'fov'"},
      {"wrong type", sceneJson("", R"("camera": {"eye": "here", "target": [0, 0, 0], "fov_y": 40, "width": 8, "height": 8})"),
       kTriangleObj, kMtl, "t.json", "camera.eye"},
      {"infinite number", sceneJson("", R"("camera": {"eye": [0, 0, 1e999], "target": [0, 0, 0], "fov_y": 40, "width": 8, "height": 8})"),
       kTriangleObj, kMtl, "t.json", "1e999"},
      {"zero resolution", sceneJson("", R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "fov_y": 40, "width": 0, "height": 8})"),
       kTriangleObj, kMtl, "t.json", "resolution"},
      {"absurd resolution", sceneJson("", R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "fov_y": 40, "width": 100000, "height": 8})"),
       kTriangleObj, kMtl, "t.json", "resolution"},
      {"absurd fov", sceneJson("", R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "fov_y": 180, "width": 8, "height": 8})"),
       kTriangleObj, kMtl, "t.json", "fov_y"},
      {"negative light", R"({)" + std::string(kCamera) + R"(, "meshes": [{"obj": "t.obj"}], "lights": [{"type": "point", "position": [0, 0, 1], "intensity": [1, -1, 1]}]})",
       kTriangleObj, kMtl, "t.json", "negative"},
      {"unknown light type", R"({)" + std::string(kCamera) + R"(, "meshes": [{"obj": "t.obj"}], "lights": [{"type": "area"}]})",
       kTriangleObj, kMtl, "t.json", "unknown light type 'area'"},
      {"missing obj", R"({)" + std::string(kCamera) + R"(, "meshes": [{"obj": "nope.obj"}]})", kTriangleObj, kMtl, "t.json", "not found"},
      {"garbage OBJ line", sceneJson(), std::string(kTriangleObj) + "banana 1 2\n", kMtl, "t.obj", "unknown statement 'banana'"},
      {"NaN vertex", sceneJson(), "mtllib m.mtl\nv 0 0 nan\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n", kMtl, "t.obj", "finite"},
      {"face index out of range", sceneJson(), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 9\n", kMtl, "t.obj",
       "does not exist"},
      {"empty mesh", sceneJson(), "v 0 0 0\n", kMtl, "t.obj", "no faces"},
      {"only degenerate triangles", sceneJson(), "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", kMtl, "t.obj", "non-zero area"},
      {"missing mtl", sceneJson(), "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", kMtl, "t.obj", "'gone.mtl' not found"},
      {"unknown material key", sceneJson(), kTriangleObj, "newmtl white\nKd 0.5 0.5 0.5\nPr 0.3\n", "m.mtl",
       "unknown material key 'Pr'"},
      {"usemtl of missing material", sceneJson(), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n", kMtl, "t.obj",
       "usemtl 'red'"},
      {"missing texture", sceneJson(), kTriangleObj, "newmtl white\nKd 1 1 1\nmap_Kd wood.png\n", "m.mtl", "wood.png"},
      {"energy-creating material", sceneJson(), kTriangleObj, "newmtl white\nKd 0.8 0.8 0.8\nKs 0.5 0.5 0.5\n", "m.mtl",
       "exceeds 1"},
      {"no lights", R"({)" + std::string(kCamera) + R"(, "meshes": [{"obj": "t.obj"}]})", kTriangleObj, kMtl, "t.json", "no lights"},
      {"portal not a parallelogram", sceneJson(R"(, "portals": [{"corners": [[0, 0, 1], [1, 0, 1], [1, 2, 1], [0, 1, 1]]}])"),
       kTriangleObj, kMtl, "t.json", "parallelogram"},
      {"portal without area", sceneJson(R"(, "portals": [{"corners": [[0, 0, 1], [1, 0, 1], [2, 0, 1], [1, 0, 1]]}])"),
       kTriangleObj, kMtl, "t.json", "no area"},
      {"portal with 3 corners", sceneJson(R"(, "portals": [{"corners": [[0, 0, 1], [1, 0, 1], [1, 1, 1]]}])"), kTriangleObj,
       kMtl, "t.json", "portals[0].corners"},
      {"portal without infinite lights", sceneJson(R"(, "portals": [{"corners": [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]}])"),
       kTriangleObj, kMtl, "t.json", "neither"},
  };
  for (const BadCase& c : cases) {
    TempDir dir;
    std::string msg = loadError(dir, c.json, c.obj, c.mtl);
    EXPECT_NE(msg.find(c.fileInMessage), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.problem), std::string::npos) << c.name << ": " << msg;
  }
}

TEST(SceneLoader, PortalsLoadWithTheirNormalIntoTheInterior) {
  TempDir dir;
  writeFile(dir.file("t.obj"), kTriangleObj);
  writeFile(dir.file("m.mtl"), kMtl);
  writeFile(dir.file("t.json"), "{" + std::string(kCamera) + R"(, "meshes": [{"obj": "t.obj"}],
    "lights": [{"type": "environment", "radiance": [1, 1, 1]}, {"type": "directional", "direction": [0, 0, -1], "irradiance": [2, 2, 2]}],
    "portals": [{"corners": [[0, 0, 3], [0, 2, 3], [1, 2, 3], [1, 0, 3]]}]})");
  LoadedScene loaded = loadScene(dir.file("t.json"));
  EXPECT_TRUE(loaded.warnings.empty());
  const Scene& s = loaded.scene;
  ASSERT_EQ(s.portals.size(), 1u);
  const Portal& p = s.portals[0];
  EXPECT_FLOAT_EQ(p.area, 2.f);
  EXPECT_FLOAT_EQ(p.n.z, -1.f);  // corners counter-clockwise seen from below: facing down
  EXPECT_FLOAT_EQ(p.pointAt(1, 1).x, 1.f);
  EXPECT_FLOAT_EQ(p.pointAt(1, 1).y, 2.f);
  EXPECT_FLOAT_EQ(s.portalCrossSection(Vec3f{0, 0, -1}), 2.f);
  EXPECT_FLOAT_EQ(s.portalCrossSection(Vec3f{0, 0, 1}), 0.f);  // light travelling up does not enter
  // Corners in reverse order: the portal faces up, away from the camera below it.
  writeFile(dir.file("r.json"), "{" + std::string(kCamera) + R"(, "meshes": [{"obj": "t.obj"}],
    "lights": [{"type": "environment", "radiance": [1, 1, 1]}],
    "portals": [{"corners": [[0, 0, 3], [1, 0, 3], [1, 2, 3], [0, 2, 3]]}]})");
  LoadedScene reversed = loadScene(dir.file("r.json"));
  ASSERT_EQ(reversed.warnings.size(), 1u);
  EXPECT_NE(reversed.warnings[0].find("reverse order"), std::string::npos) << reversed.warnings[0];
  EXPECT_NE(reversed.warnings[0].find("r.json"), std::string::npos) << reversed.warnings[0];
}

TEST(SceneLoader, MissingFileAndDirectory) {
  TempDir dir;
  try {
    loadScene(dir.file("absent.json"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.json: cannot open"), std::string::npos) << e.what();
  }
  try {
    loadScene(dir.path().string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(SceneLoader, DegenerateTrianglesAreDroppedAndQuadsTriangulated) {
  TempDir dir;
  std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nusemtl white\nf 1 2 3 4\nf 1 2 5\n";
  EXPECT_EQ(loadError(dir, sceneJson(), obj), "");
  Scene s = loadScene(dir.file("t.json")).scene;
  EXPECT_EQ(s.triangleCount(), 2u);
  EXPECT_NEAR(s.triangleArea(0) + s.triangleArea(1), 1.f, 1e-6f);
}

}  // namespace
}  // namespace plc

namespace plc {
namespace {

TEST(SceneLoader, SpotLightsReadMitsubaStyleAngles) {
  test::TempDir dir;
  test::writeFile(dir.file("mesh.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  test::writeFile(dir.file("scene.json"), R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "mesh.obj"}],
    "lights": [{"type": "spot", "position": [0,0,1], "target": [0,0,0], "intensity": [2,2,2], "cutoff_angle": 30},
               {"type": "spot", "position": [0,0,1], "direction": [0,0,-3], "intensity": [1,1,1], "cutoff_angle": 50,
                "beam_width": 10}]})");
  Scene s = loadScene(dir.file("scene.json")).scene;
  ASSERT_EQ(s.pointLights.size(), 2u);
  EXPECT_TRUE(s.pointLights[0].isSpot());
  EXPECT_NEAR(s.pointLights[0].spotAxis.z, -1.f, 1e-6f);
  EXPECT_NEAR(s.pointLights[0].cutoff, 30.f * kPi / 180.f, 1e-4f);
  EXPECT_NEAR(s.pointLights[0].beam, 22.5f * kPi / 180.f, 1e-4f);  // 3/4 of the cutoff, Mitsuba's default
  EXPECT_NEAR(s.pointLights[1].beam, 10.f * kPi / 180.f, 1e-4f);
  EXPECT_EQ(s.pointLights[0].falloff(Vec3f{0, 0, -1}), 1.f);
  EXPECT_EQ(s.pointLights[0].falloff(Vec3f{1, 0, 0}), 0.f);
}

TEST(SceneLoader, ThinLensCameraFocusesOnTheTargetByDefault) {
  test::TempDir dir;
  test::writeFile(dir.file("t.obj"), kTriangleObj);
  test::writeFile(dir.file("m.mtl"), kMtl);
  std::string cam = R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 8,
    "height": 8, "aperture_radius": 0.1})";
  test::writeFile(dir.file("t.json"), sceneJson("", cam));
  Scene s = loadScene(dir.file("t.json")).scene;
  EXPECT_FLOAT_EQ(s.camera.lensRadius, 0.1f);
  EXPECT_FLOAT_EQ(s.camera.focusDistance, 2.f);
  std::string bad = R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 8,
    "height": 8, "focus_distance": 3})";
  EXPECT_NE(loadError(dir, sceneJson("", bad)).find("needs aperture_radius"), std::string::npos);
}

// The camera's pixel filter: a box by default, a name or an object with its radius and
// standard deviation; bad ones are errors naming the key.
TEST(SceneLoader, CameraPixelFilters) {
  test::TempDir dir;
  test::writeFile(dir.file("t.obj"), kTriangleObj);
  test::writeFile(dir.file("m.mtl"), kMtl);
  auto cam = [](const std::string& filter) {
    return R"("camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 8, "height": 8)" +
           (filter.empty() ? std::string() : ", \"filter\": " + filter) + "}";
  };
  auto camera = [&](const std::string& filter) {
    test::writeFile(dir.file("t.json"), sceneJson("", cam(filter)));
    return loadScene(dir.file("t.json")).scene.camera;
  };
  EXPECT_EQ(camera("").filter, PixelFilter::Box);
  EXPECT_EQ(camera(R"("box")").filter, PixelFilter::Box);
  Camera g = camera(R"("gaussian")");
  EXPECT_EQ(g.filter, PixelFilter::Gaussian);
  EXPECT_FLOAT_EQ(g.filterParam, 0.5f);
  EXPECT_FLOAT_EQ(g.filterRadius, 2.f);
  Camera pbrt = camera(R"({"type": "gaussian", "stddev": 0.5, "radius": 1.5})");
  EXPECT_FLOAT_EQ(pbrt.filterRadius, 1.5f);
  Camera t = camera(R"({"type": "tent", "radius": 2})");
  EXPECT_EQ(t.filter, PixelFilter::Tent);
  EXPECT_FLOAT_EQ(t.filterRadius, 2.f);
  EXPECT_FLOAT_EQ(camera(R"("tent")").filterRadius, 1.f);
  EXPECT_NE(loadError(dir, sceneJson("", cam(R"("mitchell")"))).find("unknown filter type 'mitchell'"), std::string::npos);
  EXPECT_NE(loadError(dir, sceneJson("", cam(R"({"type": "gaussian", "stddev": -1})"))).find("camera.filter.stddev"),
            std::string::npos);
  EXPECT_NE(loadError(dir, sceneJson("", cam(R"({"type": "tent", "radius": 0})"))).find("camera.filter.radius"), std::string::npos);
  EXPECT_NE(loadError(dir, sceneJson("", cam(R"({"type": "box", "radius": 1})"))).find("takes no radius"), std::string::npos);
  EXPECT_NE(loadError(dir, sceneJson("", cam("3"))).find("camera.filter"), std::string::npos);
  EXPECT_NE(loadError(dir, sceneJson("", cam(R"({"type": "tent", "width": 1})"))).find("width"), std::string::npos);
}

TEST(SceneLoader, RoughDielectricTakesAlphaAndDistribution) {
  test::TempDir dir;
  test::writeFile(dir.file("t.obj"), kTriangleObj);
  test::writeFile(dir.file("m.mtl"), kMtl);
  test::writeFile(dir.file("t.json"), sceneJson(R"(, "materials": {"white": {"type": "roughdielectric", "alpha": 0.25,
    "distribution": "ggx", "int_ior": 1.33, "ext_ior": 1.0, "specular_transmittance": [0.9, 0.8, 0.7]}})"));
  Scene s = loadScene(dir.file("t.json")).scene;
  const Material& m = s.material(0);
  EXPECT_EQ(m.type, BsdfType::RoughDielectric);
  EXPECT_EQ(m.distribution, Microfacet::GGX);
  EXPECT_FLOAT_EQ(m.alpha, 0.25f);
  EXPECT_NEAR(m.eta, 1.33f, 1e-6f);
  EXPECT_FLOAT_EQ(m.kt.b, 0.7f);
  // Anisotropic: alpha_u along dp/du, alpha_v along dp/dv.
  test::writeFile(dir.file("t.json"), sceneJson(R"(, "materials": {"white": {"type": "roughconductor", "alpha_u": 0.1,
    "alpha_v": 0.4}})"));
  Scene a = loadScene(dir.file("t.json")).scene;
  EXPECT_FLOAT_EQ(a.material(0).alpha, 0.1f);
  EXPECT_FLOAT_EQ(a.material(0).alphaV, 0.4f);
  // Smooth glass takes no roughness.
  std::string e = loadError(dir, sceneJson(R"(, "materials": {"white": {"type": "dielectric", "alpha": 0.25}})"));
  EXPECT_NE(e.find("alpha"), std::string::npos) << e;
  // Nor is rough glass of index 1 (Mitsuba refuses it too: it would refract nothing).
  e = loadError(dir, sceneJson(R"(, "materials": {"white": {"type": "roughdielectric", "eta": 1}})"));
  EXPECT_NE(e.find("must differ"), std::string::npos) << e;
}

// "blend" (Mitsuba's blendbsdf): two component materials and a weight, a number or an image;
// the components go into the scene's materials, nested blends too; a blend's bump map bumps
// its components; a component has no emission or opacity of its own.
TEST(SceneLoader, BlendMaterials) {
  test::TempDir dir;
  test::writeFile(dir.file("t.obj"), kTriangleObj);
  test::writeFile(dir.file("m.mtl"), kMtl + std::string("Ke 2 2 2\n"));
  unsigned char px[4] = {0, 64, 128, 255};
  test::writeFile(dir.file("w.pgm"), std::string("P5 2 2 255\n") + std::string(reinterpret_cast<char*>(px), 4));
  test::writeFile(dir.file("t.json"), sceneJson(R"(, "materials": {"white": {"type": "blend", "weight": 0.25, "bump": "w.pgm",
    "bsdfs": [{"type": "diffuse", "reflectance": [0.8, 0.8, 0.8]},
              {"type": "blend", "weight": "w.pgm", "bsdfs": [{"type": "roughconductor", "material": "Au"},
                                                            {"type": "plastic", "twosided": false}]}]}})"));
  Scene s = loadScene(dir.file("t.json")).scene;
  const Material& m = s.material(0);
  ASSERT_TRUE(m.mixed());
  EXPECT_FLOAT_EQ(m.mixWeight, 0.25f);
  EXPECT_FLOAT_EQ(m.ke.r, 2.f);  // the MTL's emission, the blend's own
  const Material& a = s.materials[size_t(m.mixA)];
  const Material& b = s.materials[size_t(m.mixB)];
  EXPECT_EQ(a.type, BsdfType::Phong);
  EXPECT_FLOAT_EQ(a.kd.g, 0.8f);
  ASSERT_TRUE(b.mixed());
  ASSERT_GE(b.mixWeightTexture, 0);
  EXPECT_EQ(s.materials[size_t(b.mixA)].type, BsdfType::Conductor);
  EXPECT_EQ(s.materials[size_t(b.mixB)].type, BsdfType::Plastic);
  EXPECT_FALSE(s.materials[size_t(b.mixB)].twoSided);
  for (int i : {m.mixA, b.mixA, b.mixB}) EXPECT_EQ(s.materials[size_t(i)].bumpTexture, m.bumpTexture) << i;
  EXPECT_GE(m.bumpTexture, 0);
  EXPECT_EQ(s.materials.size(), s.materialNames.size());
  // Bad blends.
  auto blend = [&](const std::string& body) {
    return loadError(dir, sceneJson(R"(, "materials": {"white": {"type": "blend", )" + body + "}}"));
  };
  std::string e = blend(R"("bsdfs": [{"type": "diffuse"}])");
  EXPECT_NE(e.find("expected two materials"), std::string::npos) << e;
  e = blend(R"("weight": 1.5, "bsdfs": [{"type": "diffuse"}, {"type": "diffuse"}])");
  EXPECT_NE(e.find("between 0 and 1"), std::string::npos) << e;
  e = blend(R"("bsdfs": [{"type": "diffuse", "emission": [1, 1, 1]}, {"type": "diffuse"}])");
  EXPECT_NE(e.find("white.bsdfs[0].emission"), std::string::npos) << e;
  e = blend(R"("bsdfs": [{"type": "diffuse"}, {"type": "velvet"}])");
  EXPECT_NE(e.find("unknown material type 'velvet'"), std::string::npos) << e;
  e = blend(R"("weight": 0.5)");
  EXPECT_NE(e.find("bsdfs"), std::string::npos) << e;
  e = blend(R"("twosided": false, "bsdfs": [{"type": "diffuse"}, {"type": "diffuse"}])");
  EXPECT_NE(e.find("white.twosided"), std::string::npos) << e;
  std::string deep = R"({"type": "diffuse"})";
  for (int i = 0; i < 70; ++i) deep = R"({"type": "blend", "bsdfs": [{"type": "diffuse"}, )" + deep + "]}";
  e = loadError(dir, sceneJson(R"(, "materials": {"white": )" + deep + "}"));
  EXPECT_NE(e.find("too deep"), std::string::npos) << e;
  // An MTL's map_Kd goes to the components of the blend that replaces it; a mesh's "material"
  // may be a blend.
  unsigned char rgb[3] = {10, 20, 30};
  std::string ppm = std::string("P6 1 1 255\n") + std::string(reinterpret_cast<char*>(rgb), 3);
  test::writeFile(dir.file("k.ppm"), ppm);
  test::writeFile(dir.file("m.mtl"), kMtl + std::string("map_Kd k.ppm\n"));
  test::writeFile(dir.file("t.json"), "{" + std::string(kCamera) + R"(, "meshes": [{"obj": "t.obj"}, {"obj": "t.obj", "material": "b"}],
    "lights": [{"type": "point", "position": [0, 0, 1], "intensity": [1, 1, 1]}],
    "materials": {"white": {"type": "blend", "bsdfs": [{"type": "diffuse"}, {"type": "roughconductor"}]},
                  "b": {"type": "blend", "weight": 0.1, "bsdfs": [{"type": "diffuse"}, {"type": "plastic"}]}}})");
  Scene k = loadScene(dir.file("t.json")).scene;
  ASSERT_EQ(k.triangleCount(), 2u);
  const Material& replaced = k.material(0);
  ASSERT_TRUE(replaced.mixed());
  EXPECT_GE(k.materials[size_t(replaced.mixA)].kdTexture, 0);
  const Material& meshBlend = k.material(1);
  ASSERT_TRUE(meshBlend.mixed());
  EXPECT_FLOAT_EQ(meshBlend.mixWeight, 0.1f);
  EXPECT_EQ(k.materials[size_t(meshBlend.mixB)].type, BsdfType::Plastic);
  EXPECT_EQ(k.materials.size(), k.materialNames.size());
}

}  // namespace
}  // namespace plc
