// A scene read from Mitsuba XML or glTF renders like the same scene read from plc's JSON: the
// bundled Cornell box and its exports (scenes/cornell-box/mitsuba, tools/export_mitsuba.py;
// scenes/cornell-box/gltf, tools/export_gltf.py), by the path tracer with independent seeds
// and by progressive lightcuts.
#include <gtest/gtest.h>

#include "scene/scene_loader.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

Scene at32(const std::string& file) {
  Scene s = loadScene(test::sourcePath(file)).scene;
  s.camera.width = s.camera.height = 32;
  return s;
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
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.seed = 53;
  ls.maxCut = 50;
  ls.compensate = true;
  expectAgreement("glTF export, lightcuts", lightcutsStats(gltf, ls, 100), pt, 0.015);
}

}  // namespace
}  // namespace plc
